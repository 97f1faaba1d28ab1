// Guidance: cubic-spline paths (arc length, curvature, Frenet projection),
// lawn-mower patterns and detours. The curvature bound is checked on the
// splines the controllers will follow, every 1 cm of arc length.
//
// This binary replaces global operator new to count heap allocations, so that
// "queries never allocate" is a measured fact, not a comment.
#include "support/counting_new.h"
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guidance/detour.h"
#include "guidance/geometry.h"
#include "guidance/lawnmower.h"
#include "guidance/path.h"

// The replacements pair malloc with free by design; GCC cannot see that once
// they are inlined into library code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

// The counting operator new/delete come from tests/support/counting_new.cpp.


namespace g = shoal::guidance;
using g::Path;
using g::PlanningError;
using g::Vec2;

namespace {

constexpr double kBound = 0.12;  // the paper's c_c, 1/m
constexpr double kDeg = M_PI / 180;

double wrap(double a) { return std::remainder(a, 2 * M_PI); }

struct DenseStats {
  double max_abs_c = 0;
  double max_abs_rate = 0;
  double max_jump = 0;  // largest change of curvature between 1 cm neighbours
  double at = 0;        // s of max_abs_c
};

// Every 1 cm of arc length, through the public queries only.
DenseStats dense_curvature(const Path& p, double step = 0.01) {
  DenseStats st;
  const auto n = static_cast<long>(std::ceil(p.length() / step));
  double prev = p.curvature(0);
  for (long i = 0; i <= n; ++i) {
    const double s = std::min(p.length(), static_cast<double>(i) * step);
    const double c = p.curvature(s);
    if (std::abs(c) > st.max_abs_c) {
      st.max_abs_c = std::abs(c);
      st.at = s;
    }
    st.max_jump = std::max(st.max_jump, std::abs(c - prev));
    prev = c;
    if (i % 10 == 0) st.max_abs_rate = std::max(st.max_abs_rate, std::abs(p.curvature_rate(s)));
  }
  return st;
}

std::vector<Vec2> hexagon() {
  return {{0, 0}, {90, -10}, {130, 30}, {115, 85}, {40, 95}, {-15, 50}};
}

bool inside_convex(const std::vector<Vec2>& poly, const Vec2& p) { return g::signed_distance(poly, p) <= 0; }

void record(const std::string& key, double v) {
  ::testing::Test::RecordProperty(key, std::to_string(v));
  std::printf("[ measure  ] %s = %.6g\n", key.c_str(), v);
}

double bulb_threshold() { return g::bulb_threshold(g::TurnShape{}); }

// Two parallel lanes 10 m apart joined by the generator's own U-turn: lane A
// from (0,0) to (100,0) heading +x, lane B back along y = 10.
Path two_lanes(double spacing = 10) {
  g::Sketch k(g::Pose{Vec2(0, 0), 0});
  k.line(100);
  k.add(g::u_turn(spacing, g::TurnShape{}));
  k.line(100);
  return Path::through(k.sample(2.0, 0.25));
}

}  // namespace

// --- Splines ----------------------------------------------------------------

TEST(Spline, PassesThroughItsWaypoints) {
  const std::vector<Vec2> w{{0, 0}, {10, 3}, {17, -4}, {30, 0}, {31, 12}, {20, 25}, {5, 22}, {-3, 40}};
  for (const auto& ends : {g::SplineEnds::natural(), g::SplineEnds::not_a_knot(),
                           g::SplineEnds::clamped(Vec2(1, 0), Vec2(-1, 2))}) {
    const Path p = Path::through(w, ends);
    ASSERT_EQ(p.knot_s().size(), w.size());
    EXPECT_EQ(p.knot_s().front(), 0.0);
    EXPECT_NEAR(p.knot_s().back(), p.length(), 1e-12);
    for (std::size_t i = 0; i < w.size(); ++i)
      EXPECT_LT((p.position(p.knot_s()[i]) - w[i]).norm(), 1e-9) << "waypoint " << i;
    for (std::size_t i = 1; i < w.size(); ++i) EXPECT_GT(p.knot_s()[i], p.knot_s()[i - 1]);
  }
  // Clamped ends leave and arrive along the requested directions.
  const Path c = Path::through(w, g::SplineEnds::clamped(Vec2(0, 1), Vec2(-1, 2)));
  EXPECT_NEAR(c.heading(0), M_PI / 2, 1e-12);
  EXPECT_NEAR(c.heading(c.length()), std::atan2(2, -1), 1e-12);
  // Queries clamp s to [0, length].
  EXPECT_LT((c.position(-5) - w.front()).norm(), 1e-12);
  EXPECT_LT((c.position(c.length() + 5) - w.back()).norm(), 1e-9);
}

