// The hybrid mission end to end on a small area with one obstacle on the
// first lane: supervisors in the loop, no violation, the paper's sequence.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "des/builder.h"
#include "des/model_io.h"
#include "sim/mission.h"
#include "vehicle/params_io.h"
#include "control/formation.h"
#include "control/saturation.h"
#include "guidance/lawnmower.h"
#include "report/coverage.h"
#include "scenario/scenario_io.h"
#include "sim/mission_coverage.h"
#include "sim/mission_setup.h"
#include "sim/string_in_language.h"
#include "support/sampled_coverage.h"
#include "vehicle/vehicle.h"

namespace shoal::sim {
namespace {

std::string src(const std::string& p) { return std::string(SHOAL_SOURCE_DIR) + "/" + p; }

MissionSetup small_mission() {
  MissionSetup s;
  s.gains = control::load_gains(src("models/gains/mission.yaml"));  // the gains shoal run uses
  s.survey.polygon = {{0, 0}, {400, 0}, {400, 160}, {0, 160}};
  s.survey.heading = 0;
  s.survey.spacing = 40;
  s.survey.first_turn = guidance::Side::Left;
  s.obstacles = {guidance::Circle{guidance::Vec2(150, 22), 6}};
  s.leader_plant = des::read_automaton(src("models/des/leader_plant.yaml"));
  s.leader_spec = des::read_automaton(src("models/des/leader_spec.yaml"));
  s.follower_plant = des::read_automaton(src("models/des/follower_plant.yaml"));
  s.follower_spec = des::read_automaton(src("models/des/follower_spec.yaml"));
  s.relay_plant = des::read_automaton(src("models/des/relay_plant.yaml"));
  s.relay_spec = des::read_automaton(src("models/des/relay_spec.yaml"));
  const vehicle::Params p = vehicle::load_params(src("models/vehicles/paper_auv.yaml"));
  // The lawn-mower's first lane starts at x = 0 along the strip centre y = 20.
  vehicle::State l;
  l.x = 0;
  l.y = 20;
  l.u = 1.5;
  s.fleet.push_back({"AUV0", p, l, -1});
  vehicle::State prev = l;
  for (int i = 1; i <= 2; ++i) {
    const guidance::Vec2 slot = control::slot_point(prev, control::Slot::left());
    vehicle::State f = prev;
    f.x = slot.x();
    f.y = slot.y();
    s.fleet.push_back({"AUV" + std::to_string(i), p, f, i - 1});
    prev = f;
  }
  s.duration = 2000;
  return s;
}

// The reproduced failure on this area: a follower met the obstacle in a
// gathering turn, its own detour was laid along its heading of that instant,
// and it cut across the obstacle (-5.3 m at t = 222 s with seed 1; -1.9 to
// -5.3 m with seeds 1 to 8). Laid on the course it can hold, every seed keeps
// 6 m clear.
TEST(Mission, SmallAreaFollowersKeepClearOfTheObstacle) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    MissionSetup s = small_mission();
    s.seed = seed;
    const MissionResult r = run_mission(s);
    int follower_detours = 0;
    for (const auto& e : r.events) follower_detours += e.vehicle > 0 && e.event == "OD";
    EXPECT_GT(follower_detours, 0) << "seed " << seed;  // the followers really bypass on their own
    // Detours are planned 5 m clear; 1 m is allowed for tracking error.
    EXPECT_GT(r.min_clearance, 5.0 - 1.0) << "seed " << seed;
    EXPECT_EQ(r.violations, 0) << "seed " << seed;
    EXPECT_TRUE(r.leader_string_in_spec) << "seed " << seed;
  }
}

