#include "scenario/scenario_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "des/formats.h"
#include "common/input_error.h"
#include "des/model_io.h"
#include "guidance/lawnmower.h"
#include "scenario/builtin.h"
#include "vehicle/params_io.h"

#ifndef SHOAL_SOURCE_DIR
#define SHOAL_SOURCE_DIR "."
#endif

namespace shoal::scenario {

namespace fs = std::filesystem;
using guidance::Vec2;

namespace {

constexpr const char* kBuiltinPrefix = "built-in:";

// --- built-in copies ---------------------------------------------------------

std::optional<std::string_view> find_builtin(const std::string& key) {
  for (std::size_t i = 0; i < detail::kBuiltinFileCount; ++i) {
    const auto& f = detail::kBuiltinFiles[i];
    if (key == f.path) return std::string_view(reinterpret_cast<const char*>(f.data), f.size);
  }
  return std::nullopt;
}

std::optional<std::string> read_disk(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return std::nullopt;
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A relative path that does not climb out of its starting folder.
bool stays_inside(const fs::path& p) {
  return !p.empty() && p.is_relative() && *p.begin() != "..";
}

// --- reading -------------------------------------------------------------------

int line_of(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string at_index(const std::string& path, std::size_t i) { return fmt::format("{}[{}]", path, i); }

// One scenario file being read: its name for messages, the folder references
// are resolved from, and the resolver.
struct Ctx {
  std::string file;
  fs::path base_dir;
  const ResourceResolver& resolver;

  [[noreturn]] void fail(const YAML::Node& at, const std::string& path, const std::string& problem) const {
    fail(line_of(at), path, problem);
  }
  [[noreturn]] void fail(int line, const std::string& path, const std::string& problem) const {
    throw InputError(file, line, path.empty() ? problem : fmt::format("{}: {}", path, problem));
  }
};

const char* type_name(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "an undefined node";
  }
}

// The keys of a mapping: unknown and repeated keys are refused, required
// ones must be present.
class Map {
 public:
  Map(const Ctx& ctx, const YAML::Node& n, std::string path, const std::vector<std::string>& required,
      const std::vector<std::string>& optional = {})
      : path_(std::move(path)), line_(line_of(n)) {
    if (!n.IsMap()) ctx.fail(n, path_.empty() ? "(top level)" : path_, fmt::format("expected a mapping, got {}", type_name(n)));
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      const int line = line_of(kv.first);
      const bool known = std::find(required.begin(), required.end(), key) != required.end() ||
                         std::find(optional.begin(), optional.end(), key) != optional.end();
      if (!known) {
        std::string list;
        for (const auto* keys : {&required, &optional})
          for (const auto& k : *keys) list += (list.empty() ? "" : ", ") + k;
        ctx.fail(line, join(path_, key), fmt::format("unknown key (expected one of: {})", list));
      }
      if (auto it = by_key_.find(key); it != by_key_.end()) {
        ctx.fail(line, join(path_, key), fmt::format("repeated key (first on line {})", it->second.second));
      }
      by_key_.emplace(key, std::make_pair(kv.second, line));
    }
    for (const auto& k : required) {
      if (!by_key_.count(k)) ctx.fail(line_, join(path_, k), "missing (required)");
    }
  }

  bool has(const std::string& key) const { return by_key_.count(key) != 0; }
  const YAML::Node& operator[](const std::string& key) const { return by_key_.at(key).first; }
  std::string path(const std::string& key) const { return join(path_, key); }
  int line(const std::string& key) const { return by_key_.at(key).second; }

 private:
  std::string path_;
  int line_;
  std::map<std::string, std::pair<YAML::Node, int>> by_key_;
};

// One finite decimal number. yaml-cpp would take "0x10", ".inf" or "1_000";
// parse the scalar ourselves (as the vehicle files do).
double number(const Ctx& c, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) c.fail(n, path, fmt::format("expected a number, got {}", type_name(n)));
  std::string_view s = n.Scalar();
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
    c.fail(n, path, fmt::format("expected a number, got '{}'", n.Scalar()));
  }
  if (!std::isfinite(v)) c.fail(n, path, "must be finite");
  return v;
}

double positive(const Ctx& c, const YAML::Node& n, const std::string& path, const char* unit) {
  const double v = number(c, n, path);
  if (!(v > 0)) c.fail(n, path, fmt::format("must be > 0{}{}, got {}", *unit ? " " : "", unit, v));
  return v;
}

// A number in [lo, hi] (or (lo, hi] when lo_open); the message states the range and unit.
double within(const Ctx& c, const YAML::Node& n, const std::string& path, double lo, double hi, const char* unit,
              bool lo_open = false) {
  const double v = number(c, n, path);
  if (!(lo_open ? v > lo : v >= lo) || !(v <= hi)) {
    c.fail(n, path, fmt::format("must be in {}{:g}, {:g}]{}{}, got {:g}", lo_open ? '(' : '[', lo, hi, *unit ? " " : "",
                                unit, v));
  }
  return v;
}

std::uint64_t whole_number(const Ctx& c, const YAML::Node& n, const std::string& path) {
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
    c.fail(n, path, "expected a whole number in [0, 18446744073709551615]");
  }
  return v;
}

std::string string_value(const Ctx& c, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar() || n.Scalar().empty()) c.fail(n, path, "expected a non-empty string");
  return n.Scalar();
}

std::string word(const Ctx& c, const YAML::Node& n, const std::string& path, const std::vector<std::string>& choices) {
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
    std::string list;
    for (const auto& k : choices) list += (list.empty() ? "" : " | ") + k;
    c.fail(n, path, fmt::format("expected {}, got '{}'", list, n.IsScalar() ? s : type_name(n)));
  }
  return s;
}

std::vector<double> numbers(const Ctx& c, const YAML::Node& n, const std::string& path, std::size_t count,
                            const char* shape) {
  if (!n.IsSequence() || n.size() != count) c.fail(n, path, fmt::format("expected {}", shape));
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(number(c, n[i], at_index(path, i)));
  return out;
}

Vec2 point(const Ctx& c, const YAML::Node& n, const std::string& path) {
  const auto v = numbers(c, n, path, 2, "[x, y]");
  return {v[0], v[1]};
}

