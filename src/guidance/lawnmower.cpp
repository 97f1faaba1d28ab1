#include "guidance/lawnmower.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>

#include <boost/math/tools/toms748_solve.hpp>
#include <fmt/format.h>

namespace shoal::guidance {

std::size_t lane_count(double width, double spacing) {
  return static_cast<std::size_t>(std::max(1.0, std::ceil((width - kLaneWidthTolerance) / spacing)));
}

namespace {

// Sample spacing of the sketch before the spline fit. On turns the spline's
// curvature error is O(step^2) (O(step) next to a sharpness jump); 0.25 m
// keeps it far below the margin between TurnShape's 0.10 and the bound 0.12.
// On lanes the spline is straight to rounding anyway.
constexpr double kStraightStep = 2.0;
constexpr double kCurvedStep = 0.25;

Pose end_of(const std::vector<CurvatureSegment>& segs) {
  Sketch k(Pose{});
  k.add(segs);
  return k.end();
}

// Half-turns (up to the symmetry line, heading +90 degrees at the end). The
// apex may carry curvature: the mirrored second half starts where this one
// ends, so curvature stays continuous without dipping to zero there.

// Ramp up, arc, ramp down to k_apex (0 <= k_apex <= k): the family between a
// full smooth quarter turn (k_apex = 0) and ramp-plus-arc (k_apex = k).
// Needs k^2 / sigma <= pi / 2 (checked by the caller) for a nonnegative arc.
std::vector<CurvatureSegment> quarter_to(double k_apex, const TurnShape& t) {
  const double k = t.curvature, sg = t.sharpness;
  const double arc = (M_PI / 2 - (2 * k * k - k_apex * k_apex) / (2 * sg)) / k;
  std::vector<CurvatureSegment> h{{k / sg, 0, k}, {std::max(0.0, arc), k, k}};
  if (k_apex < k) h.push_back({(k - k_apex) / sg, k, k_apex});
  return h;
}

// Swing out (right) by beta, then ramp into the left arc and hold it to the apex.
std::vector<CurvatureSegment> bulb_half(double beta, const TurnShape& t) {
  auto h = smooth_turn(-beta, t);
  const double k = t.curvature, sg = t.sharpness;
  h.push_back({k / sg, 0, k});
  h.push_back({std::max(0.0, (M_PI / 2 + beta - k * k / (2 * sg)) / k), k, k});
  return h;
}

// Sharp ramps (k^2 / sigma > pi / 2) leave no room for the apex arc: then the
// simpler construction with zero curvature at the apex is used throughout.
std::vector<CurvatureSegment> bulb_half_flat_apex(double beta, const TurnShape& t) {
  auto a = smooth_turn(-beta, t);
  const auto b = smooth_turn(M_PI / 2 + beta, t);
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

bool apex_arc_fits(const TurnShape& t) { return t.curvature * t.curvature / t.sharpness <= M_PI / 2; }

double solve(const std::function<double(double)>& f, double a, double b) {
  std::uintmax_t iters = 100;
  const auto r = boost::math::tools::toms748_solve(f, a, b, f(a), f(b), boost::math::tools::eps_tolerance<double>(50),
                                                   iters);
  return 0.5 * (r.first + r.second);
}

void check_turn_shape(const TurnShape& t, double max_curvature) {
  if (!(t.curvature > 0) || !std::isfinite(t.curvature) || !(t.sharpness > 0) || !std::isfinite(t.sharpness))
    throw PlanningError(PlanningError::Kind::BadInput,
                        fmt::format("turn shape needs positive finite curvature and sharpness (got {}, {})",
                                    t.curvature, t.sharpness));
  if (!(max_curvature > 0) || !(t.curvature < max_curvature))
    throw PlanningError(PlanningError::Kind::BadInput,
                        fmt::format("turn curvature {} 1/m must be strictly below the curvature bound {} 1/m "
                                    "(the spline needs a margin)",
                                    t.curvature, max_curvature));
}

}  // namespace

double bulb_threshold(const TurnShape& shape) {
  const auto half = apex_arc_fits(shape) ? bulb_half(0, shape) : smooth_turn(M_PI / 2, shape);
  return 2 * end_of(half).p.y();
}

std::vector<CurvatureSegment> u_turn(double spacing, const TurnShape& shape, bool* bulb) {
  const double target = spacing / 2;
  std::vector<CurvatureSegment> half = smooth_turn(M_PI / 2, shape);
  const double reach = end_of(half).p.y();
  const bool apex_arc = apex_arc_fits(shape);
  const double tight = bulb_threshold(shape) / 2;
  if (bulb) *bulb = target < tight;
  if (target >= reach) {
    // Wide: quarter turn, straight across, quarter turn.
    half.push_back({target - reach, 0, 0});
  } else if (target >= tight) {
    // Less ramp-down before the apex lowers the reach continuously from the
    // quarter turn's to the ramp-plus-arc's.
    const double ka = solve([&](double k) { return end_of(quarter_to(k, shape)).p.y() - target; }, 0.0,
                            shape.curvature);
    half = quarter_to(ka, shape);
  } else {
    // Bulb: swinging out by beta first lowers the reach monotonically (for
    // arcs alone it is R (2 cos beta - 1)), down to below zero at 120 degrees.
    const auto make = apex_arc ? bulb_half : bulb_half_flat_apex;
    auto f = [&](double beta) { return end_of(make(beta, shape)).p.y() - target; };
    const double hi = 2 * M_PI / 3;
    if (f(hi) > 0)
      throw PlanningError(PlanningError::Kind::Infeasible,
                          fmt::format("lane spacing {} m is too small even for a bulb turn", spacing));
    half = make(solve(f, 0.0, hi), shape);
  }
  auto full = half;
  const auto back = mirrored(half);
  full.insert(full.end(), back.begin(), back.end());
  return full;
}

Lawnmower plan_lawnmower(const LawnmowerSpec& spec) {
  const std::vector<Vec2> poly = checked_convex_polygon(spec.polygon, "survey polygon");
  if (!(spec.spacing > 0) || !std::isfinite(spec.spacing))
    throw PlanningError(PlanningError::Kind::BadInput,
                        fmt::format("lane spacing must be positive and finite, got {}", spec.spacing));
  if (!std::isfinite(spec.heading))
    throw PlanningError(PlanningError::Kind::BadInput, "lane heading is not finite");
  if (!(spec.run_out >= 0) || !std::isfinite(spec.run_out))
    throw PlanningError(PlanningError::Kind::BadInput,
                        fmt::format("run-out must be >= 0 and finite, got {}", spec.run_out));
  check_turn_shape(spec.turn, spec.max_curvature);

  const double w = spec.spacing;
  const Vec2 u(std::cos(spec.heading), std::sin(spec.heading));
  const double side = spec.first_turn == Side::Left ? 1.0 : -1.0;
  const Vec2 e = side * Vec2(-u.y(), u.x());  // the direction the pattern advances in

  double b_min = std::numeric_limits<double>::infinity(), b_max = -b_min;
  for (const auto& p : poly) {
    b_min = std::min(b_min, p.dot(e));
    b_max = std::max(b_max, p.dot(e));
  }
  const double width = b_max - b_min;
  const std::size_t n = lane_count(width, w);
  const double c0 = b_min + (width - static_cast<double>(n - 1) * w) / 2;

  // Along-track extent of each strip's share of the polygon: the lane must
  // span all of it (not only the chord on its centre line) for full coverage.
  std::vector<double> lo(n), hi(n), c(n);
  for (std::size_t j = 0; j < n; ++j) {
    c[j] = c0 + static_cast<double>(j) * w;
    const auto strip = clip_half_plane(clip_half_plane(poly, e, c[j] + w / 2), -e, -(c[j] - w / 2));
    if (strip.empty())
      throw PlanningError(PlanningError::Kind::Internal, fmt::format("lane strip {} misses the polygon", j));
    lo[j] = std::numeric_limits<double>::infinity();
    hi[j] = -lo[j];
    for (const auto& p : strip) {
      lo[j] = std::min(lo[j], p.dot(u));
      hi[j] = std::max(hi[j], p.dot(u));
    }
  }
  auto dir = [](std::size_t j) { return j % 2 == 0 ? 1.0 : -1.0; };
  // A turn sits beyond the farther of its two lane ends, so both lanes cover
  // their strips; the shorter one is extended straight up to it.
  std::vector<double> turn_at(n > 0 ? n - 1 : 0);
  for (std::size_t j = 0; j + 1 < n; ++j)
    turn_at[j] = dir(j) > 0 ? std::max(hi[j], hi[j + 1]) + spec.run_out : std::min(lo[j], lo[j + 1]) - spec.run_out;
  auto start_of = [&](std::size_t j) {
    if (j > 0) return turn_at[j - 1];
    return dir(0) > 0 ? lo[0] - spec.run_out : hi[0] + spec.run_out;
  };
  auto end_of_lane = [&](std::size_t j) {
    if (j + 1 < n) return turn_at[j];
    return dir(j) > 0 ? hi[j] + spec.run_out : lo[j] - spec.run_out;
  };
  auto world = [&](double a, double b) -> Vec2 { return a * u + b * e; };

  Lawnmower out;
  const auto left = u_turn(w, spec.turn, &out.bulb_turns);
  const auto right = negated(left);
  {
    Sketch t(Pose{});
    t.add(left);
    for (const auto& p : t.sample(kCurvedStep, kCurvedStep / 4)) {
      out.turn_depth = std::max(out.turn_depth, p.x());
      out.turn_bulge = std::max(out.turn_bulge, -p.y());
    }
  }

  const Vec2 first = world(start_of(0), c[0]);
  const Vec2 d0 = dir(0) * u;
  Sketch sk(Pose{first, std::atan2(d0.y(), d0.x())});
  std::vector<double> lane_s0(n), lane_s1(n);
  double scale = 1;
  for (const auto& p : poly) scale = std::max(scale, p.norm());
  for (std::size_t j = 0; j < n; ++j) {
    const Vec2 a = world(start_of(j), c[j]);
    if ((sk.end().p - a).norm() > 1e-6 * scale)
      throw PlanningError(PlanningError::Kind::Internal,
                          fmt::format("turn {} misses lane {} by {} m", j, j + 1, (sk.end().p - a).norm()));
    lane_s0[j] = sk.length();
    sk.line(std::abs(end_of_lane(j) - start_of(j)));
    lane_s1[j] = sk.length();
    if (j + 1 < n) sk.add(dir(j) * side > 0 ? left : right);
  }

  std::vector<double> ss;
  const auto pts = sk.sample(kStraightStep, kCurvedStep, &ss);
  out.path = Path::through(pts);
  auto knot_near = [&](double s) {
    const auto it = std::lower_bound(ss.begin(), ss.end(), s - 1e-9);
    const auto i = std::min<std::size_t>(static_cast<std::size_t>(it - ss.begin()), ss.size() - 1);
    return out.path.knot_s()[i];
  };
  for (std::size_t j = 0; j < n; ++j) {
    Lane l;
    l.start = world(start_of(j), c[j]);
    l.end = world(end_of_lane(j), c[j]);
    l.s_start = knot_near(lane_s0[j]);
    l.s_end = knot_near(lane_s1[j]);
    l.offset = c[j];
    out.lanes.push_back(l);
  }
  out.max_curvature = out.path.max_abs_curvature();
  if (!(out.max_curvature <= spec.max_curvature))
    throw PlanningError(PlanningError::Kind::Internal,
                        fmt::format("lawn-mower spline reaches curvature {:.5f} 1/m, above the bound {} 1/m",
                                    out.max_curvature, spec.max_curvature));
  return out;
}

}  // namespace shoal::guidance