TEST(Spline, StraightLineArcLengthIsExact) {
  const Vec2 o(1, 2), d(0.6, 0.8);
  std::vector<Vec2> w;
  for (double t : {0.0, 0.5, 3.0, 3.1, 20.0, 57.0, 99.0, 137.5}) w.push_back(o + t * d);
  for (const auto& ends : {g::SplineEnds::natural(), g::SplineEnds::not_a_knot()}) {
    const Path p = Path::through(w, ends);
    EXPECT_LT(std::abs(p.length() - 137.5) / 137.5, 1e-6);
    record("line_length_rel_error", std::abs(p.length() - 137.5) / 137.5);
    for (double s = 0; s <= p.length(); s += 0.37) {
      EXPECT_LT((p.position(s) - (o + s * d)).norm(), 1e-9);
      EXPECT_LT(std::abs(p.curvature(s)), 1e-10);
    }
  }
}

TEST(Spline, SampledCircleArcLengthMatches) {
  const double R = 20, sweep = 270 * kDeg;
  std::vector<Vec2> w;
  for (int i = 0; i <= 135; ++i) {
    const double a = sweep * i / 135;
    w.emplace_back(R * std::cos(a), R * std::sin(a));
  }
  const double exact = R * sweep;
  const Path clamped = Path::through(w, g::SplineEnds::clamped(Vec2(0, 1), Vec2(std::cos(sweep + M_PI / 2),
                                                                               std::sin(sweep + M_PI / 2))));
  const Path nak = Path::through(w, g::SplineEnds::not_a_knot());
  const double e1 = std::abs(clamped.length() - exact) / exact;
  const double e2 = std::abs(nak.length() - exact) / exact;
  record("circle_arc_length_rel_error_clamped", e1);
  record("circle_arc_length_rel_error_not_a_knot", e2);
  EXPECT_LT(e1, 1e-6);
  EXPECT_LT(e2, 1e-6);
}

TEST(Spline, CurvatureOfASampledCircleIsOneOverR) {
  const double R = 20, sweep = 300 * kDeg;
  std::vector<Vec2> w;
  for (int i = 0; i <= 100; ++i) {
    const double a = sweep * i / 100;
    w.emplace_back(5 + R * std::cos(a), -3 + R * std::sin(a));
  }
  const Path p = Path::through(w);  // natural ends: wrong (zero) end curvature on purpose
  double worst = 0;
  for (double s = 15; s <= p.length() - 15; s += 0.01) worst = std::max(worst, std::abs(p.curvature(s) * R - 1));
  record("circle_curvature_rel_error_away_from_ends", worst);
  EXPECT_LT(worst, 0.01);
  // Clockwise traversal: the sign flips (positive means turning left).
  std::vector<Vec2> rev(w.rbegin(), w.rend());
  EXPECT_NEAR(Path::through(rev).curvature(100), -1 / R, 0.01 / R);
}

TEST(Spline, CurvatureRateMatchesFiniteDifference) {
  std::mt19937 rng(12345);
  std::vector<Vec2> w;
  for (int i = 0; i < 12; ++i) w.emplace_back(8.0 * i, 6.0 * std::sin(0.7 * i) + (rng() % 100) * 0.01);
  std::vector<Path> paths{Path::through(w), two_lanes(10), two_lanes(30)};
  const double h = 1e-4;
  double worst = 0;
  for (const Path& p : paths) {
    std::uniform_real_distribution<double> U(0.01, p.length() - 0.01);
    int checked = 0;
    while (checked < 400) {
      const double s = U(rng);
      bool near_knot = false;
      for (double k : p.knot_s()) near_knot |= std::abs(k - s) < 2 * h;
      if (near_knot) continue;  // dc/ds jumps at knots (c is only C0 in s there)
      const double fd = (p.curvature(s + h) - p.curvature(s - h)) / (2 * h);
      const double err = std::abs(fd - p.curvature_rate(s));
      worst = std::max(worst, err);
      EXPECT_LT(err, 1e-6) << "s = " << s;
      ++checked;
    }
  }
  record("curvature_rate_vs_fd_max_abs_error", worst);
}

TEST(Spline, HeadingIsTheAngleOfTheFiniteDifferenceTangent) {
  const std::vector<Vec2> w{{0, 0}, {10, 3}, {17, -4}, {30, 0}, {31, 12}, {20, 25}, {5, 22}, {-3, 40}};
  const Path p = Path::through(w);
  const double h = 1e-5;
  double worst = 0;
  for (double s = h; s < p.length() - h; s += 0.05) {
    const Vec2 d = p.position(s + h) - p.position(s - h);
    const double err = std::abs(wrap(p.heading(s) - std::atan2(d.y(), d.x())));
    worst = std::max(worst, err);
    const Vec2 t = p.tangent(s);
    EXPECT_NEAR(t.norm(), 1, 1e-12);
    EXPECT_NEAR(wrap(std::atan2(t.y(), t.x()) - p.heading(s)), 0, 1e-12);
  }
  record("heading_vs_fd_max_abs_error_rad", worst);
  EXPECT_LT(worst, 1e-7);
}