std::vector<Vec2> polygon(const Ctx& c, const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence() || n.size() < 3) c.fail(n, path, "expected a list of at least 3 vertices [[x, y], ...]");
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(point(c, n[i], at_index(path, i)));
  try {
    guidance::checked_convex_polygon(out, path.c_str());
  } catch (const guidance::PlanningError& e) {
    c.fail(n, "", e.what());  // the message starts with the path
  }
  return out;
}

// A referenced file: found through the resolver, or an error at the key.
Resolved referenced(const Ctx& c, const YAML::Node& n, const std::string& path, std::string* ref_out) {
  const std::string ref = string_value(c, n, path);
  auto r = c.resolver.resolve(ref, c.base_dir);
  if (!r) c.fail(n, path, fmt::format("cannot find '{}' (looked in: {})", ref, c.resolver.search_list(ref, c.base_dir)));
  *ref_out = ref;
  return *r;
}

// Runs a parser of a referenced file; its errors name that file and also the
// scenario key that referenced it.
template <class F>
auto parse_referenced(const Ctx& c, const YAML::Node& n, const std::string& path, F&& parse) {
  try {
    return parse();
  } catch (const InputError& e) {
    throw InputError(e.file(), e.line(),
                     fmt::format("{} (referenced by {}:{} {})", e.problem(), c.file, line_of(n), path));
  }
}

des::Automaton parse_model(const Ctx& c, const YAML::Node& n, const std::string& path, ModelFile& out) {
  const std::string ref = string_value(c, n, path);
  const auto format = des::format_from_path(ref);
  if (!format || *format == des::Format::Dot) {
    c.fail(n, path, fmt::format("'{}': unknown model file extension (expected .yaml, .gen, .fsm or .xml)", ref));
  }
  const Resolved r = referenced(c, n, path, &out.file);
  des::Automaton a = parse_referenced(c, n, path, [&]() -> des::Automaton {
    switch (*format) {
      case des::Format::Gen: return des::parse_gen(r.text, r.location);
      case des::Format::Fsm: return des::parse_fsm(r.text, r.location);
      case des::Format::Supremica: {
        auto all = des::parse_supremica(r.text, r.location);
        if (all.size() != 1) {
          throw InputError(r.location, 0, fmt::format("holds {} automata; a supervisor model file holds one", all.size()));
        }
        return std::move(all.front().automaton);
      }
      default: return des::parse_yaml(r.text, r.location);
    }
  });
  a.set_source(r.location);
  return a;
}

CurrentSpec parse_current_spec(const Ctx& c, const YAML::Node& n, const std::string& path) {
  // Validation, messages and the field itself are the vehicle module's.
  vehicle::Current field;
  try {
    field = vehicle::parse_current(n, c.file);
  } catch (const InputError& e) {
    throw InputError(e.file(), e.line(), fmt::format("{}: {}", path, e.problem()));
  }
  CurrentSpec s;
  s.kind = field.kind();
  using Kind = vehicle::Current::Kind;
  if (s.kind == Kind::Uniform || s.kind == Kind::Linear) {
    const Vec2 v = point(c, n["velocity"], join(path, "velocity"));
    s.vx = v.x();
    s.vy = v.y();
  }
  if (s.kind == Kind::Linear) {
    const Vec2 o = point(c, n["origin"], join(path, "origin"));
    s.x0 = o.x();
    s.y0 = o.y();
    const YAML::Node g = n["gradient"];
    s.dvx_dx = number(c, g[0][0], join(path, "gradient"));
    s.dvx_dy = number(c, g[0][1], join(path, "gradient"));
    s.dvy_dx = number(c, g[1][0], join(path, "gradient"));
    s.dvy_dy = number(c, g[1][1], join(path, "gradient"));
  }
  if (s.kind == Kind::Grid) s.grid = field.grid_data();
  return s;
}

guidance::Obstacle parse_obstacle(const Ctx& c, const YAML::Node& n, const std::string& path) {
  if (!n.IsMap()) c.fail(n, path, fmt::format("expected a mapping with 'kind: circle | polygon', got {}", type_name(n)));
  const YAML::Node kind_node = n["kind"];
  if (!kind_node) c.fail(n, join(path, "kind"), "missing (required: circle | polygon)");
  const std::string kind = word(c, kind_node, join(path, "kind"), {"circle", "polygon"});
  if (kind == "circle") {
    const Map m(c, n, path, {"kind", "center", "radius"});
    guidance::Circle o;
    o.center = point(c, m["center"], m.path("center"));
    o.radius = within(c, m["radius"], m.path("radius"), 0, kMaxAreaExtent, "m", true);
    return o;
  }
  const Map m(c, n, path, {"kind", "vertices"});
  return guidance::ConvexPolygon{polygon(c, m["vertices"], m.path("vertices"))};
}

