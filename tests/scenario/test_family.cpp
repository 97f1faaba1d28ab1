// The scenario family (scenario/family.h, issue 15 point 7): deterministic
// from the seed, every scenario read back equal by the scenario reader, the
// ranges it claims covered and respected, obstacles that overlap the area
// and keep clear of the starts, the fleet a chain in its left slots at the
// first lane's start; and the mission run on 24 seeds (an outcome for every
// one; the acceptance test, every seed covering the area with every bound
// held, is disabled until issue 15 lands).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "guidance/detour.h"
#include "guidance/lawnmower.h"
#include "scenario/family.h"
#include "scenario/scenario_io.h"
#include "sim/mission.h"
#include "sim/mission_coverage.h"
#include "sim/mission_output.h"
#include "sim/mission_setup.h"

namespace shoal::scenario {
namespace {

using guidance::Vec2;

constexpr int kSeeds = 200;

guidance::Lawnmower plan_of(const Scenario& s) {
  guidance::LawnmowerSpec spec;
  spec.polygon = s.area.polygon;
  spec.heading = s.area.lane_heading;
  spec.spacing = s.area.lane_spacing;
  spec.first_turn = s.area.first_turn;
  return guidance::plan_lawnmower(spec);
}

struct Generated {
  Scenario scenario;
  FamilyDraw draw;
};
// Seeds 1..kSeeds with the default options, generated once for the tests below.
const std::vector<Generated>& family() {
  static const std::vector<Generated> all = [] {
    std::vector<Generated> v(kSeeds);
    for (int i = 0; i < kSeeds; ++i) v[i].scenario = plausible_scenario(i + 1, {}, &v[i].draw);
    return v;
  }();
  return all;
}

Vec2 start_of(const VehicleSpec& v) { return {v.start.x, v.start.y}; }

// An edge neither along x nor along y.
bool rotated(const std::vector<Vec2>& poly) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 e = poly[(i + 1) % poly.size()] - poly[i];
    if (std::abs(e.x()) > 1e-6 && std::abs(e.y()) > 1e-6) return true;
  }
  return false;
}

TEST(ScenarioFamily, SameSeedSameScenarioDifferentSeedsDiffer) {
  std::set<std::string> texts;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const std::string a = write_scenario(plausible_scenario(seed));
    const std::string b = write_scenario(plausible_scenario(seed));
    EXPECT_EQ(a, b) << "seed " << seed;
    texts.insert(a);
  }
  EXPECT_EQ(texts.size(), 20u);
  // Seed 0 and the largest seed are seeds like any other.
  EXPECT_EQ(write_scenario(plausible_scenario(0)), write_scenario(plausible_scenario(0)));
  EXPECT_NO_THROW(plausible_scenario(UINT64_MAX));
}

TEST(ScenarioFamily, EverySeedIsReadBackEqual) {
  const Scenario base = default_scenario();
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Scenario& s = family()[seed - 1].scenario;
    EXPECT_EQ(s.name, fmt::format("family-{}", seed));
    EXPECT_EQ(s.seed, seed);
    const Scenario t = parse_scenario(write_scenario(s), "again.yaml", ResourceResolver::builtin_only());
    EXPECT_EQ(differences(s, t), std::vector<std::string>{}) << "seed " << seed;
    // What the family does not vary is the default scenario's.
    EXPECT_EQ(s.gains_file, base.gains_file);
    EXPECT_EQ(s.slot.distance, base.slot.distance);
    EXPECT_EQ(s.sensors.sonar.range, base.sensors.sonar.range);
    EXPECT_EQ(s.detour_clearance, base.detour_clearance);
    EXPECT_EQ(s.min_separation, base.min_separation);
  }
}

