#include "design/uncertainty.h"

#include <algorithm>
#include <cmath>

#include "common/key_reader.h"
#include "vehicle/params_io.h"

namespace shoal::design {

namespace {
struct Field {
  const char* name;
  double vehicle::Params::*member;
};
constexpr Field kFields[] = {
    {"m", &vehicle::Params::m},           {"Iz", &vehicle::Params::Iz},     {"X_udot", &vehicle::Params::X_udot},
    {"Y_vdot", &vehicle::Params::Y_vdot}, {"N_rdot", &vehicle::Params::N_rdot}, {"X_uu", &vehicle::Params::X_uu},
    {"X_vv", &vehicle::Params::X_vv},     {"Y_uv", &vehicle::Params::Y_uv}, {"Y_r", &vehicle::Params::Y_r},
    {"Y_vv", &vehicle::Params::Y_vv},     {"N_uv", &vehicle::Params::N_uv}, {"N_vv", &vehicle::Params::N_vv},
    {"N_ur", &vehicle::Params::N_ur},
};

double vehicle::Params::*member_of(const std::string& name) {
  for (const Field& f : kFields)
    if (name == f.name) return f.member;
  return nullptr;
}

// lo/hi from the nominal and the relative half-widths, in file order.
void build_intervals(UncertaintyBox& b) {
  b.lo = b.hi = b.nominal;
  for (std::size_t i = 0; i < b.names.size(); ++i) {
    const double x = coefficient(b.nominal, b.names[i]), w = b.relative[i] * std::abs(x);
    coefficient(b.lo, b.names[i]) = x - w;
    coefficient(b.hi, b.names[i]) = x + w;
  }
}
}  // namespace

const std::vector<std::string>& coefficient_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Field& f : kFields) n.emplace_back(f.name);
    return n;
  }();
  return names;
}

double& coefficient(vehicle::Params& p, const std::string& name) { return p.*member_of(name); }
double coefficient(const vehicle::Params& p, const std::string& name) { return p.*member_of(name); }

UncertaintyBox UncertaintyBox::scaled(double factor) const {
  UncertaintyBox b = *this;
  for (double& r : b.relative) r *= factor;
  build_intervals(b);
  MeasurementBounds& m = b.measurement;
  for (double* x : {&m.s1, &m.y1, &m.psi, &m.du, &m.dr, &m.distance, &m.bearing}) *x *= factor;
  const double mid = speed.mid(), half = 0.5 * (speed.hi - speed.lo) * factor;
  b.speed = {mid - half, mid + half};
  b.curvature *= factor;
  b.leader_curvature *= factor;
  const double gm = avoidance_geometry.mid(), gh = 0.5 * (avoidance_geometry.hi - avoidance_geometry.lo) * factor;
  b.avoidance_geometry = {gm - gh, gm + gh};
  return b;
}

vehicle::Params UncertaintyBox::corner(std::uint64_t mask) const {
  vehicle::Params p = nominal;
  for (std::size_t i = 0; i < names.size(); ++i)
    coefficient(p, names[i]) = (mask >> i) & 1u ? coefficient(hi, names[i]) : coefficient(lo, names[i]);
  return p;
}

UncertaintyBox load_uncertainty(const std::string& path, const vehicle::Params& nominal) {
  return parse_uncertainty(read_text_file(path, "uncertainty file"), path, nominal);
}

UncertaintyBox parse_uncertainty(const std::string& text, const std::string& source, const vehicle::Params& nominal) {

  KeyReader r(source, load_yaml_text(text, source), "");
  UncertaintyBox b;
  b.source = source;
  b.nominal = nominal;
  {
    KeyReader c = r.child("coefficients");
    for (const auto& kv : c.node()) {
      const std::string name = kv.first.as<std::string>();
      if (!member_of(name)) c.fail(kv.first, "unknown coefficient '" + c.path_of(name) + "'");
      // A half-width of 1 or more would let a mass or an inertia reach zero.
      b.relative.push_back(c.number(name, 0, 0.9));
      b.names.push_back(name);
    }
    for (const Field& f : kFields)
      if (std::find(b.names.begin(), b.names.end(), f.name) == b.names.end())
        c.fail(c.node(), "missing key '" + c.path_of(f.name) + "'");
    c.done();
  }
  {
    const auto s = r.numbers("speed", 2);
    if (!(s[0] > 0.1 && s[0] <= s[1] && s[1] <= 10))
      r.fail(r.node()["speed"], "'speed' must be [lo, hi] with 0.1 < lo <= hi <= 10 (m/s)");
    b.speed = {s[0], s[1]};
  }
  b.curvature = r.number("curvature", 0, 1);
  b.leader_curvature = r.number("leader_curvature", 0, 1);
  {
    KeyReader m = r.child("measurement");
    MeasurementBounds& mb = b.measurement;
    mb.s1 = m.number("s1", 0, 10);
    mb.y1 = m.number("y1", 0, 10);
    mb.psi = m.number("psi", 0, 1);
    mb.du = m.number("du", 0, 1);
    mb.dr = m.number("dr", 0, 1);
    mb.distance = m.number("distance", 0, 10);
    mb.bearing = m.number("bearing", 0, 1);
    m.done();
  }
  {
    KeyReader g = r.child("gathering");
    b.gathering_along = g.number("along", 0, 1e4);
    b.gathering_across = g.number("across", 0, 1e4);
    g.done();
  }
  {
    const auto g = r.numbers("avoidance_geometry", 2);
    if (!(g[0] > 0 && g[0] <= g[1] && g[1] <= 1))
      r.fail(r.node()["avoidance_geometry"], "'avoidance_geometry' must be [lo, hi] with 0 < lo <= hi <= 1");
    b.avoidance_geometry = {g[0], g[1]};
  }
  if (r.has("formation_start")) {
    KeyReader f = r.child("formation_start");
    FormationStart& s = b.formation_start;
    s.stated = true;
    s.ds = f.number("ds", 0, 10);
    s.dV = f.number("dV", 0, 1);
    s.dtheta = f.number("dtheta", 0, 0.5);
    s.dpsi = f.number("dpsi", 0, 0.5);
    s.r = f.number("r", 0, 1);
    s.v = f.number("v", 0, 1);
    f.done();
  }
  r.done();
  build_intervals(b);
  for (std::uint64_t mask : {std::uint64_t{0}, ~std::uint64_t{0}}) {
    if (auto problem = vehicle::check_physical(b.corner(mask)))
      throw InputError(source, 0, "the box reaches a physically impossible vehicle at '" + problem->key +
                                      "': " + problem->problem);
  }
  return b;
}

}  // namespace shoal::design