// The obstacle 2 m off the first lane of a smaller area, end to end. It
// failed on four defects after the clearance fix: AUV2 kept formation on an
// AUV1 that was on its own detour and then braking to gather (1.57 m apart,
// keep-left RMS 2.13 m); gathering from the wrong side behind a slow slot
// chattered for over 1000 s; the leader, in G, ran past its lane's end and
// fired BR for the old lane after MFR; the keeping law then ran a follower
// up to 16.7 m/s.
TEST(Mission, SmallAreaObstacleNextToTheLane) {
  const MissionResult r = run_mission(small_mission());
  std::printf("outcome: %s; time %.0f s; violations %d; min separation %.2f m; min clearance %.2f m; leader string in L(H): %d\n",
              r.outcome.c_str(), r.mission_time, r.violations, r.min_separation, r.min_clearance, r.leader_string_in_spec);
  std::printf("keep left: ds RMS %.3f max %.3f, dtheta RMS %.4f max %.4f (n %llu); keep right: ds RMS %.3f dtheta RMS %.4f (n %llu)\n",
              r.keep_left.ds.rms(), r.keep_left.ds.max_abs, r.keep_left.dtheta.rms(), r.keep_left.dtheta.max_abs,
              (unsigned long long)r.keep_left.ds.n, r.keep_right.ds.rms(), r.keep_right.dtheta.rms(),
              (unsigned long long)r.keep_right.ds.n);
  EXPECT_TRUE(r.completed) << r.outcome;
  EXPECT_EQ(r.violations, 0);
  EXPECT_TRUE(r.leader_string_in_spec);
  EXPECT_GT(r.min_separation, 3.0);
  // Detours are planned 5 m clear; 1 m is allowed for tracking error.
  EXPECT_GT(r.min_clearance, 5.0 - 1.0);
  EXPECT_LE(r.keep_left.ds.rms(), 1.0);
  EXPECT_LE(r.keep_left.dtheta.rms(), 0.05);
  EXPECT_LE(r.keep_right.ds.rms(), 1.0);
  EXPECT_LE(r.keep_right.dtheta.rms(), 0.05);
  EXPECT_GT(r.keep_right.ds.n, 100u);
  // The leader's log holds, in order: OD, a bypass, a change of formation,
  // BR, and a return to the left formation.
  const char* wanted[][2] = {{"OD", ""}, {"LOA", "ROA"}, {"ML", "MR"}, {"BR", ""}, {"MFL", ""}};
  std::size_t next = 0;
  for (const auto& e : r.events) {
    if (next < 5 && e.vehicle == 0 && (e.event == wanted[next][0] || e.event == wanted[next][1])) ++next;
  }
  EXPECT_EQ(next, 5u);
}

// Per period, the mode of each vehicle (samples come one per vehicle and period).
std::vector<std::vector<std::string>> modes_by_period(const MissionResult& r) {
  std::vector<std::vector<std::string>> m;
  for (const auto& smp : r.samples) {
    if (smp.period >= m.size()) m.resize(smp.period + 1, std::vector<std::string>(r.names.size()));
    m[smp.period][smp.vehicle] = r.mode_of_state[smp.vehicle][smp.sup_state];
  }
  return m;
}

TEST(Mission, AFollowerKeepsFormationOnlyOnALeaderThatKeepsOne) {
  // AUV1 leads AUV2. It used to relay the group leader's messages as they
  // came, so AUV2 kept formation on it while AUV1 was on its own detour
  // (OFA, 2.2 m/s) and then gathering (braking to 0.46 m/s): 67 s in KLF
  // with distance errors up to 9.4 m, and 1.57 m apart. Now AUV1 sends AUV2
  // ML/MR when it leaves its formation and MFL/MFR once it keeps one and
  // AUV2 is gathered for it, each only where AUV2's specification accepts it.
  const MissionResult r = run_mission(small_mission());
  EXPECT_EQ(r.violations, 0);
  const auto modes = modes_by_period(r);
  const auto keeps = [](const std::string& m) { return m == "KLF" || m == "KRF"; };
  // A message takes the link delay (0.5 s) and a period to act.
  const std::size_t grace = static_cast<std::size_t>(std::ceil(1.0 / r.h));
  std::size_t since_leader_kept = 0, blind = 0, periods_auv1_off = 0;
  for (const auto& m : modes) {
    since_leader_kept = keeps(m[1]) && m[1] == m[2] ? 0 : since_leader_kept + 1;
    if (!keeps(m[1])) ++periods_auv1_off;
    if (keeps(m[2]) && since_leader_kept > grace) ++blind;
  }
  EXPECT_GT(periods_auv1_off, 300u);  // AUV1 does leave its formation (own detour, gathering)
  EXPECT_EQ(blind, 0u) << blind * r.h << " s of AUV2 keeping formation on an AUV1 not keeping it";
  EXPECT_GT(r.min_separation, 3.0);
}