TEST(ScenarioFamily, DistributionsCoverWhatTheyClaim) {
  const FamilyOptions o;
  std::set<std::size_t> fleet_sizes, obstacle_counts, corners;
  std::set<std::string> places, shapes;
  std::set<guidance::Side> turns;
  int rotated_areas = 0, circles = 0, polygons = 0, outages = 0, no_current = 0, no_loss = 0;
  double max_loss = 0, max_delay = 0, max_current = 0, min_speed = 1e9;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Scenario& s = family()[seed - 1].scenario;
    const FamilyDraw& draw = family()[seed - 1].draw;
    fleet_sizes.insert(s.fleet.size());
    obstacle_counts.insert(s.obstacles.size());
    corners.insert(s.area.polygon.size());
    shapes.insert(draw.shape);
    ASSERT_EQ(draw.obstacle_places.size(), s.obstacles.size());
    EXPECT_LE(s.obstacles.size(), static_cast<std::size_t>(draw.obstacles_drawn));
    places.insert(draw.obstacle_places.begin(), draw.obstacle_places.end());
    turns.insert(s.area.first_turn);
    rotated_areas += rotated(s.area.polygon);
    for (const auto& ob : s.obstacles) (std::holds_alternative<guidance::Circle>(ob) ? circles : polygons)++;
    for (const auto& ob : s.obstacles) {
      if (const auto* c = std::get_if<guidance::Circle>(&ob)) {
        EXPECT_LE(c->radius, o.max_obstacle_radius);
      }
    }
    outages += !s.link_outages.empty();
    for (const auto& l : s.link_outages) {
      EXPECT_NE(l.vehicle, "AUV0");  // a follower's
      EXPECT_GE(l.to - l.from, 10 - 0.05);
      EXPECT_LE(l.to - l.from, o.max_outage + 0.05);
    }
    EXPECT_LE(s.link.loss_rate, o.max_loss_rate);
    EXPECT_GE(s.link.loss_rate, 0);
    EXPECT_LE(s.link.delay, o.max_delay);
    max_loss = std::max(max_loss, s.link.loss_rate);
    max_delay = std::max(max_delay, s.link.delay);
    no_loss += s.link.loss_rate == 0;
    if (s.current.kind == vehicle::Current::Kind::None) {
      ++no_current;
    } else {
      EXPECT_EQ(s.current.kind, vehicle::Current::Kind::Uniform);
      const double v = std::hypot(s.current.vx, s.current.vy);
      EXPECT_LE(v, o.max_current) << "seed " << seed;
      max_current = std::max(max_current, v);
    }
    // The area: sides within the options (a rotated one's bounding box is at most sqrt 2 larger).
    Vec2 lo = s.area.polygon.front(), hi = lo;
    for (const auto& p : s.area.polygon) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    EXPECT_LE((hi - lo).maxCoeff(), o.max_side * std::sqrt(2.0) + 0.1) << "seed " << seed;
    EXPECT_GE((hi - lo).minCoeff(), o.min_side / 2) << "seed " << seed;
    // Lanes one formation swath apart: 10 m abeam per follower, plus 20 m.
    EXPECT_EQ(s.area.lane_spacing, 10.0 * (s.fleet.size() - 1) + 20) << "seed " << seed;
    // Duration: the nominal survey time and half again, plus 10 minutes.
    const double survey = plan_of(s).path.length() / s.gains.nominal_speed;
    EXPECT_GE(s.duration, 1.5 * survey + 600) << "seed " << seed;
    EXPECT_LT(s.duration, 1.5 * survey + 601) << "seed " << seed;
    for (const auto& v : s.fleet) min_speed = std::min(min_speed, v.start.u);
  }
  EXPECT_EQ(fleet_sizes, (std::set<std::size_t>{2, 3, 4, 5, 6}));
  EXPECT_EQ(obstacle_counts, (std::set<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(corners, (std::set<std::size_t>{4, 5, 6}));
  EXPECT_EQ(shapes, (std::set<std::string>{"rectangle", "pentagon", "hexagon"}));
  EXPECT_EQ(places, (std::set<std::string>{"inside", "on_lane", "lane_end", "border", "near_start"}));
  EXPECT_EQ(turns.size(), 2u);
  EXPECT_GT(rotated_areas, kSeeds / 4);
  EXPECT_GT(circles, 20);
  EXPECT_GT(polygons, 20);
  EXPECT_GT(outages, kSeeds / 6);
  EXPECT_LT(outages, kSeeds / 2);
  EXPECT_GT(no_current, 0);
  EXPECT_GT(no_loss, 0);
  EXPECT_GT(max_loss, 0.18);
  EXPECT_GT(max_delay, 1.8);
  EXPECT_GT(max_current, 0.18);
  EXPECT_LT(min_speed, 0.5);  // some fleets start (nearly) at rest
}

TEST(ScenarioFamily, ObstaclesOverlapTheAreaAndKeepClearOfEveryStart) {
  const FamilyOptions o;
  int near_start = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Scenario& s = family()[seed - 1].scenario;
    const auto area = guidance::checked_convex_polygon(s.area.polygon, "area");
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
      const auto& ob = s.obstacles[k];
      // Overlap: some point of the obstacle inside the area.
      bool inside = false;
      if (const auto* c = std::get_if<guidance::Circle>(&ob)) {
        inside = guidance::signed_distance(area, c->center) < c->radius;
      } else {
        const auto& v = std::get<guidance::ConvexPolygon>(ob).vertices;
        for (std::size_t i = 0; i < v.size() && !inside; ++i) {
          inside = guidance::segment_distance(area, v[i], v[(i + 1) % v.size()]) == 0;
        }
      }
      EXPECT_TRUE(inside) << "seed " << seed << " obstacle " << k;
      for (const auto& v : s.fleet) {
        const double d = guidance::obstacle_distance(ob, start_of(v));
        EXPECT_GE(d, o.start_clearance) << "seed " << seed << " obstacle " << k << " " << v.name;
        near_start += d < o.start_clearance + 20;
      }
    }
    for (std::size_t i = 0; i < s.fleet.size(); ++i) {
      EXPECT_GE(s.fleet[i].start.u, 0);
      EXPECT_LE(s.fleet[i].start.u, s.fleet[i].params.max_speed);
      for (std::size_t j = 0; j < i; ++j) {
        EXPECT_GE((start_of(s.fleet[i]) - start_of(s.fleet[j])).norm(), s.min_separation) << "seed " << seed;
      }
    }
  }
  EXPECT_GT(near_start, 0);  // obstacles near the start do occur
}

