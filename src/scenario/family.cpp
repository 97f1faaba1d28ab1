#include "scenario/family.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "common/input_error.h"
#include "common/random.h"
#include "guidance/lawnmower.h"
#include "scenario/scenario_io.h"

namespace shoal::scenario {

namespace {

using guidance::Vec2;

// SplitMix64's finalizer: the family's draws come from a stream unrelated to
// the mission's own (which is seeded with the same number).
std::uint64_t mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : noise_(mix(seed)) {}
  double unit() { return noise_.unit(); }                         // [0, 1)
  double in(double lo, double hi) { return lo + (hi - lo) * unit(); }  // [lo, hi)
  int below(int n) { return std::min(n - 1, static_cast<int>(unit() * n)); }  // 0..n-1
  bool chance(double p) { return unit() < p; }

 private:
  BoundedNoise noise_;
};

// x rounded to a multiple of 1/per: k / per is the double nearest the short
// decimal, so the writer prints that decimal.
double rounded(double x, double per) { return std::round(x * per) / per; }
double floored(double x, double per) { return std::floor(x * per) / per; }
double truncated(double x, double per) { return std::trunc(x * per) / per; }
Vec2 rounded(const Vec2& p) { return {rounded(p.x(), 100), rounded(p.y(), 100)}; }  // cm

Vec2 unit_vector(double rad) { return {std::cos(rad), std::sin(rad)}; }
Vec2 normal(const Vec2& d) { return {-d.y(), d.x()}; }  // to the left

// Points on an ellipse with semi-axes a, b along u and normal(u) about c, at
// angles in increasing order: a convex polygon.
std::vector<Vec2> on_ellipse(const Vec2& c, double a, double b, const Vec2& u, const std::vector<double>& angles) {
  std::vector<Vec2> out;
  for (double t : angles) out.push_back(rounded(c + a * std::cos(t) * u + b * std::sin(t) * normal(u)));
  return out;
}

// n angles around the circle, each jittered by up to a quarter of the even
// spacing: consecutive ones stay at least half the spacing apart.
std::vector<double> jittered_angles(Draw& d, int n) {
  std::vector<double> t;
  const double step = 2 * M_PI / n, phase = d.in(0, step);
  for (int i = 0; i < n; ++i) t.push_back(phase + i * step + d.in(-0.25, 0.25) * step);
  return t;
}

double circumradius(const guidance::Obstacle& o, const Vec2& c) {
  if (const auto* ci = std::get_if<guidance::Circle>(&o)) return ci->radius;
  double r = 0;
  for (const auto& v : std::get<guidance::ConvexPolygon>(o).vertices) r = std::max(r, (v - c).norm());
  return r;
}

// A point of the obstacle at least `depth` inside the area: then it overlaps
// the area, as the reader requires.
bool overlaps(const guidance::Obstacle& o, const Vec2& c, const std::vector<Vec2>& area, double depth) {
  if (const auto* ci = std::get_if<guidance::Circle>(&o)) {
    return guidance::signed_distance(area, ci->center) - ci->radius <= -depth;
  }
  if (guidance::signed_distance(area, c) <= -depth) return true;
  for (const auto& v : std::get<guidance::ConvexPolygon>(o).vertices) {
    if (guidance::signed_distance(area, v) <= -depth) return true;
  }
  return false;
}

// A circle, a rough convex polygon (3 to 6 corners) or a wall (a long thin
// rectangle), about c, of extent up to r_max.
guidance::Obstacle obstacle_shape(Draw& d, const Vec2& c, double r_max) {
  const int kind = d.below(3);
  if (kind == 0) return guidance::Circle{c, rounded(d.in(3, r_max), 10)};
  if (kind == 1) {
    const double r = d.in(3, r_max);
    return guidance::ConvexPolygon{on_ellipse(c, r, r, Vec2(1, 0), jittered_angles(d, 3 + d.below(4)))};
  }
  const double half_length = d.in(3, r_max), half_width = d.in(1, 4);
  const Vec2 u = unit_vector(d.in(0, M_PI)), n = normal(u);
  return guidance::ConvexPolygon{{rounded(c - half_length * u - half_width * n), rounded(c + half_length * u - half_width * n),
                                  rounded(c + half_length * u + half_width * n), rounded(c - half_length * u + half_width * n)}};
}

}  // namespace

Scenario plausible_scenario(std::uint64_t seed, const FamilyOptions& o) { return plausible_scenario(seed, o, nullptr); }