TEST(Spline, RefusesDegenerateWaypoints) {
  EXPECT_THROW(Path::through({Vec2(1, 1)}), PlanningError);
  try {
    Path::through({Vec2(0, 0), Vec2(1, 1), Vec2(1, 1), Vec2(2, 0)});
    FAIL() << "repeated waypoint accepted";
  } catch (const PlanningError& e) {
    EXPECT_EQ(e.kind(), PlanningError::Kind::BadInput);
    EXPECT_NE(std::string(e.what()).find("coincide"), std::string::npos) << e.what();
  }
}

TEST(Spline, RawCornerWaypointsViolateTheBound) {
  // The reason the generators do not fit splines through lane waypoints: the
  // interpolant of a 12 m lawn-mower's waypoints (every 10 m along the lanes)
  // turns far tighter than 8.33 m at the lane ends.
  std::vector<Vec2> corners;
  for (int lane = 0; lane < 3; ++lane)
    for (int i = 0; i <= 10; ++i) corners.emplace_back(lane % 2 == 0 ? 10.0 * i : 100 - 10.0 * i, 12.0 * lane);
  const Path raw = Path::through(corners);
  const DenseStats st = dense_curvature(raw);
  record("raw_corner_spline_max_abs_curvature", st.max_abs_c);
  EXPECT_GT(st.max_abs_c, kBound);
  EXPECT_NEAR(raw.max_abs_curvature(), st.max_abs_c, 1e-6);
}

TEST(Spline, DefaultPathIsUsable) {
  const Path p;
  EXPECT_EQ(p.length(), 0);
  EXPECT_EQ(p.position(3), Vec2(0, 0));
  EXPECT_EQ(p.heading(1), 0);
  const auto f = p.project(Vec2(1, 2), 0, 10);
  EXPECT_EQ(f.s1, 1);
  EXPECT_EQ(f.y1, 2);
}

// --- Frenet frame and projection ---------------------------------------------

TEST(Projection, OffsetAlongTheNormalProjectsBack) {
  // A wavy path whose tightest radius (~23 m) exceeds every offset used.
  std::vector<Vec2> w;
  for (int i = 0; i <= 60; ++i) w.emplace_back(2.0 * i, 4.0 * std::sin(0.08 * 2.0 * i));
  const Path p = Path::through(w);
  ASSERT_LT(p.max_abs_curvature(), 1.0 / 8);
  double worst_s = 0, worst_y = 0;
  for (double s = 1; s < p.length() - 1; s += 0.73) {
    const Vec2 T = p.tangent(s);
    const Vec2 N(-T.y(), T.x());
    for (double d : {-6.0, -2.5, -0.1, 0.0, 0.7, 3.0, 6.0}) {
      const Vec2 q = p.position(s) + d * N;
      const auto f = p.project(q, s + 0.6, 8);  // s_prev a little off, as in a control loop
      worst_s = std::max(worst_s, std::abs(f.s - s));
      worst_y = std::max(worst_y, std::abs(f.y1 - d));
      EXPECT_NEAR(f.s, s, 1e-9);
      EXPECT_NEAR(f.y1, d, 1e-9);
      EXPECT_NEAR(f.s1, 0, 1e-9);
      const auto fa = p.frame_at(q, s);
      EXPECT_NEAR(fa.y1, d, 1e-12);
      EXPECT_NEAR(fa.s1, 0, 1e-12);
    }
  }
  record("projection_max_abs_s_error", worst_s);
  record("projection_max_abs_y1_error", worst_y);
}

TEST(Projection, FrameAtGivesTangentAndNormalComponents) {
  const Path p = Path::through({Vec2(0, 0), Vec2(10, 0)});
  const auto f = p.frame_at(Vec2(3, -2), 5);
  EXPECT_DOUBLE_EQ(f.s, 5);
  EXPECT_NEAR(f.s1, -2, 1e-12);
  EXPECT_NEAR(f.y1, -2, 1e-12);  // right of the direction of travel: negative
}

TEST(Projection, StaysOnItsLaneBetweenParallelLanes) {
  const Path p = two_lanes(10);
  // Lane B is 10 m to the left of lane A. Fly along A 4.9 m and 5.1 m towards B.
  for (double off : {4.9, 5.1}) {
    double s_prev = 5;
    for (double x = 5; x <= 90; x += 0.5) {
      const auto f = p.project(Vec2(x, off), s_prev, 15);
      ASSERT_NEAR(f.s, x, 1e-6) << "jumped at x = " << x << " (offset " << off << ")";
      ASSERT_NEAR(f.y1, off, 1e-9);
      s_prev = f.s;
    }
  }
  // Control: without the window the 5.1 m point belongs to lane B, so the
  // test above would fail if project() ignored s_prev.
  const auto global = p.project(Vec2(50, 5.1), 50, 1e9);
  EXPECT_GT(global.s, 100);
  EXPECT_NEAR(global.y1, 4.9, 1e-9);  // lane B runs -x, so -y (towards A) is on its left
  const auto near = p.project(Vec2(50, 4.9), 50, 1e9);
  EXPECT_NEAR(near.s, 50, 1e-6);
}

