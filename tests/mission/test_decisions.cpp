// The supervisor decides: the executive's choices among controllable events
// come from what phi(x) enables, for specifications other than the shipped
// one, and a run ends at once when phi enables no way on.
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "des/formats.h"
#include "common/input_error.h"
#include "mission/reliable.h"
#include "scenario/scenario_io.h"
#include "sim/mission_coverage.h"
#include "sim/mission_output.h"
#include "sim/mission_setup.h"

namespace shoal::sim {
namespace {

std::string read(const std::string& rel) {
  std::ifstream in(std::string(SHOAL_SOURCE_DIR) + "/" + rel);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// The shipped file with each `from` replaced by `to` (each must occur).
std::string edited(const std::string& rel, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string t = read(rel);
  for (const auto& [from, to] : edits) {
    const auto at = t.find(from);
    if (at == std::string::npos) throw std::runtime_error("test setup: no '" + from + "' in " + rel);
    t.replace(at, from.size(), to);
  }
  return t;
}

struct Variant {
  const char* name;
  std::vector<std::pair<std::string, std::string>> edits;
};

const std::vector<Variant>& variants() {
  static const std::vector<Variant> v = {
      {"shipped", {}},
      {"no bypass on the right", {{"  - PC_L ROA OA_LR\n", ""}, {"  - PC_R ROA OA_RR\n", ""}}},
      {"no bypass on the left", {{"  - PC_L LOA OA_LL\n", ""}, {"  - PC_R LOA OA_RL\n", ""}}},
      {"always left", {{"  - PFL BR G2\n", "  - PFL BR G1\n"}, {"  - PC_LR MR G2\n", "  - PC_LR ML G1\n"}}},
      {"always right",
       {{"  - G1 MFL PFL\n", "  - G1 MFR PFR\n"}, {"  - PFR BR G1\n", "  - PFR BR G2\n"}, {"  - PC_RL ML G1\n", "  - PC_RL MR G2\n"}}},
  };
  return v;
}

scenario::Scenario with_leader_spec(const Variant& v) {
  scenario::Scenario s = scenario::default_scenario();
  s.supervisors.leader_spec.model = des::parse_yaml(edited("models/des/leader_spec.yaml", v.edits), v.name);
  return s;
}

bool fired(const MissionResult& r, int vehicle, const std::string& event) {
  for (const auto& e : r.events) {
    if (e.vehicle == vehicle && e.event == event && e.note.rfind("REFUSED", 0) != 0) return true;
  }
  return false;
}

TEST(SupervisorDecides, EverySpecificationVariantFliesTheLanesWithEveryBoundHeld) {
  for (const Variant& v : variants()) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(std::string(v.name) + ", seed " + std::to_string(seed));
      scenario::Scenario s = with_leader_spec(v);
      s.seed = seed;
      const MissionResult r = run_mission(mission_setup(s));
      const double covered = mission_coverage(s, r);
      const auto failures = mission_verdict(s, r);
      // Always one side: on every other lane the followers lie over the strip
      // already surveyed, so the tracks cover about 88 % (below the 95 % the
      // scenario asks): the specification's choice, reported as a failure.
      const bool one_side = std::string(v.name).rfind("always", 0) == 0;
      for (const auto& f : failures) {
        if (one_side && f.kind == "coverage") {
          EXPECT_GT(covered, 0.85);
          continue;
        }
        ADD_FAILURE() << f.kind << ": " << f.reason;
      }
      if (one_side) {
        EXPECT_LT(covered, 0.95);
      }
      EXPECT_EQ(r.outcome_kind, Outcome::AreaCovered) << r.outcome;
      EXPECT_EQ(r.violations, 0);
    }
  }
}

TEST(SupervisorDecides, TheChoicesAreTheSpecificationsNotTheShippedOnes) {
  const auto& v = variants();
  {
    const MissionResult r = run_mission(mission_setup(with_leader_spec(v[1])));  // no bypass on the right
    EXPECT_TRUE(fired(r, 0, "LOA"));
    EXPECT_FALSE(fired(r, 0, "ROA"));
  }
  {
    const MissionResult r = run_mission(mission_setup(with_leader_spec(v[0])));  // shipped: the shorter side, right
    EXPECT_TRUE(fired(r, 0, "ROA"));
    EXPECT_GT(r.keep_left.ds.n, 0u);
    EXPECT_GT(r.keep_right.ds.n, 0u);
  }
  {
    const MissionResult r = run_mission(mission_setup(with_leader_spec(v[3])));  // always left
    EXPECT_EQ(r.keep_right.ds.n, 0u);  // no follower ever kept the right formation
    EXPECT_FALSE(fired(r, 0, "MFR"));
    EXPECT_FALSE(fired(r, 1, "MFR"));
    EXPECT_FALSE(fired(r, 2, "MFR"));
  }
  {
    const MissionResult r = run_mission(mission_setup(with_leader_spec(v[4])));  // always right
    EXPECT_EQ(r.keep_left.ds.n, 0u);
    EXPECT_FALSE(fired(r, 0, "MFL"));
  }
}

// A rock too wide to pass on the left within a lane spacing, with a
// specification that allows only the left: the run ends when the leader is
// in PC, naming the state, instead of waiting out the duration.
TEST(SupervisorDecides, NoWayEndsAtOnceNamingTheState) {
  scenario::Scenario s = with_leader_spec(variants()[1]);  // no bypass on the right
  s.obstacles = {guidance::ConvexPolygon{{{140, 18}, {170, 18}, {170, 90}, {140, 90}}}};
  const MissionResult r = run_mission(mission_setup(s));
  EXPECT_EQ(r.outcome_kind, Outcome::SupervisorAllowsNoWay) << r.outcome;
  EXPECT_NE(r.outcome.find("the supervisor allows no way to bypass obstacle 0"), std::string::npos) << r.outcome;
  EXPECT_NE(r.outcome.find("PC|PC_L"), std::string::npos) << r.outcome;
  EXPECT_NE(r.outcome.find("the right side only"), std::string::npos) << r.outcome;
  EXPECT_LT(r.mission_time, 200.0);  // at the rock, not at the 3000 s limit
  const auto f = mission_failures(r, s.min_separation);
  ASSERT_FALSE(f.empty());
  EXPECT_EQ(f[0].kind, "goal_not_reached");
  // With the shipped specification the same rock is passed on the right.
  scenario::Scenario shipped = s;
  shipped.supervisors.leader_spec = scenario::default_scenario().supervisors.leader_spec;
  const MissionResult ok = run_mission(mission_setup(shipped));
  EXPECT_TRUE(fired(ok, 0, "ROA"));
  EXPECT_NE(ok.outcome_kind, Outcome::SupervisorAllowsNoWay) << ok.outcome;
}

TEST(SupervisorDecides, LivenessIsReportedNextToThePrefixCheck) {
  const scenario::Scenario s = scenario::load_scenario(std::string(SHOAL_SOURCE_DIR) + "/scenarios/blocked_lane.yaml");
  const MissionResult r = run_mission(mission_setup(s));
  ASSERT_EQ(r.final_states.size(), r.names.size());
  // The leader stopped in PC: not marked (G1, G2 are), a few events from one.
  EXPECT_NE(r.final_states[0].state.find("PC"), std::string::npos) << r.final_states[0].state;
  EXPECT_FALSE(r.final_states[0].marked);
  EXPECT_GE(r.final_states[0].events_to_marked, 2);
  const auto j = summary_json(r, mission_failures(r, s.min_separation), {});
  EXPECT_EQ(j["final_supervisor_states"].size(), r.names.size());
  EXPECT_FALSE(j["final_supervisor_states"][0]["marked"].get<bool>());
}

// An event the executive needs, renamed in copies of the models (which stay
// valid and pass every check): an input error naming it, never a crash.
TEST(SupervisorDecides, AMissingEventIsAnInputErrorNamingIt) {
  struct Case {
    const char* event;
    const char* plant;
    const char* spec;
    bool leader;
  };
  for (const Case& c : {Case{"LL", "models/des/follower_plant.yaml", "models/des/follower_spec.yaml", false},
                        Case{"MFR", "models/des/follower_plant.yaml", "models/des/follower_spec.yaml", false},
                        Case{"ROA", "models/des/leader_plant.yaml", "models/des/leader_spec.yaml", true},
                        Case{"BR", "models/des/leader_plant.yaml", "models/des/leader_spec.yaml", true}}) {
    SCOPED_TRACE(c.event);
    auto rename = [&](const std::string& rel) {
      std::string t = read(rel);
      const std::string from = c.event;
      for (std::size_t at = 0; (at = t.find(from, at)) != std::string::npos; at += from.size() + 3) {
        const bool word_start = at == 0 || !std::isalnum(static_cast<unsigned char>(t[at - 1]));
        const bool word_end = at + from.size() >= t.size() || !std::isalnum(static_cast<unsigned char>(t[at + from.size()]));
        if (word_start && word_end) t.replace(at, from.size(), from + "_x");
      }
      return des::parse_yaml(t, "renamed_" + rel);
    };
    scenario::Scenario s = scenario::default_scenario();
    auto& plant = c.leader ? s.supervisors.leader_plant : s.supervisors.follower_plant;
    auto& spec = c.leader ? s.supervisors.leader_spec : s.supervisors.follower_spec;
    plant.model = rename(c.plant);
    plant.model.set_source(std::string("renamed_") + c.plant);
    spec.model = rename(c.spec);
    try {
      run_mission(mission_setup(s));
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("no event '") + c.event + "'"), std::string::npos) << what;
      EXPECT_NE(what.find(std::string("renamed_") + c.plant), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace shoal::sim

namespace shoal::sim {
namespace {

// Commands and status over a lossy, slow link, acknowledged and resent: the
// default mission with 20 % of the messages lost and 2 s delay covers the
// area for seeds 1-8 (sent once, as before, seeds 2-4 of 5 % loss stalled).
TEST(ReliableLink, TwentyPercentLossAndTwoSecondsDelayStillCoverTheArea) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    scenario::Scenario s = scenario::default_scenario();
    s.seed = seed;
    s.link.loss_rate = 0.2;
    s.link.delay = 2.0;
    const MissionResult r = run_mission(mission_setup(s));
    for (const auto& f : mission_verdict(s, r)) {
      ADD_FAILURE() << f.kind << ": " << f.reason;
    }
    int lost = 0, resent = 0, acks = 0;
    for (const auto& e : r.events) {
      lost += e.note.find("lost on the link") != std::string::npos;
      resent += e.event.rfind("resend ", 0) == 0;
      acks += e.event.rfind("ack ", 0) == 0;
    }
    // Every message is in the log: some were lost and resent, all acknowledged.
    EXPECT_GT(lost, 0);
    EXPECT_GT(resent, 0);
    EXPECT_GT(acks, 0);
    EXPECT_EQ(r.violations, 0);  // a duplicate is never fired twice
  }
}

TEST(ReliableLink, ADuplicateCommandIsAcknowledgedNotTakenAgain) {
  mission::CommandInbox in;
  EXPECT_EQ(in.receive(1), mission::CommandInbox::Take::New);
  EXPECT_EQ(in.receive(1), mission::CommandInbox::Take::Duplicate);
  EXPECT_EQ(in.receive(3), mission::CommandInbox::Take::OutOfOrder);  // 2 was lost: 3 waits for it
  EXPECT_EQ(in.taken(), 1u);
  EXPECT_EQ(in.receive(2), mission::CommandInbox::Take::New);
  EXPECT_EQ(in.receive(3), mission::CommandInbox::Take::New);
  mission::CommandOutbox out;
  EXPECT_EQ(out.push(0), 1u);
  EXPECT_EQ(out.push(2), 2u);
  EXPECT_TRUE(out.due(0, 2));
  out.transmitted(0);
  EXPECT_FALSE(out.due(1.9, 2));
  EXPECT_TRUE(out.due(2.0, 2));
  out.acknowledge(1);
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(out[0].event, 2);
  out.acknowledge(5);
  EXPECT_TRUE(out.empty());
  mission::StatusOutbox st;
  EXPECT_TRUE(st.update(4));
  EXPECT_FALSE(st.update(4));  // unchanged: no new report
  st.acknowledge(0, st.seq());
  EXPECT_FALSE(st.owed(0));
  EXPECT_TRUE(st.owed(1));
  EXPECT_TRUE(st.update(8));
  EXPECT_TRUE(st.owed(0));
}

}  // namespace
}  // namespace shoal::sim