void parse_fleet(const Ctx& c, const YAML::Node& n, const std::string& path, Scenario& s) {
  if (!n.IsSequence() || n.size() == 0) c.fail(n, path, "expected a non-empty list of vehicles");
  std::map<std::string, std::size_t> by_name;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = at_index(path, i);
    const Map m(c, n[i], p, {"name", "vehicle", "start", "role"}, {"leader"});
    VehicleSpec v;
    v.name = string_value(c, m["name"], m.path("name"));
    if (!std::all_of(v.name.begin(), v.name.end(),
                     [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'; })) {
      c.fail(m["name"], m.path("name"), fmt::format("'{}': use letters, digits, '_' and '-' only", v.name));
    }
    if (auto it = by_name.find(v.name); it != by_name.end()) {
      c.fail(m["name"], m.path("name"), fmt::format("duplicate vehicle name '{}' (also {})", v.name, at_index(path, it->second)));
    }
    by_name.emplace(v.name, i);
    const Resolved r = referenced(c, m["vehicle"], m.path("vehicle"), &v.vehicle_file);
    v.params = parse_referenced(c, m["vehicle"], m.path("vehicle"), [&] { return vehicle::parse_params(r.text, r.location); });
    const auto st = numbers(c, m["start"], m.path("start"), 4, "[x, y, heading_deg, speed]");
    const YAML::Node start = m["start"];
    if (!(std::abs(st[2]) <= 360)) {
      c.fail(start[2], m.path("start") + "[2]", fmt::format("heading must be in [-360, 360] degrees, got {:g}", st[2]));
    }
    if (!(st[3] >= 0 && st[3] <= v.params.max_speed)) {
      c.fail(start[3], m.path("start") + "[3]",
             fmt::format("speed must be in [0, {:g}] m/s (the vehicle's max_speed, {}), got {:g}", v.params.max_speed,
                         v.vehicle_file, st[3]));
    }
    v.start.x = st[0];
    v.start.y = st[1];
    v.start.psi = deg_to_rad(st[2]);
    v.start.u = st[3];
    v.role = word(c, m["role"], m.path("role"), {"leader", "follower"}) == "leader" ? Role::Leader : Role::Follower;
    if (v.role == Role::Follower) {
      if (!m.has("leader")) c.fail(line_of(n[i]), m.path("leader"), "missing (a follower names the vehicle it follows)");
      v.leader = string_value(c, m["leader"], m.path("leader"));
    } else if (m.has("leader")) {
      c.fail(m.line("leader"), m.path("leader"), "the leader follows no one (remove the key or make it a follower)");
    }
    s.fleet.push_back(std::move(v));
  }
  // Topology: exactly one leader; every chain of leaders ends at it.
  int leader = -1;
  for (std::size_t i = 0; i < s.fleet.size(); ++i) {
    if (s.fleet[i].role != Role::Leader) continue;
    if (leader >= 0) {
      c.fail(n[i]["role"], at_index(path, i) + ".role",
             fmt::format("a second leader ({} '{}' is the leader; the fleet has exactly one)", at_index(path, leader),
                         s.fleet[leader].name));
    }
    leader = static_cast<int>(i);
  }
  if (leader < 0) c.fail(n, path, "no vehicle has 'role: leader' (the fleet needs exactly one)");
  const YAML::Node seq = n;
  for (std::size_t i = 0; i < s.fleet.size(); ++i) {
    auto& v = s.fleet[i];
    if (v.role != Role::Follower) continue;
    auto it = by_name.find(v.leader);
    if (it == by_name.end()) {
      c.fail(seq[i]["leader"], at_index(path, i) + ".leader", fmt::format("unknown vehicle '{}'", v.leader));
    }
    v.leader_index = static_cast<int>(it->second);
    // Every follower keeps the one slot of the formation block relative to
    // its own leader: two followers of one leader would share it (0.12 m
    // apart in the measured runs). Per-follower slots are not in the schema yet.
    for (std::size_t j = 0; j < i; ++j) {
      if (s.fleet[j].role == Role::Follower && s.fleet[j].leader == v.leader) {
        c.fail(seq[i]["leader"], at_index(path, i) + ".leader",
               fmt::format("'{}' already leads {} ('{}'): every follower takes the formation's one slot behind its "
                           "leader, so two followers of one leader would share it (make a chain)",
                           v.leader, at_index(path, j), s.fleet[j].name));
      }
    }
  }
  for (std::size_t i = 0; i < s.fleet.size(); ++i) {
    std::size_t j = i;
    std::vector<std::size_t> chain{i};
    while (s.fleet[j].role == Role::Follower) {
      j = static_cast<std::size_t>(s.fleet[j].leader_index);
      if (std::find(chain.begin(), chain.end(), j) != chain.end()) {
        std::string names;
        for (std::size_t k : chain) names += s.fleet[k].name + " -> ";
        c.fail(seq[i]["leader"], at_index(path, i) + ".leader",
               fmt::format("cycle {}{} (every chain of leaders must end at the leader '{}')", names, s.fleet[j].name,
                           s.fleet[leader].name));
      }
      chain.push_back(j);
    }
  }
}

// --- plausibility ------------------------------------------------------------------

void check_area_extent(const Ctx& c, const YAML::Node& n, const std::string& path, const std::vector<Vec2>& poly) {
  Vec2 lo = poly.front(), hi = poly.front();
  for (const auto& p : poly) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec2 size = hi - lo;
  if (size.maxCoeff() > kMaxAreaExtent) {
    c.fail(n, path, fmt::format("the area spans {:g} m x {:g} m; at most {:g} m on each side", size.x(), size.y(),
                                kMaxAreaExtent));
  }
}

// The number of lanes the lawn-mower planner will make (guidance/lawnmower.cpp:
// the area's width across the lanes over the spacing, rounded up).
void check_lane_count(const Ctx& c, const YAML::Node& n, const std::string& path, const Area& a) {
  const Vec2 across(-std::sin(a.lane_heading), std::cos(a.lane_heading));
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& p : a.polygon) {
    lo = std::min(lo, p.dot(across));
    hi = std::max(hi, p.dot(across));
  }
  // The planner's own count (guidance/lawnmower.h), in floating point so that
  // an absurd spacing cannot overflow it.
  const double raw = std::ceil((hi - lo - guidance::kLaneWidthTolerance) / a.lane_spacing);
  const double lanes = raw > kMaxLanes ? raw : double(guidance::lane_count(hi - lo, a.lane_spacing));
  if (lanes > kMaxLanes) {
    c.fail(n, path, fmt::format("{:g} m makes {:.0f} lanes across the area's {:g} m; at most {} (a spacing of at least "
                                "{:g} m)",
                                a.lane_spacing, lanes, hi - lo, kMaxLanes, (hi - lo) / kMaxLanes));
  }
}

// An obstacle must touch the survey area: one entirely outside it is a typo
// (a sign, a unit) and would silently change nothing.
void check_overlaps_area(const Ctx& c, const YAML::Node& n, const std::string& path, const guidance::Obstacle& o,
                         const std::vector<Vec2>& area) {
  const std::vector<Vec2> ccw = guidance::checked_convex_polygon(area, "area.polygon");
  double gap = 0;
  if (const auto* ci = std::get_if<guidance::Circle>(&o)) {
    gap = guidance::signed_distance(ccw, ci->center) - ci->radius;
  } else {
    const auto& v = std::get<guidance::ConvexPolygon>(o).vertices;
    gap = INFINITY;
    for (std::size_t i = 0; i < v.size(); ++i) gap = std::min(gap, guidance::segment_distance(ccw, v[i], v[(i + 1) % v.size()]));
    // The obstacle may also contain the whole area.
    if (gap > 0 && guidance::obstacle_distance(o, ccw.front()) < 0) gap = 0;
  }
  if (gap > 0) {
    c.fail(n, path, fmt::format("lies entirely outside the area (its nearest point is {:.2f} m from area.polygon); "
                                "an obstacle must overlap the survey area",
                                gap));
  }
}