TEST(ScenarioFamily, TheFleetIsAChainInItsLeftSlotsAtTheFirstLanesStart) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Scenario& s = family()[seed - 1].scenario;
    const guidance::Lawnmower plan = plan_of(s);
    ASSERT_FALSE(plan.lanes.empty());
    ASSERT_GE(s.fleet.size(), 2u);
    EXPECT_LT((start_of(s.fleet[0]) - plan.lanes.front().start).norm(), 0.01) << "seed " << seed;
    EXPECT_EQ(s.fleet[0].role, Role::Leader);
    const Vec2 along(std::cos(s.area.lane_heading), std::sin(s.area.lane_heading));
    const Vec2 left(-along.y(), along.x());
    for (std::size_t i = 0; i < s.fleet.size(); ++i) {
      const auto& v = s.fleet[i];
      EXPECT_EQ(v.name, fmt::format("AUV{}", i));
      EXPECT_EQ(v.start.psi, s.area.lane_heading);
      EXPECT_EQ(v.start.u, s.fleet[0].start.u);
      if (i == 0) continue;
      EXPECT_EQ(v.role, Role::Follower);
      EXPECT_EQ(v.leader_index, static_cast<int>(i) - 1);
      const Vec2 rel = start_of(v) - start_of(s.fleet[i - 1]);
      // The left slot: s* cos|theta*| behind, s* sin|theta*| to the left (6 m, 10 m).
      EXPECT_NEAR(rel.dot(along), -s.slot.distance * std::cos(s.slot.bearing), 0.015) << "seed " << seed;
      EXPECT_NEAR(rel.dot(left), s.slot.distance * std::sin(s.slot.bearing), 0.015) << "seed " << seed;
    }
  }
}

TEST(ScenarioFamily, OptionsNotYetSupportedAreRefused) {
  FamilyOptions trees;
  trees.trees = true;
  EXPECT_THROW(plausible_scenario(1, trees), std::invalid_argument);
  FamilyOptions mismatch;
  mismatch.model_mismatch = true;
  EXPECT_THROW(plausible_scenario(1, mismatch), std::invalid_argument);
  FamilyOptions bad;
  bad.min_vehicles = 1;
  EXPECT_THROW(plausible_scenario(1, bad), std::invalid_argument);
}