Scenario plausible_scenario(std::uint64_t seed, const FamilyOptions& o, FamilyDraw* draw_out) {
  if (o.trees) {
    throw std::invalid_argument(
        "FamilyOptions::trees is not yet supported: a tree needs per-follower formation slots, which the scenario "
        "schema does not have (one slot for every follower)");
  }
  if (o.model_mismatch) {
    throw std::invalid_argument(
        "FamilyOptions::model_mismatch is not yet supported: the scenario schema has no plant model apart from the "
        "controllers' nominal one");
  }
  if (!(o.min_vehicles >= 2 && o.min_vehicles <= o.max_vehicles) || o.max_obstacles < 0 ||
      !(o.min_side > 0 && o.min_side <= o.max_side && o.max_side <= kMaxAreaExtent / 2) ||
      !(o.max_area >= o.min_side * o.min_side) || !(o.max_current >= 0) || !(o.max_loss_rate >= 0 && o.max_loss_rate <= 1) ||
      !(o.max_delay >= 0) || !(o.max_outage >= 10) || !(o.max_obstacle_radius >= 3)) {
    throw std::invalid_argument("FamilyOptions: inconsistent ranges");
  }
  Draw d(seed);
  FamilyDraw info;
  // Read once: the built-in copies do not change while the program runs.
  static const Scenario kBase = default_scenario();
  Scenario s = kBase;
  s.name = fmt::format("family-{}", seed);
  s.seed = seed;
  s.source.clear();

  // --- the fleet's size decides the swath, so the lane spacing -------------
  const int n = o.min_vehicles + d.below(o.max_vehicles - o.min_vehicles + 1);
  // A left (or right) formation spreads the chain abeam by s* sin|theta*|
  // per follower (10 m with the paper's slot), and the outer vehicles' 20 m
  // swaths add 10 m on either side: 40 m for three vehicles, as the default
  // scenario reasons.
  const double abeam = s.slot.distance * std::sin(s.slot.bearing);
  const double behind = s.slot.distance * std::cos(s.slot.bearing);
  s.area.lane_spacing = std::round((n - 1) * abeam + 20);

  // --- the area -------------------------------------------------------------
  double a = d.in(o.min_side, o.max_side), b = d.in(o.min_side, o.max_side);
  if (a * b > o.max_area) b = std::max(o.min_side, o.max_area / a);
  const Vec2 centre(rounded(d.in(-500, 500), 1), rounded(d.in(-500, 500), 1));
  // Rotation in whole degrees; half the rectangles axis-aligned.
  const bool polygon = d.chance(o.polygon_share);
  double heading_deg = 0;
  if (!polygon) {
    info.shape = "rectangle";
    const double rot = d.chance(0.5) ? 0.0 : rounded(d.in(-90, 90), 1);
    info.rotation_deg = rot;
    const Vec2 u = unit_vector(deg_to_rad(rot)), v = normal(u);
    s.area.polygon = {rounded(centre - a / 2 * u - b / 2 * v), rounded(centre + a / 2 * u - b / 2 * v),
                      rounded(centre + a / 2 * u + b / 2 * v), rounded(centre - a / 2 * u + b / 2 * v)};
    // Lanes along a side: either way along either axis.
    heading_deg = rot + 90.0 * d.below(4);
  } else {
    const int corners = 5 + d.below(2);
    info.shape = corners == 5 ? "pentagon" : "hexagon";
    const double rot = rounded(d.in(-90, 90), 1);
    info.rotation_deg = rot;
    s.area.polygon = on_ellipse(centre, a / 2, b / 2, unit_vector(deg_to_rad(rot)), jittered_angles(d, corners));
    heading_deg = rounded(d.in(-180, 180), 1);
  }
  if (heading_deg > 180) heading_deg -= 360;
  s.area.lane_heading = deg_to_rad(heading_deg);
  s.area.first_turn = d.chance(0.5) ? guidance::Side::Left : guidance::Side::Right;

  guidance::LawnmowerSpec spec;  // as sim::mission_setup makes it
  spec.polygon = s.area.polygon;
  spec.heading = s.area.lane_heading;
  spec.spacing = s.area.lane_spacing;
  spec.first_turn = s.area.first_turn;
  const guidance::Lawnmower plan = guidance::plan_lawnmower(spec);
  const std::vector<Vec2> area = guidance::checked_convex_polygon(s.area.polygon, "area.polygon");

  // --- the fleet: the leader at the first lane's start, heading along it,
  // each follower in the left slot of the previous one (paper_sec4.yaml) ---
  const VehicleSpec model = s.fleet.front();
  const double speed =
      std::min(model.params.max_speed, d.chance(0.7) ? s.gains.nominal_speed : rounded(d.in(0, s.gains.nominal_speed), 10));
  const Vec2 along = unit_vector(s.area.lane_heading);
  s.fleet.clear();
  Vec2 p = plan.lanes.front().start;
  for (int i = 0; i < n; ++i) {
    VehicleSpec v;
    v.name = fmt::format("AUV{}", i);
    v.vehicle_file = model.vehicle_file;
    v.params = model.params;
    const Vec2 at = rounded(p);
    v.start.x = at.x();
    v.start.y = at.y();
    v.start.psi = s.area.lane_heading;
    v.start.u = speed;
    v.role = i == 0 ? Role::Leader : Role::Follower;
    if (i > 0) {
      v.leader = fmt::format("AUV{}", i - 1);
      v.leader_index = i - 1;
    }
    s.fleet.push_back(v);
    p += -behind * along + abeam * normal(along);
  }

  // --- obstacles -------------------------------------------------------------
  info.obstacles_drawn = d.below(o.max_obstacles + 1);
  s.obstacles.clear();
  std::vector<Vec2> centres;
  static const char* const kPlaces[] = {"inside", "on_lane", "lane_end", "border", "near_start"};
  const double r_max = o.max_obstacle_radius;
  for (int k = 0; k < info.obstacles_drawn; ++k) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const int place = d.below(5);
      Vec2 c;
      if (place == 0) {  // anywhere inside
        Vec2 lo = area.front(), hi = lo;
        for (const auto& q : area) {
          lo = lo.cwiseMin(q);
          hi = hi.cwiseMax(q);
        }
        c = Vec2(d.in(lo.x(), hi.x()), d.in(lo.y(), hi.y()));
        if (guidance::signed_distance(area, c) >= 0) continue;
      } else if (place == 1) {  // on a lane, at most r_max off it
        const auto& lane = plan.lanes[d.below(static_cast<int>(plan.lanes.size()))];
        const Vec2 u = (lane.end - lane.start).normalized();
        c = lane.start + d.unit() * (lane.end - lane.start) + d.in(-r_max, r_max) * normal(u);
      } else if (place == 2) {  // at a lane's end or start: by the U-turns
        const auto& lane = plan.lanes[d.below(static_cast<int>(plan.lanes.size()))];
        const Vec2 u = (lane.end - lane.start).normalized();
        const bool at_end = d.chance(0.5);
        const Vec2 tip = at_end ? lane.end : lane.start;
        const double past = d.in(-30, 10);  // > 0: beyond the lane, towards the turn
        c = tip + (at_end ? past : -past) * u + d.in(-0.5, 0.5) * s.area.lane_spacing * normal(u);
      } else if (place == 3) {  // straddling the border
        const int e = d.below(static_cast<int>(area.size()));
        const Vec2& q0 = area[e];
        const Vec2& q1 = area[(e + 1) % area.size()];
        c = q0 + d.unit() * (q1 - q0) + d.in(-0.6, 0.6) * r_max * normal((q1 - q0).normalized());
      } else {  // ahead of the leader on the first lane
        const auto& lane = plan.lanes.front();
        const Vec2 u = (lane.end - lane.start).normalized();
        c = lane.start + d.in(o.start_clearance, o.start_clearance + 80) * u + d.in(-0.5, 0.5) * s.area.lane_spacing * normal(u);
      }
      c = rounded(c);
      const guidance::Obstacle ob = obstacle_shape(d, c, r_max);
      if (!overlaps(ob, c, area, 0.5)) continue;
      bool ok = true;
      for (const auto& v : s.fleet) {
        ok = ok && guidance::obstacle_distance(ob, Vec2(v.start.x, v.start.y)) >= o.start_clearance;
      }
      const double r = circumradius(ob, c);
      for (std::size_t j = 0; ok && j < centres.size(); ++j) {
        ok = (c - centres[j]).norm() - r - circumradius(s.obstacles[j], centres[j]) >= o.obstacle_gap;
      }
      if (!ok) continue;
      s.obstacles.push_back(ob);
      centres.push_back(c);
      info.obstacle_places.emplace_back(kPlaces[place]);
      break;
    }
  }

  // --- current, link, outages ---------------------------------------------
  s.current = CurrentSpec{};
  if (d.chance(0.8)) {
    const double speed_c = d.in(0, o.max_current), dir = d.in(-M_PI, M_PI);
    s.current.kind = vehicle::Current::Kind::Uniform;
    s.current.vx = truncated(speed_c * std::cos(dir), 1000);  // mm/s, towards zero: |v| <= max_current
    s.current.vy = truncated(speed_c * std::sin(dir), 1000);
  }
  s.link.loss_rate = d.chance(0.25) ? 0.0 : std::min(o.max_loss_rate, floored(d.in(0, o.max_loss_rate), 1000));
  s.link.delay = std::min(o.max_delay, rounded(d.in(0, o.max_delay), 100));
  const double survey_time = plan.path.length() / s.gains.nominal_speed;
  s.link_outages.clear();
  if (d.chance(o.outage_share)) {
    const int who = 1 + d.below(n - 1);
    const double from = rounded(d.in(0, 0.8 * survey_time), 10);
    const double to = rounded(from + d.in(10, o.max_outage), 10);
    s.link_outages.push_back({fmt::format("AUV{}", who), from, to});
  }
  // Generous: half as long again as the nominal survey, plus ten minutes.
  s.duration = std::min(kMaxDuration, std::ceil(survey_time * 1.5 + 600));

  // --- through the reader ----------------------------------------------------
  const std::string source = fmt::format("family-{}.yaml", seed);
  Scenario parsed;
  try {
    parsed = parse_scenario(write_scenario(s), source, ResourceResolver::builtin_only());
  } catch (const InputError& e) {
    throw std::logic_error(fmt::format("plausible_scenario({}): the reader refuses it: {}", seed, e.what()));
  }
  const std::vector<std::string> diff = differences(s, parsed);
  if (!diff.empty()) {
    throw std::logic_error(
        fmt::format("plausible_scenario({}): read back different at {} (and {} more)", seed, diff.front(), diff.size() - 1));
  }
  if (draw_out) *draw_out = info;
  return parsed;
}

}  // namespace shoal::scenario