// Starts: near the area, outside every obstacle, and apart by the minimum separation.
void check_starts(const Ctx& c, const YAML::Node& n, const std::string& path, const Scenario& s) {
  Vec2 lo = s.area.polygon.front(), hi = lo;
  for (const auto& p : s.area.polygon) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (std::size_t i = 0; i < s.fleet.size(); ++i) {
    const std::string key = at_index(path, i) + ".start";
    const YAML::Node at = n[i]["start"];
    const Vec2 p(s.fleet[i].start.x, s.fleet[i].start.y);
    const Vec2 out = (lo - p).cwiseMax(p - hi).cwiseMax(Vec2::Zero());
    if (out.norm() > kMaxStartOffset) {
      c.fail(at, key, fmt::format("{:.0f} m outside the area's bounding box; at most {:g} m", out.norm(), kMaxStartOffset));
    }
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
      const double d = guidance::obstacle_distance(s.obstacles[k], p);
      if (d < 0) c.fail(at, key, fmt::format("inside obstacles[{}] ({:.2f} m from its boundary)", k, -d));
    }
    for (std::size_t j = 0; j < i; ++j) {
      const double d = (p - Vec2(s.fleet[j].start.x, s.fleet[j].start.y)).norm();
      if (d < s.min_separation) {
        c.fail(at, key, fmt::format("{:.2f} m from {} ('{}'), below min_separation = {:g} m", d, at_index(path, j),
                                    s.fleet[j].name, s.min_separation));
      }
    }
  }
}

// --- writing -------------------------------------------------------------------

std::string num(double v) { return fmt::format("{}", v); }

// The shortest decimal number of degrees that reads back to exactly `rad`
// (found among the doubles next to rad_to_deg(rad); exact for every angle
// that was read from a file).
std::string degrees(double rad) {
  const double d = rad_to_deg(rad);
  std::string best;
  double lo = d, hi = d;
  for (int k = 0; k <= 16; ++k) {
    for (double cand : {lo, hi}) {
      if (deg_to_rad(cand) != rad) continue;
      const std::string s = num(cand);
      if (best.empty() || s.size() < best.size()) best = s;
    }
    lo = std::nextafter(lo, -INFINITY);
    hi = std::nextafter(hi, INFINITY);
  }
  return best.empty() ? fmt::format("{:.17g}", d) : best;
}

std::string str(const std::string& s) {
  const bool plain = !s.empty() && s != "null" && s != "Null" && s != "NULL" && s != "~" && s.front() != '-' &&
                     std::all_of(s.begin(), s.end(), [](char ch) {
                       return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '/' ||
                              ch == '-';
                     });
  if (plain) return s;
  std::string out = "\"";
  for (char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\x{:02x}", u);
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string pt(const Vec2& p) { return fmt::format("[{}, {}]", num(p.x()), num(p.y())); }
std::string pts(const std::vector<Vec2>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + pt(v[i]);
  return out + "]";
}
std::string row(const double* v, int n) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) out += (i ? ", " : "") + num(v[i]);
  return out + "]";
}
std::string found(const std::string& location) { return location.empty() ? "" : "  # read from " + location; }

}  // namespace

// --- resolver ----------------------------------------------------------------------

ResourceResolver::ResourceResolver(std::vector<fs::path> roots, bool builtin)
    : roots_(std::move(roots)), builtin_(builtin) {}

ResourceResolver ResourceResolver::standard() { return ResourceResolver({fs::path(SHOAL_SOURCE_DIR)}, true); }

ResourceResolver ResourceResolver::builtin_only() {
  ResourceResolver r({}, true);
  r.disk_ = false;
  return r;
}

std::optional<Resolved> ResourceResolver::resolve(const std::string& ref, const fs::path& base_dir) const {
  const fs::path r(ref);
  if (ref.empty()) return std::nullopt;
  if (r.is_absolute()) {
    if (!disk_) return std::nullopt;
    if (auto t = read_disk(r)) return Resolved{std::move(*t), r.string()};
    return std::nullopt;
  }
  if (disk_) {
    const fs::path here = base_dir / r;
    if (auto t = read_disk(here)) return Resolved{std::move(*t), here.string()};
    for (const auto& root : roots_) {
      const fs::path there = root / r;
      if (auto t = read_disk(there)) return Resolved{std::move(*t), there.string()};
    }
  }
  if (builtin_) {
    // Built-in copies are keyed by project-relative path: try the reference
    // relative to the scenario's folder (when that folder is itself
    // project-relative, or inside a root), then relative to the project.
    std::vector<fs::path> keys;
    if (base_dir.is_relative()) {
      keys.push_back((base_dir / r).lexically_normal());
    } else {
      for (const auto& root : roots_) {
        const fs::path rel = base_dir.lexically_normal().lexically_relative(root.lexically_normal());
        if (rel == "." || stays_inside(rel)) keys.push_back((rel / r).lexically_normal());
      }
    }
    keys.push_back(r.lexically_normal());
    for (const auto& k : keys) {
      if (!stays_inside(k)) continue;
      if (auto t = find_builtin(k.generic_string())) return Resolved{std::string(*t), kBuiltinPrefix + k.generic_string()};
    }
  }
  return std::nullopt;
}

std::string ResourceResolver::search_list(const std::string& ref, const fs::path& base_dir) const {
  const fs::path r(ref);
  std::vector<std::string> where;
  if (disk_) {
    if (r.is_absolute()) {
      where.push_back(r.string());
    } else {
      where.push_back((base_dir / r).string());
      for (const auto& root : roots_) where.push_back((root / r).string());
    }
  }
  if (builtin_ && r.is_relative()) where.push_back("the built-in copies");
  std::string out;
  for (const auto& w : where) out += (out.empty() ? "" : ", ") + w;
  return out.empty() ? "nowhere" : out;
}

