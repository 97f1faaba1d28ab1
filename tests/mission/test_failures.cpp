// The mission's verdict: every broken bound and a goal not reached is a
// failure with kind, time, vehicles and value; a figure with no value is null.
#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "scenario/scenario_io.h"
#include "sim/mission_output.h"
#include "sim/mission_setup.h"

namespace shoal::sim {
namespace {

// A finished, clean run of three vehicles, built by hand.
MissionResult clean_result() {
  MissionResult r;
  r.names = {"AUV0", "AUV1", "AUV2"};
  r.mode_switches = {0, 0, 0};
  r.outcome = "area covered";
  r.outcome_kind = Outcome::AreaCovered;
  r.completed = true;
  r.mission_time = 100;
  r.separation = {6.0, 40.0, 1, 2, -1};
  r.clearance = {4.0, 50.0, 2, 0, -1};
  r.leader_string_in_spec = true;
  r.periods = 500;
  return r;
}

const Failure* find(const std::vector<Failure>& f, const std::string& kind) {
  for (const auto& x : f) {
    if (x.kind == kind) return &x;
  }
  return nullptr;
}

TEST(MissionVerdict, ACleanRunHasNoFailure) { EXPECT_TRUE(mission_failures(clean_result(), 3.0).empty()); }

TEST(MissionVerdict, EachBrokenBoundIsOneFailureWithItsFigures) {
  {
    MissionResult r = clean_result();
    r.outcome = "duration reached before the area was covered";
    r.outcome_kind = Outcome::DurationReached;
    const auto f = mission_failures(r, 3.0);
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0].kind, "goal_not_reached");
    EXPECT_EQ(f[0].time, 100.0);
    EXPECT_NE(f[0].reason.find("duration reached"), std::string::npos);
  }
  {
    MissionResult r = clean_result();
    r.separation = {0.4, 61.2, 0, 2, 60.0};
    const auto f = mission_failures(r, 3.0);
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0].kind, "separation");
    EXPECT_EQ(f[0].time, 60.0);  // the first breach
    EXPECT_EQ(f[0].value, 0.4);
    EXPECT_EQ(f[0].vehicles, (std::vector<std::string>{"AUV0", "AUV2"}));
  }
  {
    MissionResult r = clean_result();
    r.clearance = {-2.5, 80, 1, 0, 79};
    const auto f = mission_failures(r, 3.0);
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0].kind, "clearance");
    EXPECT_EQ(f[0].value, -2.5);
    EXPECT_EQ(f[0].vehicles, std::vector<std::string>{"AUV1"});
  }
  {
    MissionResult r = clean_result();
    r.violations = 2;
    r.first_violation_time = 12.4;
    r.first_violation_vehicle = 1;
    const auto f = mission_failures(r, 3.0);
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0].kind, "supervisor_refusal");
    EXPECT_EQ(f[0].value, 2.0);
    EXPECT_EQ(f[0].time, 12.4);
  }
  {
    MissionResult r = clean_result();
    r.leader_string = {"OD", "LOA"};
    r.leader_string_times = {10, 11};
    r.leader_string_in_spec = false;
    r.leader_string_leaves_at = 1;
    const auto f = mission_failures(r, 3.0);
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0].kind, "outside_specification");
    EXPECT_EQ(f[0].time, 11.0);
    EXPECT_NE(f[0].reason.find("LOA"), std::string::npos);
  }
}

TEST(MissionVerdict, CoverageALostVehicleAndADroppedCommandAreFailures) {
  MissionResult r = clean_result();
  r.final_states = {{"PFL|PFL", false, 1, false}, {"S|LOST", true, 0, true}, {"KLF|KF", false, 1, false}};
  r.commands_dropped = 2;
  r.first_drop_time = 7.0;
  r.first_drop_vehicle = 0;
  const auto f = mission_failures(r, 3.0, 0.871, 0.95);
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0].kind, "coverage");
  EXPECT_EQ(f[0].value, 0.871);
  EXPECT_EQ(f[1].kind, "vehicle_lost");
  EXPECT_EQ(f[1].vehicles, std::vector<std::string>{"AUV1"});
  EXPECT_EQ(f[2].kind, "command_not_sent");
  EXPECT_EQ(f[2].value, 2.0);
  // Coverage at the bound, or not given, is no failure.
  r.final_states[1].surfaced = false;
  r.commands_dropped = 0;
  EXPECT_TRUE(mission_failures(r, 3.0, 0.95, 0.95).empty());
  EXPECT_TRUE(mission_failures(r, 3.0).empty());
}

TEST(MissionVerdict, NoValueIsNullNotAPlaceholder) {
  MissionResult r = clean_result();
  r.names = {"AUV0"};
  r.mode_switches = {0};
  r.separation = {};
  r.clearance = {};
  r.periods = 0;
  const auto j = summary_json(r, mission_failures(r, 3.0), {});
  EXPECT_TRUE(j["min_vehicle_separation_m"].is_null());
  EXPECT_TRUE(j["min_obstacle_clearance_m"].is_null());
  EXPECT_TRUE(j["saturation_share"].is_null());
  EXPECT_TRUE(j["formation_errors"]["KRF"]["distance"]["rms"].is_null());
  EXPECT_EQ(j["formation_errors"]["KRF"]["distance"]["samples"], 0);
  EXPECT_TRUE(j["failures"].is_array());
  EXPECT_TRUE(j["goal_met"].get<bool>());
  // Nothing in the document is a huge stand-in number.
  std::function<void(const nlohmann::ordered_json&)> walk = [&](const nlohmann::ordered_json& v) {
    if (v.is_number_float()) {
      EXPECT_LT(std::abs(v.get<double>()), 1e12) << v;
    }
    if (v.is_structured()) {
      for (const auto& x : v) walk(x);
    }
  };
  walk(j);
}

// Real runs: the shipped blocked lane fails its goal; the default scenario
// with a minimum separation above its formation's spacing breaks that bound.
TEST(MissionVerdict, RealRunsReportTheirFailures) {
  {
    const scenario::Scenario s = scenario::load_scenario(std::string(SHOAL_SOURCE_DIR) + "/scenarios/blocked_lane.yaml");
    const MissionResult r = run_mission(mission_setup(s));
    const auto f = mission_failures(r, s.min_separation);
    ASSERT_NE(find(f, "goal_not_reached"), nullptr);
    EXPECT_NEAR(*find(f, "goal_not_reached")->time, r.mission_time, 1e-9);
    EXPECT_EQ(find(f, "separation"), nullptr);
  }
  {
    scenario::Scenario s = scenario::default_scenario();
    s.min_separation = 11.0;  // the slots are 11.66 m from their leaders, AUV0-AUV2 farther
    s.duration = 200;
    const MissionResult r = run_mission(mission_setup(s));
    const auto f = mission_failures(r, s.min_separation);
    const Failure* sep = find(f, "separation");
    ASSERT_NE(sep, nullptr);
    EXPECT_LT(*sep->value, 11.0);
    EXPECT_NEAR(*sep->value, r.min_separation, 1e-12);
    ASSERT_EQ(sep->vehicles.size(), 2u);
    EXPECT_GE(*sep->time, 0.0);
    EXPECT_LE(*sep->time, r.separation.time);  // first breach no later than the least value
    ASSERT_NE(find(f, "goal_not_reached"), nullptr);  // 200 s cannot cover the area
  }
}

}  // namespace
}  // namespace shoal::sim