// The keeper regulates distance and bearing to its actual leader, so it
// may start only inside the keeping law's admissible set against that
// leader. The gatherer's own test reads the slot it gathers for (the ideal
// pose down the chain); with it alone AUV2 started keeping 1.69 m and 0.31
// rad from its slot while AUV1 was still settling (seed 1, handover at 1.5
// m and 0.15 rad). The state moves between the test and the entry (the
// message's delay and a period), hence the small allowance (0.1 m, 0.03 rad).
TEST(Mission, FollowersStartKeepingInsideTheAdmissibleSetOfTheirActualLeader) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    scenario::Scenario s = scenario::default_scenario();
    s.seed = seed;
    const MissionSetup setup = mission_setup(s);
    const MissionResult r = run_mission(setup);
    const auto modes = modes_by_period(r);
    const control::GatheringParams& gp = setup.gains.gathering;
    std::vector<std::vector<const vehicle::State*>> x(modes.size(), std::vector<const vehicle::State*>(r.names.size()));
    for (const auto& smp : r.samples) x[smp.period][smp.vehicle] = &smp.x;
    int entries = 0;
    for (std::size_t k = 1; k < modes.size(); ++k) {
      for (std::size_t i = 1; i < r.names.size(); ++i) {
        const std::string& m = modes[k][i];
        if ((m != "KLF" && m != "KRF") || modes[k - 1][i] == m) continue;
        ++entries;
        const auto leader = static_cast<std::size_t>(setup.fleet[i].leader);
        const control::RelativePose rp = control::relative_pose(*x[k][leader], *x[k][i]);
        const double bearing = m == "KRF" ? setup.slot_bearing : -setup.slot_bearing;
        EXPECT_LT(std::abs(rp.s - setup.slot_distance), gp.handover_ds + 0.1)
            << "seed " << seed << ", " << r.names[i] << " at " << k * r.h << " s";
        EXPECT_LT(std::abs(control::modulo_pi(rp.theta - bearing)), gp.handover_dtheta + 0.03)
            << "seed " << seed << ", " << r.names[i] << " at " << k * r.h << " s";
      }
    }
    EXPECT_GE(entries, 10) << "seed " << seed;  // every lane and re-formation
  }
}

TEST(Mission, ALeaderStillGatheringAtItsLaneEndWaitsThere) {
  // BR (and the lane count) exists only in a formation mode: a leader still
  // in G at the end of its lane used to creep on, through the U-turn and
  // along the next lane unseen by its supervisor, and fire BR for the old
  // lane after MFR. Here the followers start 350 m behind, so the leader
  // reaches the end of the first lane before they have gathered: it must
  // wait there (its followers gather on a slot at rest), and every BR must
  // come at the end of the lane it names.
  MissionSetup s = small_mission();
  s.obstacles.clear();
  for (std::size_t i = 1; i < s.fleet.size(); ++i) s.fleet[i].start.x -= 350;
  const MissionResult r = run_mission(s);
  EXPECT_TRUE(r.completed) << r.outcome;
  EXPECT_EQ(r.violations, 0);
  EXPECT_TRUE(r.leader_string_in_spec);
  EXPECT_GT(r.min_separation, 3.0);
  const guidance::Lawnmower plan = guidance::plan_lawnmower(s.survey);
  std::vector<int> borders(r.names.size(), 0);
  double first_formation = -1, first_border = -1;
  for (const auto& e : r.events) {
    if (e.vehicle == 0 && e.event == "MFL" && first_formation < 0) first_formation = e.t;
    if (e.event != "BR") continue;
    ++borders[e.vehicle];
    if (e.vehicle != 0) continue;
    if (first_border < 0) first_border = e.t;
    const int lane = std::stoi(e.note.substr(e.note.rfind(' ') + 1)) - 1;  // "end of lane N"
    ASSERT_EQ(lane, borders[0] - 1) << e.t;                                // counted in order
    const auto period = static_cast<std::uint32_t>(std::lround(e.t / r.h));
    for (const auto& smp : r.samples) {
      if (smp.vehicle != 0 || smp.period != period) continue;
      EXPECT_LT((guidance::Vec2(smp.x.x, smp.x.y) - plan.lanes[lane].end).norm(), 5.0) << "BR at t = " << e.t;
    }
  }
  // The formation is made at the end of the first lane, where the leader
  // waited, and BR follows at once.
  EXPECT_GT(first_formation, 0);
  EXPECT_LE(first_border - first_formation, 1.0);
  for (std::size_t v = 1; v < r.names.size(); ++v) EXPECT_EQ(borders[v], borders[0]) << r.names[v];
}

}  // namespace
}  // namespace shoal::sim