// --- scenario ----------------------------------------------------------------------

Scenario load_scenario(const std::string& path, const ResourceResolver& resolver) {
  const auto text = read_disk(path);
  if (!text) throw InputError(path, 0, "cannot open scenario file");
  return parse_scenario(*text, path, resolver);
}

Scenario parse_scenario(const std::string& text, const std::string& source, const ResourceResolver& resolver) {
  std::string where = source;
  if (where.rfind(kBuiltinPrefix, 0) == 0) where = where.substr(std::string(kBuiltinPrefix).size());
  const Ctx c{source, fs::path(where).parent_path(), resolver};

  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, fmt::format("YAML syntax error: {}", e.msg));
  }
  const Map top(c, root, "",
                {"name", "seed", "duration", "control_period", "integrator_substep", "area", "obstacles", "current",
                 "formation", "fleet", "gains", "sensors", "link", "supervisors", "detour_clearance", "wait_timeout"},
                {"link_outages", "min_separation", "min_coverage"});
  Scenario s;
  s.source = source;
  s.name = string_value(c, top["name"], "name");
  s.seed = whole_number(c, top["seed"], "seed");
  s.duration = within(c, top["duration"], "duration", 0, kMaxDuration, "s", true);
  s.control_period = within(c, top["control_period"], "control_period", 0, kMaxControlPeriod, "s", true);
  s.integrator_substep = within(c, top["integrator_substep"], "integrator_substep", kMinSubstep, kMaxControlPeriod, "s");
  if (s.integrator_substep > s.control_period) {
    c.fail(top["integrator_substep"], "integrator_substep",
           fmt::format("{} s is longer than control_period = {} s (sub-steps divide a period)", s.integrator_substep,
                       s.control_period));
  }
  {
    const Map m(c, top["area"], "area", {"polygon", "lane_heading_deg", "first_turn", "lane_spacing"});
    s.area.polygon = polygon(c, m["polygon"], m.path("polygon"));
    check_area_extent(c, m["polygon"], m.path("polygon"), s.area.polygon);
    s.area.lane_heading = deg_to_rad(within(c, m["lane_heading_deg"], m.path("lane_heading_deg"), -360, 360, "degrees"));
    s.area.first_turn = word(c, m["first_turn"], m.path("first_turn"), {"left", "right"}) == "left"
                            ? guidance::Side::Left
                            : guidance::Side::Right;
    s.area.lane_spacing = positive(c, m["lane_spacing"], m.path("lane_spacing"), "m");
    check_lane_count(c, m["lane_spacing"], m.path("lane_spacing"), s.area);
  }
  {
    const YAML::Node& n = top["obstacles"];
    if (!n.IsSequence()) c.fail(n, "obstacles", "expected a list (possibly empty: [])");
    for (std::size_t i = 0; i < n.size(); ++i) {
      s.obstacles.push_back(parse_obstacle(c, n[i], at_index("obstacles", i)));
      check_overlaps_area(c, n[i], at_index("obstacles", i), s.obstacles.back(), s.area.polygon);
    }
  }
  s.current = parse_current_spec(c, top["current"], "current");
  {
    const Map m(c, top["formation"], "formation", {"slot_distance", "slot_bearing"});
    s.slot.distance = within(c, m["slot_distance"], m.path("slot_distance"), 0, kMaxDistance, "m", true);
    s.slot.bearing = number(c, m["slot_bearing"], m.path("slot_bearing"));
    if (!(s.slot.bearing > 0 && s.slot.bearing < M_PI / 2)) {
      c.fail(m["slot_bearing"], m.path("slot_bearing"),
             fmt::format("must be in (0, pi/2) rad (the magnitude of theta*; the side is the formation's), got {}",
                         s.slot.bearing));
    }
  }
  if (top.has("min_coverage")) s.min_coverage = within(c, top["min_coverage"], "min_coverage", 0, 1, "");
  if (top.has("min_separation")) {
    s.min_separation = within(c, top["min_separation"], "min_separation", 0, kMaxDistance, "m", true);
  }
  parse_fleet(c, top["fleet"], "fleet", s);
  if (s.fleet.size() > static_cast<std::size_t>(kMaxFleet)) {
    c.fail(top["fleet"], "fleet", fmt::format("{} vehicles; at most {}", s.fleet.size(), kMaxFleet));
  }
  if (s.duration / s.control_period * double(s.fleet.size()) > kMaxSamples) {
    c.fail(top["duration"], "duration",
           fmt::format("{:g} s of {:g} s periods for {} vehicles records {:.3g} samples; at most {:g} (a duration of at "
                       "most {:.0f} s)",
                       s.duration, s.control_period, s.fleet.size(), s.duration / s.control_period * double(s.fleet.size()),
                       kMaxSamples, kMaxSamples * s.control_period / double(s.fleet.size())));
  }
  check_starts(c, top["fleet"], "fleet", s);
  {
    const Resolved r = referenced(c, top["gains"], "gains", &s.gains_file);
    s.gains = parse_referenced(c, top["gains"], "gains", [&] { return control::parse_gains(r.text, r.location); });
    if (s.gains.h != s.control_period) {
      c.fail(top["control_period"], "control_period",
             fmt::format("{} s differs from h = {} s in the gains file {} (gains are designed for one period)",
                         s.control_period, s.gains.h, r.location));
    }
  }
  {
    const Map m(c, top["sensors"], "sensors", {"sonar", "navigation_noise_scale", "swath_width"});
    {
      const Map r(c, m["sonar"], m.path("sonar"), {"range", "half_fov_deg", "range_noise", "detection_margin"});
      auto& o = s.sensors.sonar;
      o.range = within(c, r["range"], r.path("range"), 0, kMaxDistance, "m", true);
      const double fov = number(c, r["half_fov_deg"], r.path("half_fov_deg"));
      if (!(fov > 0 && fov <= 180)) c.fail(r["half_fov_deg"], r.path("half_fov_deg"), fmt::format("must be in (0, 180] degrees, got {}", fov));
      o.half_fov = deg_to_rad(fov);
      o.range_noise = within(c, r["range_noise"], r.path("range_noise"), 0, kMaxDistance, "m");
      o.detection_margin = within(c, r["detection_margin"], r.path("detection_margin"), 0, kMaxDistance, "m");
    }
    s.sensors.navigation_noise_scale =
        within(c, m["navigation_noise_scale"], m.path("navigation_noise_scale"), 0, kMaxNoiseScale, "");
    s.sensors.swath_width = within(c, m["swath_width"], m.path("swath_width"), 0, kMaxDistance, "m", true);
  }
  {
    const Map m(c, top["link"], "link", {"range", "delay", "loss_rate"}, {"resend_period"});
    s.link.range = within(c, m["range"], m.path("range"), 0, kMaxLinkRange, "m", true);
    s.link.delay = within(c, m["delay"], m.path("delay"), 0, kMaxDuration, "s");
    s.link.loss_rate = number(c, m["loss_rate"], m.path("loss_rate"));
    if (!(s.link.loss_rate >= 0 && s.link.loss_rate <= 1)) {
      c.fail(m["loss_rate"], m.path("loss_rate"), fmt::format("must be a probability in [0, 1], got {}", s.link.loss_rate));
    }
    if (m.has("resend_period")) {
      s.link.resend_period = within(c, m["resend_period"], m.path("resend_period"), 0, kMaxDuration, "s", true);
    }
  }
  if (top.has("link_outages")) {
    const YAML::Node& n = top["link_outages"];
    if (!n.IsSequence()) c.fail(n, "link_outages", "expected a list (possibly empty: [])");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = at_index("link_outages", i);
      const Map m(c, n[i], p, {"vehicle", "from", "to"});
      LinkOutage o;
      o.vehicle = string_value(c, m["vehicle"], m.path("vehicle"));
      if (std::none_of(s.fleet.begin(), s.fleet.end(), [&](const VehicleSpec& v) { return v.name == o.vehicle; })) {
        c.fail(m["vehicle"], m.path("vehicle"), fmt::format("unknown vehicle '{}'", o.vehicle));
      }
      o.from = within(c, m["from"], m.path("from"), 0, kMaxDuration, "s");
      o.to = within(c, m["to"], m.path("to"), 0, kMaxDuration, "s");
      if (!(o.to > o.from)) c.fail(m["to"], m.path("to"), fmt::format("must be later than from = {} s, got {}", o.from, o.to));
      s.link_outages.push_back(std::move(o));
    }
  }
  {
    const Map m(c, top["supervisors"], "supervisors", {"leader_plant", "leader_spec", "follower_plant", "follower_spec"},
                {"relay_plant", "relay_spec"});
    auto& sv = s.supervisors;
    for (auto [key, slot] : {std::pair{"leader_plant", &sv.leader_plant}, std::pair{"leader_spec", &sv.leader_spec},
                             std::pair{"follower_plant", &sv.follower_plant}, std::pair{"follower_spec", &sv.follower_spec},
                             std::pair{"relay_plant", &sv.relay_plant}, std::pair{"relay_spec", &sv.relay_spec}}) {
      if (m.has(key)) {
        slot->model = parse_model(c, m[key], m.path(key), *slot);
      } else {
        // The optional relay models: the shipped ones, found as a reference would be.
        const YAML::Node ref(std::string("models/des/") + key + ".yaml");
        slot->model = parse_model(c, ref, m.path(key), *slot);
      }
    }
  }
  s.detour_clearance = within(c, top["detour_clearance"], "detour_clearance", 0, kMaxDistance, "m", true);
  s.wait_timeout = within(c, top["wait_timeout"], "wait_timeout", 0, kMaxDuration, "s", true);
  return s;
}