TEST(Projection, WindowEndIsReturnedWhenTheClosestPointIsOutside) {
  const Path p = Path::through({Vec2(0, 0), Vec2(100, 0)});
  const auto f = p.project(Vec2(60, 1), 20, 10);
  EXPECT_NEAR(f.s, 30, 1e-9);
  EXPECT_NEAR(f.s1, 30, 1e-9);
  EXPECT_NEAR(f.y1, 1, 1e-12);
}

TEST(Projection, AllocationCounterWorks) {
  const long before = shoal::test::allocation_count();
  // Direct calls: new-expressions may legally be elided by the optimizer.
  void* p = ::operator new(64);
  ::operator delete(p);
  EXPECT_EQ(shoal::test::allocation_count() - before, 1);
}

TEST(Projection, QueriesDoNotAllocate) {
  g::LawnmowerSpec spec;
  spec.polygon = hexagon();
  spec.spacing = 12;
  spec.heading = 30 * kDeg;
  const auto lm = g::plan_lawnmower(spec);
  const Path& p = lm.path;
  // What the queries return is checked too (after the counted loop): the
  // frame coordinates of a point 0.3 m ahead and 1.1 m to the right of P(s)
  // in the frame at s, and a projection at least as close as P(s).
  const Vec2 offset(0.3, -1.1);
  double frame_error = 0, projection_excess = -1e300, heading_error = 0;
  const long before = shoal::test::allocation_count();
  const auto t0 = std::chrono::steady_clock::now();
  int n = 0;
  double s_prev = 0;
  for (double s = 0; s < p.length(); s += 1.7, ++n) {
    const Vec2 t = p.tangent(s);
    heading_error = std::max(heading_error, std::abs(std::remainder(p.heading(s) - std::atan2(t.y(), t.x()), 2 * M_PI)));
    const Vec2 q = p.position(s) + offset;
    const g::FrenetPoint fr = p.frame_at(q, s);
    frame_error = std::max({frame_error, std::abs(fr.s1 - offset.dot(t)), std::abs(fr.y1 - offset.dot(Vec2(-t.y(), t.x())))});
    const auto f = p.project(q, s_prev, 10);
    projection_excess = std::max(projection_excess, (p.position(f.s) - q).norm() - offset.norm());
    s_prev = f.s;
  }
  const auto t1 = std::chrono::steady_clock::now();
  const long after = shoal::test::allocation_count();
  EXPECT_EQ(after - before, 0) << "queries allocated";
  EXPECT_GT(n, 100);
  EXPECT_LT(frame_error, 1e-9);
  EXPECT_LT(heading_error, 1e-9);
  EXPECT_LT(projection_excess, 1e-6);
  record("query_batch_microseconds_per_sample",
         std::chrono::duration<double, std::micro>(t1 - t0).count() / n);
}

// --- Lawn-mower ---------------------------------------------------------------