TEST(ScenarioFamily, OptionsNarrowTheFamily) {
  FamilyOptions o;
  o.min_vehicles = o.max_vehicles = 4;
  o.max_obstacles = 0;
  o.max_current = 0;
  o.max_loss_rate = 0;
  o.outage_share = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Scenario s = plausible_scenario(seed, o);
    EXPECT_EQ(s.fleet.size(), 4u);
    EXPECT_TRUE(s.obstacles.empty());
    EXPECT_EQ(std::hypot(s.current.vx, s.current.vy), 0);
    EXPECT_EQ(s.link.loss_rate, 0);
    EXPECT_TRUE(s.link_outages.empty());
  }
}

// --- the mission on the family -------------------------------------------------

constexpr std::uint64_t kMissionSeeds = 24;

struct SeedRun {
  std::uint64_t seed;
  std::string outcome;
  std::vector<sim::Failure> failures;
};

SeedRun run_seed(std::uint64_t seed) {
  const Scenario s = plausible_scenario(seed);
  const sim::MissionResult r = sim::run_mission(sim::mission_setup(s));
  return {seed, r.outcome, sim::mission_verdict(s, r)};
}

// Every run ends with an outcome and a verdict, whatever it is. The share
// that met the goal is printed, not asserted (issue 15 is what raises it to
// every seed); each failing seed is reproduced by
// `build/shoal run FILE` on the scenario family_bench writes for it.
TEST(ScenarioFamilyMission, EverySeedRunsToAnOutcome) {
  int met = 0;
  std::string failing;
  for (std::uint64_t seed = 1; seed <= kMissionSeeds; ++seed) {
    const Scenario s = plausible_scenario(seed);
    sim::MissionResult r;
    ASSERT_NO_THROW(r = sim::run_mission(sim::mission_setup(s))) << "seed " << seed;
    EXPECT_FALSE(r.outcome.empty()) << "seed " << seed;
    EXPECT_EQ(r.names.size(), s.fleet.size()) << "seed " << seed;
    // (A run may end at t = 0: a leader that finds no feasible detour at its start.)
    EXPECT_GE(r.mission_time, 0) << "seed " << seed;
    EXPECT_LE(r.mission_time, s.duration + s.control_period) << "seed " << seed;
    EXPECT_EQ(r.completed, r.outcome_kind == sim::Outcome::AreaCovered) << "seed " << seed;
    const std::vector<sim::Failure> f = sim::mission_verdict(s, r);
    for (const auto& x : f) EXPECT_FALSE(x.kind.empty() || x.reason.empty()) << "seed " << seed;
    if (f.empty()) {
      ++met;
    } else {
      // The first failure in time (mission_failures lists them by kind).
      const auto first = std::min_element(f.begin(), f.end(), [](const sim::Failure& a, const sim::Failure& b) {
        return a.time.value_or(INFINITY) < b.time.value_or(INFINITY);
      });
      failing += fmt::format("  seed {}: {} ({} failure(s)): {}\n", seed, first->kind, f.size(), first->reason);
    }
  }
  std::printf("scenario family, seeds 1-%d: %d of %d (%.0f %%) covered the area with every bound held\n%s",
              static_cast<int>(kMissionSeeds), met, static_cast<int>(kMissionSeeds), 100.0 * met / kMissionSeeds,
              failing.c_str());
}

// The acceptance test of issue 15 ("a fleet that never collides on any
// plausible scenario"): every seed covers the area with every bound held.
// It fails today (see docs/scenario-family.md for the figure and the
// failing seeds); it is enabled when issue 15 lands.
TEST(ScenarioFamilyMission, DISABLED_EverySeedCoversTheAreaWithEveryBoundHeld) {
  for (std::uint64_t seed = 1; seed <= kMissionSeeds; ++seed) {
    const SeedRun r = run_seed(seed);
    EXPECT_TRUE(r.failures.empty()) << "seed " << seed << ": " << r.failures.front().kind << ": "
                                    << r.failures.front().reason;
  }
}

}  // namespace
}  // namespace shoal::scenario