Scenario default_scenario() {
  const auto text = builtin_file(kDefaultScenario);
  if (!text) throw InputError(kDefaultScenario, 0, "the built-in copy is missing (a build problem)");
  return parse_scenario(std::string(*text), std::string(kBuiltinPrefix) + kDefaultScenario,
                        ResourceResolver::builtin_only());
}

std::vector<std::string> builtin_files() {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < detail::kBuiltinFileCount; ++i) out.emplace_back(detail::kBuiltinFiles[i].path);
  return out;
}

std::optional<std::string_view> builtin_file(const std::string& relative_path) { return find_builtin(relative_path); }

// --- writing -------------------------------------------------------------------------

std::string write_scenario(const Scenario& s) {
  std::string o;
  auto line = [&o](const std::string& l) { o += l + "\n"; };
  line("# Effective scenario, as read (shoal; schema in docs/scenario.md).");
  if (!s.source.empty()) line("# Read from " + s.source);
  line("name: " + str(s.name));
  line(fmt::format("seed: {}", s.seed));
  line("duration: " + num(s.duration) + "  # s");
  line("control_period: " + num(s.control_period) + "  # s");
  line("integrator_substep: " + num(s.integrator_substep) + "  # s");
  line("area:");
  line("  polygon: " + pts(s.area.polygon));
  line("  lane_heading_deg: " + degrees(s.area.lane_heading));
  line(std::string("  first_turn: ") + (s.area.first_turn == guidance::Side::Left ? "left" : "right"));
  line("  lane_spacing: " + num(s.area.lane_spacing));
  if (s.obstacles.empty()) line("obstacles: []");
  else line("obstacles:");
  for (const auto& ob : s.obstacles) {
    if (const auto* ci = std::get_if<guidance::Circle>(&ob)) {
      line(fmt::format("  - {{kind: circle, center: {}, radius: {}}}", pt(ci->center), num(ci->radius)));
    } else {
      line(fmt::format("  - {{kind: polygon, vertices: {}}}", pts(std::get<guidance::ConvexPolygon>(ob).vertices)));
    }
  }
  {
    using Kind = vehicle::Current::Kind;
    const auto& c = s.current;
    switch (c.kind) {
      case Kind::None: line("current: {kind: none}"); break;
      case Kind::Uniform: line(fmt::format("current: {{kind: uniform, velocity: [{}, {}]}}", num(c.vx), num(c.vy))); break;
      case Kind::Linear:
        line("current:");
        line("  kind: linear");
        line(fmt::format("  velocity: [{}, {}]", num(c.vx), num(c.vy)));
        line(fmt::format("  origin: [{}, {}]", num(c.x0), num(c.y0)));
        line(fmt::format("  gradient: [[{}, {}], [{}, {}]]", num(c.dvx_dx), num(c.dvx_dy), num(c.dvy_dx), num(c.dvy_dy)));
        break;
      case Kind::Grid: {
        const auto& g = c.grid;
        line("current:");
        line("  kind: grid");
        line(fmt::format("  origin: [{}, {}]", num(g.x0), num(g.y0)));
        line(fmt::format("  spacing: [{}, {}]", num(g.dx), num(g.dy)));
        for (const auto* table : {&g.vx, &g.vy}) {
          line(table == &g.vx ? "  vx:" : "  vy:");
          for (int j = 0; j < g.ny; ++j) line("    - " + row(table->data() + static_cast<std::size_t>(j) * g.nx, g.nx));
        }
        break;
      }
    }
  }
  line(fmt::format("formation: {{slot_distance: {}, slot_bearing: {}}}", num(s.slot.distance), num(s.slot.bearing)));
  line("fleet:");
  for (const auto& v : s.fleet) {
    line("  - name: " + str(v.name));
    line("    vehicle: " + str(v.vehicle_file) + found(v.params.source));
    line(fmt::format("    start: [{}, {}, {}, {}]  # x m, y m, heading deg, speed m/s", num(v.start.x), num(v.start.y),
                     degrees(v.start.psi), num(v.start.u)));
    line(std::string("    role: ") + (v.role == Role::Leader ? "leader" : "follower"));
    if (v.role == Role::Follower) line("    leader: " + str(v.leader));
  }
  line("gains: " + str(s.gains_file) + found(s.gains.source));
  line("sensors:");
  {
    const auto& r = s.sensors.sonar;
    line(fmt::format("  sonar: {{range: {}, half_fov_deg: {}, range_noise: {}, detection_margin: {}}}", num(r.range),
                     degrees(r.half_fov), num(r.range_noise), num(r.detection_margin)));
  }
  line("  navigation_noise_scale: " + num(s.sensors.navigation_noise_scale));
  line("  swath_width: " + num(s.sensors.swath_width));
  line(fmt::format("link: {{range: {}, delay: {}, loss_rate: {}, resend_period: {}}}", num(s.link.range),
                   num(s.link.delay), num(s.link.loss_rate), num(s.link.resend_period)));
  if (s.link_outages.empty()) line("link_outages: []");
  else line("link_outages:");
  for (const auto& l : s.link_outages) {
    line(fmt::format("  - {{vehicle: {}, from: {}, to: {}}}", str(l.vehicle), num(l.from), num(l.to)));
  }
  line("supervisors:");
  const auto& sv = s.supervisors;
  for (auto [key, m] : {std::pair{"leader_plant", &sv.leader_plant}, std::pair{"leader_spec", &sv.leader_spec},
                        std::pair{"follower_plant", &sv.follower_plant}, std::pair{"follower_spec", &sv.follower_spec},
                        std::pair{"relay_plant", &sv.relay_plant}, std::pair{"relay_spec", &sv.relay_spec}}) {
    line(fmt::format("  {}: {}{}", key, str(m->file), found(m->model.source())));
  }
  line("detour_clearance: " + num(s.detour_clearance) + "  # m");
  line("wait_timeout: " + num(s.wait_timeout) + "  # s");
  line("min_separation: " + num(s.min_separation) + "  # m");
  line("min_coverage: " + num(s.min_coverage) + "  # share of the area outside obstacles");
  return o;
}