// The lanes do not depend on the last centimetre (issue 15, point 4): the
// default 400 m x 240 m area at 40 m spacing has 6 lanes, rotated by 30
// degrees with its corners written to the millimetre, or 1 cm taller; 5 cm
// more than a whole number of spacings is one lane more.
TEST(Lawnmower, LanesDoNotDependOnTheLastCentimetre) {
  const auto lanes = [](const std::vector<Vec2>& poly, double heading) {
    g::LawnmowerSpec spec;
    spec.polygon = poly;
    spec.heading = heading;
    spec.spacing = 40;
    return g::plan_lawnmower(spec).lanes;
  };
  const std::vector<Vec2> area{{0, 0}, {400, 0}, {400, 240}, {0, 240}};
  const auto base = lanes(area, 0);
  ASSERT_EQ(base.size(), 6u);
  const double a = 30 * M_PI / 180;
  std::vector<Vec2> rotated;
  for (const Vec2& p : area) {
    const Vec2 q(p.x() * std::cos(a) - p.y() * std::sin(a), p.x() * std::sin(a) + p.y() * std::cos(a));
    rotated.emplace_back(std::round(q.x() * 1000) / 1000, std::round(q.y() * 1000) / 1000);  // as a file has them
  }
  const auto turned = lanes(rotated, a);
  ASSERT_EQ(turned.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(turned[i].offset - turned[0].offset, base[i].offset - base[0].offset, 1e-3);
  EXPECT_EQ(lanes({{0, 0}, {400, 0}, {400, 240.01}, {0, 240.01}}, 0).size(), 6u);
  EXPECT_EQ(lanes({{0, 0}, {400, 0}, {400, 240.06}, {0, 240.06}}, 0).size(), 7u);
  EXPECT_EQ(g::lane_count(240.0 + g::kLaneWidthTolerance, 40), 6u);
  EXPECT_EQ(g::lane_count(1.0, 40), 1u);
}

TEST(Lawnmower, UTurnReachesTheNextLaneExactly) {
  const double threshold = bulb_threshold();
  record("u_turn_bulb_threshold_spacing_m", threshold);
  for (double w : {0.5, 1.0, 4.0, 8.0, 12.0, 16.0, 16.7, 20.0, 21.0, 22.0, 24.0, 25.0, 25.3, 40.0, 80.0}) {
    bool bulb = false;
    g::Sketch k(g::Pose{});
    k.add(g::u_turn(w, g::TurnShape{}, &bulb));
    EXPECT_LT((k.end().p - Vec2(0, w)).norm(), 1e-9) << "spacing " << w;
    EXPECT_NEAR(wrap(k.end().heading - M_PI), 0, 1e-12);
    EXPECT_EQ(bulb, w < threshold) << "spacing " << w;
    // Every segment's curvature stays within the design curvature, and it is
    // continuous from segment to segment.
    double prev = 0;
    for (const auto& seg : k.segments()) {
      EXPECT_LE(std::abs(seg.k0), 0.1 + 1e-12);
      EXPECT_LE(std::abs(seg.k1), 0.1 + 1e-12);
      EXPECT_NEAR(seg.k0, prev, 1e-12);
      prev = seg.k1;
    }
    EXPECT_NEAR(prev, 0, 1e-12);
  }
  // Gentle ramps (k^2 / sigma > pi / 2) leave no room for an apex arc; the
  // turn then dips to zero curvature at the apex, and still lands exactly.
  const g::TurnShape gentle{0.1, 0.005};
  for (double w : {4.0, 12.0, 30.0, 60.0}) {
    g::Sketch k(g::Pose{});
    k.add(g::u_turn(w, gentle));
    EXPECT_LT((k.end().p - Vec2(0, w)).norm(), 1e-9) << "gentle, spacing " << w;
  }
}

TEST(Lawnmower, CoversThePolygonForEveryHeadingAndStartCorner) {
  const std::vector<std::vector<Vec2>> polygons{
      hexagon(), {{0, 0}, {120, 10}, {30, 70}}, {{10, 0}, {70, 35}, {45, 78}, {-15, 43}}};
  int plans = 0;
  for (const auto& poly : polygons) {
    for (double hdeg : {0.0, 30.0, 90.0, 135.0, 200.0, 317.0}) {
      for (auto side : {g::Side::Left, g::Side::Right}) {
        for (double flip : {0.0, 180.0}) {  // with side: the four start corners
          for (double w : {12.0, 20.0}) {
            g::LawnmowerSpec spec;
            spec.polygon = poly;
            spec.heading = (hdeg + flip) * kDeg;
            spec.spacing = w;
            spec.first_turn = side;
            const auto lm = g::plan_lawnmower(spec);
            ++plans;
            const Vec2 u(std::cos(spec.heading), std::sin(spec.heading));
            const Vec2 e = (side == g::Side::Left ? 1.0 : -1.0) * Vec2(-u.y(), u.x());
            // Start corner: the first lane is the outermost one opposite the
            // first turn, flown along `heading`, and lanes step towards it.
            double b_min = 1e300;
            for (const auto& v : poly) b_min = std::min(b_min, v.dot(e));
            ASSERT_FALSE(lm.lanes.empty());
            EXPECT_LE(lm.lanes[0].start.dot(e) - b_min, w / 2 + 1e-9);
            EXPECT_LT((lm.path.position(0) - lm.lanes[0].start).norm(), 1e-9);
            for (std::size_t j = 0; j < lm.lanes.size(); ++j) {
              const auto& l = lm.lanes[j];
              const Vec2 dir = (l.end - l.start);
              if (dir.norm() > 1e-9) {
                EXPECT_NEAR(dir.normalized().dot(u), j % 2 == 0 ? 1 : -1, 1e-12);
              }
              if (j > 0) {
                EXPECT_NEAR((l.start - lm.lanes[j - 1].end).dot(e), w, 1e-9);
              }
              // The spline flies the lane segment (straight to < 0.1 mm).
              for (double s = l.s_start; s <= l.s_end; s += 1.0)
                ASSERT_LT(g::point_segment_distance(lm.path.position(s), l.start, l.end), 1e-4);
            }
            // Coverage: every point of the polygon within spacing/2 of a lane.
            double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
            for (const auto& v : poly) {
              lo_x = std::min(lo_x, v.x());
              hi_x = std::max(hi_x, v.x());
              lo_y = std::min(lo_y, v.y());
              hi_y = std::max(hi_y, v.y());
            }
            for (double x = lo_x; x <= hi_x; x += 1.3) {
              for (double y = lo_y; y <= hi_y; y += 1.3) {
                const Vec2 q(x, y);
                if (!inside_convex(poly, q)) continue;
                double best = 1e300;
                for (const auto& l : lm.lanes) best = std::min(best, g::point_segment_distance(q, l.start, l.end));
                ASSERT_LE(best, w / 2 + 1e-9) << "uncovered point (" << x << ", " << y << ")";
              }
            }
            // Vertices too: coverage is exact to the corners.
            for (const auto& v : poly) {
              double best = 1e300;
              for (const auto& l : lm.lanes) best = std::min(best, g::point_segment_distance(v, l.start, l.end));
              EXPECT_LE(best, w / 2 + 1e-9);
            }
          }
        }
      }
    }
  }
  record("coverage_plans_checked", plans);
}

TEST(Lawnmower, CurvatureUnderTheBoundEverywhere) {
  double overall = 0;
  for (double w : {8.0, 12.0, 20.0, 40.0}) {
    for (double hdeg : {0.0, 30.0, 90.0, 135.0}) {
      g::LawnmowerSpec spec;
      spec.polygon = hexagon();
      spec.spacing = w;
      spec.heading = hdeg * kDeg;
      spec.first_turn = hdeg == 90.0 ? g::Side::Right : g::Side::Left;
      const auto lm = g::plan_lawnmower(spec);
      const DenseStats st = dense_curvature(lm.path);
      char key[96];
      std::snprintf(key, sizeof key, "lawnmower_w%g_h%g_max_abs_c", w, hdeg);
      record(key, st.max_abs_c);
      EXPECT_LE(st.max_abs_c, kBound) << key << " at s = " << st.at;
      EXPECT_NEAR(lm.max_curvature, st.max_abs_c, 1e-6);  // the generator's own verification agrees
      EXPECT_EQ(lm.bulb_turns, w < bulb_threshold()) << key;
      // Curvature is continuous (no steps for the feedforward), rate bounded.
      EXPECT_LT(st.max_jump, 1e-3) << key;
      EXPECT_LT(st.max_abs_rate, 0.03) << key;
      overall = std::max(overall, st.max_abs_c);
      if (hdeg == 0) {
        std::snprintf(key, sizeof key, "lawnmower_w%g_turn_depth_m", w);
        record(key, lm.turn_depth);
        std::snprintf(key, sizeof key, "lawnmower_w%g_turn_bulge_m", w);
        record(key, lm.turn_bulge);
        std::snprintf(key, sizeof key, "lawnmower_w%g_max_abs_dcds", w);
        record(key, st.max_abs_rate);
      }
    }
  }
  record("lawnmower_overall_max_abs_c", overall);
}

TEST(Lawnmower, RejectsBadInput) {
  auto kind_of = [](const g::LawnmowerSpec& s, std::string* msg) {
    try {
      g::plan_lawnmower(s);
    } catch (const PlanningError& e) {
      *msg = e.what();
      return e.kind();
    }
    return PlanningError::Kind::Internal;
  };
  std::string msg;
  g::LawnmowerSpec s;
  s.polygon = {{0, 0}, {100, 0}, {100, 100}, {50, 40}, {0, 100}};  // notch at vertex 3
  EXPECT_EQ(kind_of(s, &msg), PlanningError::Kind::BadInput);
  EXPECT_NE(msg.find("not convex at vertex 3"), std::string::npos) << msg;
  s.polygon = hexagon();
  s.spacing = 0;
  EXPECT_EQ(kind_of(s, &msg), PlanningError::Kind::BadInput);
  s.spacing = 20;
  s.turn.curvature = 0.125;
  EXPECT_EQ(kind_of(s, &msg), PlanningError::Kind::BadInput);
  EXPECT_NE(msg.find("below the curvature bound"), std::string::npos) << msg;
  s.turn = {};
  s.polygon = {{0, 0}, {1, 1}, {2, 2}};
  EXPECT_EQ(kind_of(s, &msg), PlanningError::Kind::BadInput);
  // Either orientation and a repeated closing vertex are fine.
  s.polygon = {{0, 0}, {0, 50}, {80, 50}, {80, 0}, {0, 0}};
  EXPECT_NO_THROW(g::plan_lawnmower(s));
}

// --- Detours ------------------------------------------------------------------

namespace {

struct DetourCheck {
  double max_abs_c = 0;
  double min_clearance = 1e300;
  double max_excursion = 0;
};

// Everything about one detour, every 1 cm.
DetourCheck check_detour(const Path& lane, const g::Detour& d, const g::DetourSpec& spec) {
  DetourCheck r;
  const Path& p = d.path;
  const DenseStats st = dense_curvature(p);
  r.max_abs_c = st.max_abs_c;
  EXPECT_LE(st.max_abs_c, kBound);
  EXPECT_LT(st.max_jump, 1e-3);
  const double side = spec.side == g::Side::Left ? 1.0 : -1.0;
  const Vec2 O = lane.position(d.s_from), X = lane.tangent(d.s_from), N(-X.y(), X.x());
  for (double s = 0; s <= p.length(); s += 0.01) {
    const Vec2 q = p.position(s);
    r.min_clearance = std::min(r.min_clearance, g::obstacle_distance(spec.obstacle, q));
    const double y = (q - O).dot(N) * side;
    EXPECT_GT(y, -1e-6) << "detour crosses to the wrong side at s = " << s;
    r.max_excursion = std::max(r.max_excursion, y);
    // On the lane before leaving and after returning.
    if (s <= d.s_leave - d.s_from - 0.01 || s >= p.length() - (d.s_rejoin - d.s_return) + 0.01) {
      EXPECT_LT(std::abs(y), 1e-6) << "off the lane at s = " << s;
    }
  }
  EXPECT_GE(r.min_clearance, spec.clearance);
  EXPECT_LE(r.max_excursion, d.offset + 1e-6);
  // Starts at the vehicle's lane point, ends on the lane at s_rejoin, same
  // heading, zero curvature: the switch in either direction is seamless.
  EXPECT_LT((p.position(0) - lane.position(d.s_from)).norm(), 1e-9);
  EXPECT_LT((p.position(p.length()) - lane.position(d.s_rejoin)).norm(), 1e-6);
  EXPECT_NEAR(wrap(p.heading(0) - lane.heading(d.s_from)), 0, 1e-9);
  EXPECT_NEAR(wrap(p.heading(p.length()) - lane.heading(d.s_rejoin)), 0, 1e-9);
  EXPECT_LT(std::abs(p.curvature(0)), 1e-9);
  EXPECT_LT(std::abs(p.curvature(p.length())), 1e-9);
  EXPECT_LT(d.s_from, d.s_leave);
  EXPECT_LT(d.s_leave, d.s_return);
  EXPECT_LT(d.s_return, d.s_rejoin);
  return r;
}

Path straight_lane(double heading, double length) {
  const Vec2 o(-20, 35), u(std::cos(heading), std::sin(heading));
  return Path::through({o, o + length * u});
}

}  // namespace

TEST(Detour, AroundCirclesOnBothSides) {
  const double hd = 20 * kDeg;
  const Path lane = straight_lane(hd, 400);
  const Vec2 u(std::cos(hd), std::sin(hd)), n(-u.y(), u.x());
  for (double r : {5.0, 15.0, 30.0}) {
    for (auto side : {g::Side::Left, g::Side::Right}) {
      g::DetourSpec spec;
      // Centre 1.5 m left of the lane: the two sides are genuinely different.
      spec.obstacle = g::Circle{lane.position(180) + 1.5 * n, r};
      spec.side = side;
      spec.clearance = 4;
      const auto d = g::plan_detour(lane, 30, spec);
      const auto c = check_detour(lane, d, spec);
      const std::string key = "detour_circle_r" + std::to_string(static_cast<int>(r)) +
                              (side == g::Side::Left ? "_left" : "_right");
      record(key + "_max_abs_c", c.max_abs_c);
      record(key + "_min_clearance", c.min_clearance);
      record(key + "_offset", d.offset);
      record(key + "_length", d.path.length());
      EXPECT_NEAR(d.offset, r + 4 + (side == g::Side::Left ? 1.5 : -1.5), 0.02);
    }
  }
}

TEST(Detour, AroundAPolygonOnBothSides) {
  const Path lane = straight_lane(-65 * kDeg, 300);
  const Vec2 u = lane.tangent(0), n(-u.y(), u.x());
  const Vec2 c = lane.position(140);
  // An irregular pentagon straddling the lane (listed clockwise on purpose).
  std::vector<Vec2> poly;
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{-12, -3}, {-2, 9}, {10, 6}, {14, -7}, {0, -11}})
    poly.push_back(c + a * u + b * n);
  std::reverse(poly.begin(), poly.end());
  for (auto side : {g::Side::Left, g::Side::Right}) {
    g::DetourSpec spec;
    spec.obstacle = g::ConvexPolygon{poly};
    spec.side = side;
    spec.clearance = 3;
    const auto d = g::plan_detour(lane, 10, spec);
    const auto k = check_detour(lane, d, spec);
    const std::string key = std::string("detour_polygon_") + (side == g::Side::Left ? "left" : "right");
    record(key + "_max_abs_c", k.max_abs_c);
    record(key + "_min_clearance", k.min_clearance);
    EXPECT_NEAR(d.offset, (side == g::Side::Left ? 9 : 11) + 3, 0.02);
  }
}