namespace shoal::sim {
namespace {

// A mission's tracks and the scenario's area and obstacles, as the report
// module takes them.
struct CoverageInput {
  std::vector<report::Point> area;
  std::vector<report::Circle> circles;
  std::vector<std::vector<report::Point>> polygons;
  std::vector<report::Polyline> tracks;
};

CoverageInput coverage_input(const scenario::Scenario& s, const MissionResult& r) {
  CoverageInput in;
  for (const auto& p : s.area.polygon) in.area.push_back({p.x(), p.y()});
  for (const auto& o : s.obstacles) {
    if (const auto* c = std::get_if<guidance::Circle>(&o)) {
      in.circles.push_back({c->center.x(), c->center.y(), c->radius});
    } else {
      in.polygons.emplace_back();
      for (const auto& p : std::get<guidance::ConvexPolygon>(o).vertices) in.polygons.back().push_back({p.x(), p.y()});
    }
  }
  in.tracks.resize(r.names.size());
  for (const auto& smp : r.samples) in.tracks[smp.vehicle].points.push_back({smp.x.x, smp.x.y});
  return in;
}

// Coverage as `shoal run` computes it (sim/mission_coverage.h).
double coverage(const scenario::Scenario& s, const MissionResult& r) { return mission_coverage(s, r); }

bool in_order(const MissionResult& r, int vehicle, const std::vector<std::vector<std::string>>& steps) {
  std::size_t next = 0;
  for (const auto& e : r.events) {
    if (next == steps.size()) break;
    if (e.vehicle != vehicle) continue;
    for (const auto& alt : steps[next]) {
      if (e.event == alt) {
        ++next;
        break;
      }
    }
  }
  return next == steps.size();
}

TEST(Mission, ThePapersDefaultScenarioEndToEnd) {
  const scenario::Scenario s = scenario::default_scenario();
  const MissionResult r = run_mission(mission_setup(s));
  const double covered = coverage(s, r);
  std::printf("default: %s in %.0f s, covered %.1f %%, min separation %.2f m, min clearance %.2f m, violations %d,\n"
              "  KLF RMS %.3f m / %.4f rad, KRF RMS %.3f m / %.4f rad, %.0f simulated s per wall s\n",
              r.outcome.c_str(), r.mission_time, 100 * covered, r.min_separation, r.min_clearance, r.violations,
              r.keep_left.ds.rms(), r.keep_left.dtheta.rms(), r.keep_right.ds.rms(), r.keep_right.dtheta.rms(),
              r.simulated_seconds / r.wall_seconds);
  EXPECT_TRUE(r.completed) << r.outcome;
  EXPECT_GE(covered, 0.95);
  EXPECT_LE(covered, 1.0);
  EXPECT_GE(r.min_separation, 3.0);
  EXPECT_GE(r.min_clearance, s.detour_clearance);
  EXPECT_EQ(r.violations, 0);
  EXPECT_TRUE(r.leader_string_in_spec);
  EXPECT_LE(r.keep_left.ds.rms(), 1.0);
  EXPECT_LE(r.keep_left.dtheta.rms(), 0.05);
  EXPECT_LE(r.keep_right.ds.rms(), 1.0);
  EXPECT_LE(r.keep_right.dtheta.rms(), 0.05);
  EXPECT_TRUE(in_order(r, 0, {{"OD"}, {"LOA", "ROA"}, {"ML", "MR", "MFL", "MFR"}, {"BR"}, {"MFL"}}));
  // The change of formation after the detour is the paper's: right.
  EXPECT_TRUE(in_order(r, 0, {{"ROA"}, {"MR"}, {"MFR"}}));
}

// Seed 1 is the required run; the margin must hold for the measurement
// errors of any seed. With detours planned 1 m wider than the clearance,
// seeds 7, 9 and 10 came within 4.2-4.8 m of the rock (a follower in OFA,
// pushed by the distance term, overshoots the detour's first turn).
TEST(Mission, DefaultScenarioKeepsTheMarginForEverySeed) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    scenario::Scenario s = scenario::default_scenario();
    s.seed = seed;
    const MissionResult r = run_mission(mission_setup(s));
    EXPECT_TRUE(r.completed) << "seed " << seed << ": " << r.outcome;
    EXPECT_GE(r.min_clearance, s.detour_clearance) << "seed " << seed;
    EXPECT_GE(r.min_separation, 3.0) << "seed " << seed;
    EXPECT_EQ(r.violations, 0) << "seed " << seed;
  }
}