// --- comparison ------------------------------------------------------------------------

std::vector<std::string> differences(const Scenario& a, const Scenario& b) {
  std::vector<std::string> d;
  auto cmp = [&d](const std::string& key, const auto& x, const auto& y) {
    if (!(x == y)) d.push_back(key);
  };
  auto cmp_pts = [&](const std::string& key, const std::vector<Vec2>& x, const std::vector<Vec2>& y) {
    bool same = x.size() == y.size();
    for (std::size_t i = 0; same && i < x.size(); ++i) same = x[i] == y[i];
    if (!same) d.push_back(key);
  };
  cmp("name", a.name, b.name);
  cmp("seed", a.seed, b.seed);
  cmp("duration", a.duration, b.duration);
  cmp("control_period", a.control_period, b.control_period);
  cmp("integrator_substep", a.integrator_substep, b.integrator_substep);
  cmp_pts("area.polygon", a.area.polygon, b.area.polygon);
  cmp("area.lane_heading", a.area.lane_heading, b.area.lane_heading);
  cmp("area.first_turn", a.area.first_turn, b.area.first_turn);
  cmp("area.lane_spacing", a.area.lane_spacing, b.area.lane_spacing);
  if (a.obstacles.size() != b.obstacles.size()) {
    d.push_back("obstacles");
  } else {
    for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
      const auto& x = a.obstacles[i];
      const auto& y = b.obstacles[i];
      const std::string k = at_index("obstacles", i);
      if (x.index() != y.index()) {
        d.push_back(k);
      } else if (const auto* cx = std::get_if<guidance::Circle>(&x)) {
        const auto& cy = std::get<guidance::Circle>(y);
        if (!(cx->center == cy.center) || cx->radius != cy.radius) d.push_back(k);
      } else {
        cmp_pts(k, std::get<guidance::ConvexPolygon>(x).vertices, std::get<guidance::ConvexPolygon>(y).vertices);
      }
    }
  }
  {
    const auto& x = a.current;
    const auto& y = b.current;
    const bool same = x.kind == y.kind && x.vx == y.vx && x.vy == y.vy && x.x0 == y.x0 && x.y0 == y.y0 &&
                      x.dvx_dx == y.dvx_dx && x.dvx_dy == y.dvx_dy && x.dvy_dx == y.dvy_dx && x.dvy_dy == y.dvy_dy &&
                      x.grid.x0 == y.grid.x0 && x.grid.y0 == y.grid.y0 && x.grid.dx == y.grid.dx &&
                      x.grid.dy == y.grid.dy && x.grid.nx == y.grid.nx && x.grid.ny == y.grid.ny &&
                      x.grid.vx == y.grid.vx && x.grid.vy == y.grid.vy;
    if (!same) d.push_back("current");
  }
  cmp("formation.slot_distance", a.slot.distance, b.slot.distance);
  cmp("formation.slot_bearing", a.slot.bearing, b.slot.bearing);
  if (a.fleet.size() != b.fleet.size()) {
    d.push_back("fleet");
  } else {
    for (std::size_t i = 0; i < a.fleet.size(); ++i) {
      const auto& x = a.fleet[i];
      const auto& y = b.fleet[i];
      const std::string k = at_index("fleet", i);
      cmp(k + ".name", x.name, y.name);
      cmp(k + ".vehicle", x.vehicle_file, y.vehicle_file);
      const auto& p = x.params;
      const auto& q = y.params;
      const bool same_params = p.name == q.name && p.stand_in == q.stand_in && p.m == q.m && p.Iz == q.Iz &&
                               p.X_udot == q.X_udot && p.Y_vdot == q.Y_vdot && p.N_rdot == q.N_rdot &&
                               p.X_uu == q.X_uu && p.X_vv == q.X_vv && p.Y_uv == q.Y_uv && p.Y_r == q.Y_r &&
                               p.Y_vv == q.Y_vv && p.N_uv == q.N_uv && p.N_vv == q.N_vv && p.N_ur == q.N_ur &&
                               p.max_speed == q.max_speed;
      if (!same_params) d.push_back(k + ".vehicle (parameters)");
      const auto& s = x.start;
      const auto& t = y.start;
      if (!(s.x == t.x && s.y == t.y && s.psi == t.psi && s.u == t.u && s.v == t.v && s.r == t.r)) {
        d.push_back(k + ".start");
      }
      cmp(k + ".role", x.role, y.role);
      cmp(k + ".leader", x.leader, y.leader);
      cmp(k + ".leader_index", x.leader_index, y.leader_index);
    }
  }
  cmp("gains", a.gains_file, b.gains_file);
  {
    const auto& g = a.gains;
    const auto& h = b.gains;
    const auto& pf = g.path_following;
    const auto& qf = h.path_following;
    const auto& fg = g.formation;
    const auto& fh = h.formation;
    const auto& ag = g.gathering;
    const auto& ah = h.gathering;
    const bool same = g.certified == h.certified && g.h == h.h && g.nominal_speed == h.nominal_speed &&
                      g.saturation.force == h.saturation.force && g.saturation.torque == h.saturation.torque &&
                      pf.k1 == qf.k1 && pf.k2 == qf.k2 && pf.k3 == qf.k3 && pf.k4 == qf.k4 && pf.k5 == qf.k5 &&
                      pf.k6 == qf.k6 && pf.s1_limit == qf.s1_limit && pf.y1_limit == qf.y1_limit &&
                      pf.ds_limit == qf.ds_limit && pf.pace_gain == qf.pace_gain && fg.k1 == fh.k1 &&
                      fg.k2 == fh.k2 && fg.k3 == fh.k3 && fg.k4 == fh.k4 && fg.mu == fh.mu &&
                      fg.lambda_s == fh.lambda_s && fg.lambda_theta == fh.lambda_theta && fg.a_s == fh.a_s &&
                      fg.a_theta == fh.a_theta && fg.b_s == fh.b_s && fg.b_theta == fh.b_theta &&
                      ag.speed_gain == ah.speed_gain && ag.max_extra_speed == ah.max_extra_speed &&
                      ag.handover_ds == ah.handover_ds && ag.handover_dtheta == ah.handover_dtheta &&
                      ag.lookahead == ah.lookahead && ag.speed_feedback == ah.speed_feedback &&
                      ag.course_feedback == ah.course_feedback && ag.rate_feedback == ah.rate_feedback &&
                      ag.keep_clear == ah.keep_clear;
    if (!same) d.push_back("gains (values)");
  }
  cmp("sensors.sonar.range", a.sensors.sonar.range, b.sensors.sonar.range);
  cmp("sensors.sonar.half_fov", a.sensors.sonar.half_fov, b.sensors.sonar.half_fov);
  cmp("sensors.sonar.range_noise", a.sensors.sonar.range_noise, b.sensors.sonar.range_noise);
  cmp("sensors.sonar.detection_margin", a.sensors.sonar.detection_margin, b.sensors.sonar.detection_margin);
  cmp("sensors.navigation_noise_scale", a.sensors.navigation_noise_scale, b.sensors.navigation_noise_scale);
  cmp("sensors.swath_width", a.sensors.swath_width, b.sensors.swath_width);
  cmp("link.range", a.link.range, b.link.range);
  cmp("link.delay", a.link.delay, b.link.delay);
  cmp("link.loss_rate", a.link.loss_rate, b.link.loss_rate);
  cmp("link.resend_period", a.link.resend_period, b.link.resend_period);
  if (a.link_outages.size() != b.link_outages.size()) {
    d.push_back("link_outages");
  } else {
    for (std::size_t i = 0; i < a.link_outages.size(); ++i) {
      const auto& x = a.link_outages[i];
      const auto& y = b.link_outages[i];
      if (x.vehicle != y.vehicle || x.from != y.from || x.to != y.to) d.push_back(at_index("link_outages", i));
    }
  }
  const auto& sa = a.supervisors;
  const auto& sb = b.supervisors;
  for (auto [key, x, y] : {std::tuple{"leader_plant", &sa.leader_plant, &sb.leader_plant},
                           std::tuple{"leader_spec", &sa.leader_spec, &sb.leader_spec},
                           std::tuple{"follower_plant", &sa.follower_plant, &sb.follower_plant},
                           std::tuple{"follower_spec", &sa.follower_spec, &sb.follower_spec},
                           std::tuple{"relay_plant", &sa.relay_plant, &sb.relay_plant},
                           std::tuple{"relay_spec", &sa.relay_spec, &sb.relay_spec}}) {
    const std::string k = std::string("supervisors.") + key;
    cmp(k, x->file, y->file);
    if (des::write_yaml(x->model) != des::write_yaml(y->model)) d.push_back(k + " (model)");
  }
  cmp("detour_clearance", a.detour_clearance, b.detour_clearance);
  cmp("wait_timeout", a.wait_timeout, b.wait_timeout);
  cmp("min_separation", a.min_separation, b.min_separation);
  cmp("min_coverage", a.min_coverage, b.min_coverage);
  return d;
}

}  // namespace shoal::scenario