TEST(Detour, CloseObstacleUsesASteeperDeparture) {
  const Path lane = straight_lane(0, 300);
  g::DetourSpec spec;
  spec.obstacle = g::Circle{lane.position(20 + 32), 15};  // 45 deg would need to leave behind the vehicle
  spec.clearance = 5;
  const auto d = g::plan_detour(lane, 20, spec);
  check_detour(lane, d, spec);
  record("detour_close_departure_angle_deg", d.departure_angle / kDeg);
  EXPECT_GT(d.departure_angle, 45 * kDeg + 1e-6);
}

TEST(Detour, OffALawnmowerLane) {
  g::LawnmowerSpec ls;
  ls.polygon = hexagon();
  ls.spacing = 20;
  ls.heading = 30 * kDeg;
  const auto lm = g::plan_lawnmower(ls);
  const auto& lane = lm.lanes[2];
  const double mid = 0.5 * (lane.s_start + lane.s_end);
  g::DetourSpec spec;
  spec.obstacle = g::Circle{lm.path.position(mid), 6};
  spec.clearance = 3;
  spec.side = g::Side::Right;
  spec.max_offset = ls.spacing;  // stay clear of the next lane's formation
  const auto d = g::plan_detour(lm.path, lane.s_start + 2, spec);
  const auto c = check_detour(lm.path, d, spec);
  record("detour_lawnmower_lane_max_abs_c", c.max_abs_c);
  EXPECT_LE(d.s_rejoin, lane.s_end);
}