TEST(Mission, LinkOutageOfSixtySecondsIsHandledAsTheSupervisorsAllow) {
  const scenario::Scenario s = scenario::load_scenario(std::string(SHOAL_SOURCE_DIR) + "/scenarios/link_outage.yaml");
  ASSERT_FALSE(s.link_outages.empty());
  const MissionResult r = run_mission(mission_setup(s));
  bool lost = false, found = false;
  for (const auto& e : r.events) {
    if (r.names[e.vehicle] == s.link_outages[0].vehicle && e.event == "LL") lost = true;
    if (lost && r.names[e.vehicle] == s.link_outages[0].vehicle && e.event == "LF") found = true;
  }
  EXPECT_TRUE(lost);
  EXPECT_TRUE(found);
  EXPECT_EQ(r.violations, 0);
  EXPECT_TRUE(r.completed) << r.outcome;
}

TEST(Mission, AnObstacleWithNoFeasibleDetourEndsInALoggedOutcome) {
  const scenario::Scenario s = scenario::load_scenario(std::string(SHOAL_SOURCE_DIR) + "/scenarios/blocked_lane.yaml");
  const MissionResult r = run_mission(mission_setup(s));
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.outcome.find("no feasible detour"), std::string::npos) << r.outcome;
  EXPECT_EQ(r.violations, 0);
  bool reasons = false;
  for (const auto& e : r.events) reasons = reasons || e.note.find("no detour on the") != std::string::npos;
  EXPECT_TRUE(reasons);
}

// The covered share of the default mission's tracks against an independent
// estimate (support/sampled_coverage.h: a lattice of 0.7 m anchored at the
// origin, every segment stamped with the exact distance), both ways: the
// two measure the same area at different resolutions, so they agree within
// the resolution (0.06 % apart here; 0.4 % allowed), and a miscount either
// way shows: cells counted twice, or a swath 10 % too narrow (96.1 %).
TEST(Mission, DefaultScenarioCoverageAgreesWithAnIndependentRaster) {
  const scenario::Scenario s = scenario::default_scenario();
  const MissionResult r = run_mission(mission_setup(s));
  ASSERT_TRUE(r.completed) << r.outcome;
  const CoverageInput in = coverage_input(s, r);
  const double ours = report::covered_share(in.area, in.circles, in.polygons, in.tracks, s.sensors.swath_width, 1.0);
  const double reference = test::sampled_covered_share(in.area, in.circles, in.polygons, in.tracks, s.sensors.swath_width, 0.7);
  std::printf("covered: %.4f (1 m cells), reference %.4f (0.7 m lattice)\n", ours, reference);
  EXPECT_NEAR(ours, reference, 0.004);
  EXPECT_GT(reference, 0.9);
  EXPECT_LT(reference, 0.999);  // the corners of the U-turns stay uncovered
}

// The feedback terms of every law are saturated at F_s and G_s (paper eq. 4):
// over the whole default mission, every command less its model-based
// feedforward stays within the saturation levels. The feedforward
// F_c = d_u(u, v) of every law and G_c = d_r(u, v, r) of the keeping and
// gathering laws are read back from the recorded state; path following's
// G_c also holds an estimate of m_r (beta'' - psi_F''), not recorded, so its
// torque is left out. W and S command no thrust at all.
TEST(Mission, DefaultScenarioFeedbackStaysWithinTheSaturationLevels) {
  const scenario::Scenario s = scenario::default_scenario();
  const MissionSetup setup = mission_setup(s);
  const MissionResult r = run_mission(setup);
  ASSERT_TRUE(r.completed) << r.outcome;
  const double F_s = setup.gains.saturation.force, G_s = setup.gains.saturation.torque;
  double worst_force = 0, worst_torque = 0;
  std::size_t forces = 0, torques = 0, at_force_limit = 0, at_torque_limit = 0, over_force = 0, over_torque = 0;
  std::string first_force, first_torque;
  const auto where = [&](const VehicleSample& smp, const std::string& mode, const char* what, double v) {
    return fmt::format("{} in {} at {:.1f} s: {} {:.1f}", r.names[smp.vehicle], mode, smp.period * r.h, what, v);
  };
  for (const auto& smp : r.samples) {
    const std::string& mode = r.mode_of_state[smp.vehicle][smp.sup_state];
    if (mode == "W" || mode == "S") continue;
    const vehicle::Params& p = setup.fleet[smp.vehicle].params;
    const double force = std::abs(smp.u.F - vehicle::d_u(p, smp.x.u, smp.x.v));
    worst_force = std::max(worst_force, force);
    at_force_limit += force > F_s - 1e-6;
    ++forces;
    if (force > F_s + 1e-9) {
      ++over_force;
      if (first_force.empty()) first_force = where(smp, mode, "|F - F_c|", force);
    }
    const bool follower_law = smp.vehicle > 0 && (mode == "KLF" || mode == "KRF" || mode == "G");
    if (!follower_law) continue;
    const double torque = std::abs(smp.u.G - vehicle::d_r(p, smp.x.u, smp.x.v, smp.x.r));
    worst_torque = std::max(worst_torque, torque);
    at_torque_limit += torque > G_s - 1e-6;
    ++torques;
    if (torque > G_s + 1e-9) {
      ++over_torque;
      if (first_torque.empty()) first_torque = where(smp, mode, "|G - G_c|", torque);
    }
  }
  std::printf("feedback: |F - F_c| <= %.1f N over %zu samples (%zu at F_s), |G - G_c| <= %.1f N m over %zu (%zu at G_s)\n",
              worst_force, forces, at_force_limit, worst_torque, torques, at_torque_limit);
  EXPECT_EQ(over_force, 0u) << "first: " << first_force;
  EXPECT_EQ(over_torque, 0u) << "first: " << first_torque;
  // The limits are reached: the saturation is in play, not vacuous.
  EXPECT_GT(at_force_limit, 0u);
  EXPECT_GT(at_torque_limit, 0u);
  EXPECT_GT(torques, 10000u);
}

// A copy of `a` without its transition from --event--> to.
des::Automaton without_transition(const des::Automaton& a, const std::string& from, const std::string& event,
                                  const std::string& to) {
  des::AutomatonBuilder b(a.name(), a.source());
  for (des::EventId e = 0; e < a.num_events(); ++e) b.add_event(a.events().name(e), a.events().controllable(e), 0);
  for (des::StateId x = 0; x < a.num_states(); ++x) {
    b.add_state(a.state_name(x), 0);
    if (a.marked(x)) b.set_marked(x);
  }
  b.set_initial(a.initial(), 0);
  int dropped = 0;
  for (const des::Transition& t : a.transitions()) {
    if (a.state_name(t.source) == from && a.events().name(t.event) == event && a.state_name(t.target) == to) {
      ++dropped;
      continue;
    }
    b.add_transition(t.source, t.event, t.target, 0);
  }
  EXPECT_EQ(dropped, 1) << from << " " << event << " " << to;
  return b.build();
}