TEST(Detour, InfeasibleRequestsGiveAClearError) {
  const Path lane = straight_lane(0, 200);
  auto attempt = [&](const g::DetourSpec& spec, double s_from, std::string* msg) {
    try {
      g::plan_detour(lane, s_from, spec);
    } catch (const PlanningError& e) {
      *msg = e.what();
      return e.kind();
    }
    *msg = "(planned)";
    return PlanningError::Kind::Internal;
  };
  using K = PlanningError::Kind;
  std::string msg;
  g::DetourSpec spec;
  spec.clearance = 5;

  // 25 m ahead of the vehicle: its margin starts 5 m ahead, and even the
  // steepest departure needs ~0.8 m more than that (the limit is ~31 m).
  spec.obstacle = g::Circle{lane.position(35), 15};
  EXPECT_EQ(attempt(spec, 10, &msg), K::Infeasible) << msg;
  EXPECT_NE(msg.find("too close ahead"), std::string::npos) << msg;
  EXPECT_NE(msg.find("behind the vehicle"), std::string::npos) << msg;
  spec.obstacle = g::Circle{lane.position(10 + 40), 15};  // feasible, but not with a 20 m lead
  spec.min_lead = 20;
  EXPECT_EQ(attempt(spec, 10, &msg), K::Infeasible) << msg;
  EXPECT_NE(msg.find("m ahead of the vehicle, but min_lead is 20.00 m"), std::string::npos) << msg;
  spec.min_lead = 0;

  spec.obstacle = g::Circle{lane.position(185), 8};  // near the lane's end
  EXPECT_EQ(attempt(spec, 10, &msg), K::Infeasible) << msg;
  EXPECT_NE(msg.find("lane end"), std::string::npos) << msg;

  spec.obstacle = g::Circle{lane.position(100), 30};
  spec.max_offset = 20;
  EXPECT_EQ(attempt(spec, 0, &msg), K::Infeasible) << msg;
  EXPECT_NE(msg.find("too wide"), std::string::npos) << msg;
  spec.max_offset = 1e300;

  spec.obstacle = g::Circle{lane.position(12), 5};  // the vehicle at s = 10 is inside the margin
  EXPECT_EQ(attempt(spec, 10, &msg), K::Infeasible) << msg;
  EXPECT_NE(msg.find("already within"), std::string::npos) << msg;

  const Vec2 n(0, 1);
  spec.obstacle = g::Circle{lane.position(100) + 12 * n, 5};  // 7 m off the lane, clearance 5
  EXPECT_EQ(attempt(spec, 0, &msg), K::NotNeeded) << msg;
  spec.obstacle = g::Circle{lane.position(5), 3};  // behind the vehicle at s = 50
  EXPECT_EQ(attempt(spec, 50, &msg), K::NotNeeded) << msg;

  spec.obstacle = g::Circle{lane.position(100), 5};
  spec.clearance = 0;
  EXPECT_EQ(attempt(spec, 0, &msg), K::BadInput) << msg;
  spec.clearance = 5;
  spec.obstacle = g::ConvexPolygon{{{90, 30}, {110, 30}, {100, 36}, {110, 40}, {90, 40}}};
  EXPECT_EQ(attempt(spec, 0, &msg), K::BadInput) << msg;

  // A detour cannot start in a turn.
  {
    g::LawnmowerSpec ls;
    ls.polygon = hexagon();
    const auto lm = g::plan_lawnmower(ls);
    g::DetourSpec in_turn;
    in_turn.obstacle = g::Circle{lm.path.position(lm.lanes[1].s_start + 30), 5};
    try {
      g::plan_detour(lm.path, 0.5 * (lm.lanes[0].s_end + lm.lanes[1].s_start), in_turn);
      ADD_FAILURE() << "planned a detour from inside a turn";
    } catch (const PlanningError& e) {
      EXPECT_EQ(e.kind(), K::Infeasible);
      EXPECT_NE(std::string(e.what()).find("not straight"), std::string::npos) << e.what();
    }
  }

  // Obstacle over the end of a lawn-mower lane: the lane bends into the turn.
  g::LawnmowerSpec ls;
  ls.polygon = hexagon();
  ls.spacing = 20;
  const auto lm = g::plan_lawnmower(ls);
  const auto& l0 = lm.lanes[1];
  g::DetourSpec at_end;
  at_end.obstacle = g::Circle{lm.path.position(l0.s_end - 5), 6};
  at_end.clearance = 3;
  try {
    g::plan_detour(lm.path, l0.s_start, at_end);
    ADD_FAILURE() << "planned a detour across a lane end";
  } catch (const PlanningError& e) {
    EXPECT_EQ(e.kind(), K::Infeasible);
    EXPECT_NE(std::string(e.what()).find("lane bends"), std::string::npos) << e.what();
  }
}