// The leader plant without PFR --BR--> G: a border reached in the right
// formation is not a move of this plant, so the supervisor refuses the BR
// the executive fires at the end of every lane flown in PFR. The leader
// alone (no followers to wait for): MFL, lane 1, BR, MFR, and from lane 2 on
// it stays in PFR and flies the remaining lanes. Each refusal is logged and
// counted: lanes - 2 of them.
TEST(Mission, AnEventTheSupervisorRefusesIsLoggedAndCountedAsAViolation) {
  MissionSetup s = small_mission();
  s.obstacles.clear();
  s.fleet.resize(1);
  s.leader_plant = without_transition(s.leader_plant, "PFR", "BR", "G");
  const std::size_t lanes = guidance::plan_lawnmower(s.survey).lanes.size();
  ASSERT_GE(lanes, 3u);
  const MissionResult r = run_mission(s);
  EXPECT_TRUE(r.completed) << r.outcome;
  std::vector<std::string> refused;
  for (const auto& e : r.events) {
    if (e.note.rfind("REFUSED", 0) != 0) continue;
    EXPECT_EQ(e.event, "BR");
    EXPECT_EQ(e.before, e.after);  // the supervisor did not move
    refused.push_back(e.note);
  }
  ASSERT_EQ(refused.size(), lanes - 2);
  EXPECT_EQ(r.violations, static_cast<int>(lanes - 2));
  for (std::size_t k = 0; k < refused.size(); ++k) {
    EXPECT_EQ(refused[k], "REFUSED (not possible in the plant state): end of lane " + std::to_string(k + 2));
  }
  // The refused events are not in the leader's string: MFL BR MFR.
  EXPECT_EQ(r.leader_string, (std::vector<std::string>{"MFL", "BR", "MFR"}));
  EXPECT_TRUE(r.leader_string_in_spec);
}

// The leader-string check (sim/string_in_language.h) both ways, on the
// leader's specification: inside L(H), leaving it, events outside H's
// alphabet self-looped.
TEST(LeaderString, InAndOutOfTheLeaderSpecification) {
  const des::Automaton H = des::read_automaton(src("models/des/leader_spec.yaml"));
  using W = std::vector<std::string>;
  EXPECT_TRUE(string_in_language(H, W{}));
  EXPECT_TRUE(string_in_language(H, W{"MFL", "BR", "MFR", "OD", "ROA", "FSD", "MFR", "BR"}));
  EXPECT_TRUE(string_in_language(H, W{"MFL", "OD", "LOA", "FSD", "MFL"}));
  EXPECT_FALSE(string_in_language(H, W{"MFR"}));               // the mission starts in the left formation
  EXPECT_FALSE(string_in_language(H, W{"MFL", "BR", "MFL"}));  // after the border: right
  EXPECT_FALSE(string_in_language(H, W{"MFL", "OD", "ROA", "FSD", "MFL"}));  // bypassed right: MR, not MFL
  EXPECT_FALSE(string_in_language(H, W{"MFL", "BR", "MFR", "MFR"}));         // the first step that leaves decides
  EXPECT_FALSE(string_in_language(H, W{"MFL", "wait", "BR"}));  // wait is H's, and H allows it nowhere
  // An event H does not declare leaves it where it is.
  des::AutomatonBuilder b("small", "");
  const des::EventId a = b.add_event("a", true, 0);
  b.add_event("b", true, 0);
  b.add_state("x", 0);
  b.add_state("y", 0);
  b.set_initial(0, 0);
  b.add_transition(0, a, 1, 0);
  const des::Automaton small = b.build();
  EXPECT_TRUE(string_in_language(small, W{"zz", "a", "zz"}));
  EXPECT_FALSE(string_in_language(small, W{"zz", "a", "a"}));
  EXPECT_FALSE(string_in_language(small, W{"b", "zz"}));
}

// The default mission's leader string is in L(H), and the flag the result
// carries is the check on it; against a stricter H (the leader spec without
// its right-formation border) the same string is not.
TEST(LeaderString, DefaultMissionStringAgainstItsSpecificationAndAStricterOne) {
  const MissionSetup setup = mission_setup(scenario::default_scenario());
  const MissionResult r = run_mission(setup);
  ASSERT_GT(r.leader_string.size(), 10u);
  EXPECT_TRUE(r.leader_string_in_spec);
  EXPECT_TRUE(string_in_language(setup.leader_spec, r.leader_string));
  EXPECT_FALSE(string_in_language(without_transition(setup.leader_spec, "PFR", "BR", "G1"), r.leader_string));
}

}  // namespace
}  // namespace shoal::sim
