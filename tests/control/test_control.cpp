// The sampled-data laws in closed loop with the stand-in vehicle: thresholds
// from issue 3, with the default (bounded, seeded) measurement errors.
#include <cmath>

#include <gtest/gtest.h>

#include "control/formation.h"
#include "control/avoidance.h"
#include "guidance/detour.h"
#include "control/gains.h"
#include "control/gathering.h"
#include "common/key_reader.h"
#include "control/saturation.h"
#include "guidance/path.h"
#include "sim/follow.h"
#include "sim/formation.h"
#include "vehicle/params_io.h"

namespace shoal {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Fixture {
  vehicle::Params params = vehicle::load_params(std::string(SHOAL_SOURCE_DIR) + "/models/vehicles/paper_auv.yaml");
  control::Gains gains = control::load_gains(std::string(SHOAL_SOURCE_DIR) + "/models/gains/hand_tuned.yaml");
  vehicle::Integrator integrator{params};
};

guidance::Path straight(double length) {
  return guidance::Path::through({guidance::Vec2(0, 0), guidance::Vec2(length / 2, 0), guidance::Vec2(length, 0)});
}

guidance::Path circle(double radius, int laps, bool clockwise = false) {
  std::vector<guidance::Vec2> pts;
  for (int i = 0; i <= laps * 36; ++i) {
    const double a = (clockwise ? -1 : 1) * i * 10.0 * kDeg;  // from (R, 0), heading north or south
    pts.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  return guidance::Path::through(pts);
}

TEST(PathFollowing, StraightLaneAfterTheTransient) {
  Fixture f;
  const auto path = straight(1000);
  vehicle::State x0;
  x0.y = 3.0;   // 3 m off the lane
  x0.psi = 0.2;
  x0.u = 1.2;
  const sim::FollowResult r = sim::run_follow(f.integrator, f.gains, path, x0, {});
  ASSERT_GT(r.y1.n, 900u);
  EXPECT_LT(r.y1.max_abs, 0.3);
  EXPECT_LT(r.psi.max_abs, 2 * kDeg);
  EXPECT_LT(r.du.max_abs, 0.05);
  std::printf("straight lane: max |y1| %.3f m, |psi| %.3f deg, |du| %.4f m/s, |s1| %.3f m, saturated %.1f %%\n",
              r.y1.max_abs, r.psi.max_abs / kDeg, r.du.max_abs, r.s1.max_abs, 100 * r.saturation_share());
}

TEST(PathFollowing, CircleOfRadius20AfterTheTransient) {
  Fixture f;
  for (bool clockwise : {false, true}) {
    const auto path = circle(20, 5, clockwise);
    vehicle::State x0;
    x0.x = 20;
    x0.psi = clockwise ? -M_PI / 2 : M_PI / 2;
    x0.u = 1.5;
    sim::FollowOptions o;
    o.duration = 400;
    const sim::FollowResult r = sim::run_follow(f.integrator, f.gains, path, x0, o);
    ASSERT_GT(r.y1.n, 1000u);
    EXPECT_LT(r.y1.max_abs, 0.3);
    EXPECT_LT(r.psi.max_abs, 2 * kDeg);
    EXPECT_LT(r.du.max_abs, 0.05);
    std::printf("circle r=20 %s: max |y1| %.3f m, |psi| %.3f deg, |du| %.4f m/s, saturated %.1f %%\n",
                clockwise ? "clockwise" : "counter-clockwise", r.y1.max_abs, r.psi.max_abs / kDeg, r.du.max_abs,
                100 * r.saturation_share());
  }
}

TEST(PathFollowing, WithoutFeedbackTheVehicleDrifts) {
  // The same start with the feedback gains zeroed ends far off the lane: the
  // thresholds above are met because of the feedback, not in spite of it.
  Fixture f;
  f.gains.path_following = {};
  const auto path = straight(1000);
  vehicle::State x0;
  x0.y = 3.0;
  x0.psi = 0.2;
  x0.u = 1.2;
  const sim::FollowResult r = sim::run_follow(f.integrator, f.gains, path, x0, {});
  EXPECT_GT(r.y1.max_abs, 5.0);
}

TEST(PathFollowing, SameSeedSameRunOtherSeedOtherRun) {
  Fixture f;
  const auto path = straight(600);
  vehicle::State x0;
  x0.u = 1.5;
  sim::FollowOptions o;
  o.duration = 60;
  const auto a = sim::run_follow(f.integrator, f.gains, path, x0, o);
  const auto b = sim::run_follow(f.integrator, f.gains, path, x0, o);
  o.seed = 2;
  const auto c = sim::run_follow(f.integrator, f.gains, path, x0, o);
  EXPECT_EQ(a.final_state.x, b.final_state.x);
  EXPECT_EQ(a.final_state.y, b.final_state.y);
  EXPECT_NE(a.final_state.y, c.final_state.y);
}

TEST(Formation, SameSeedSameRun) {
  Fixture f;
  const auto path = straight(600);
  vehicle::State x0;
  x0.u = 1.5;
  sim::FormationOptions o;
  o.duration = 100;
  o.record = true;
  const auto a = sim::run_formation(f.integrator, f.gains, path, x0, o);
  const auto b = sim::run_formation(f.integrator, f.gains, path, x0, o);
  o.seed = 2;
  const auto c = sim::run_formation(f.integrator, f.gains, path, x0, o);
  EXPECT_EQ(a.tracks[2].back().x, b.tracks[2].back().x);
  EXPECT_EQ(a.tracks[2].back().y, b.tracks[2].back().y);
  EXPECT_NE(a.tracks[2].back().y, c.tracks[2].back().y);
}

TEST(Formation, RelativePoseDecodesTheSlots) {
  vehicle::State leader;
  leader.u = 1.5;
  for (double heading : {0.0, 0.7, M_PI / 2, 2.5, M_PI, -2.0}) {
    leader.psi = heading;
    for (const control::Slot slot : {control::Slot::left(), control::Slot::right()}) {
      const guidance::Vec2 p = control::slot_point(leader, slot);
      vehicle::State f = leader;
      f.x = p.x();
      f.y = p.y();
      const control::RelativePose rp = control::relative_pose(leader, f);
      EXPECT_NEAR(rp.s, 11.66, 1e-9);
      EXPECT_NEAR(rp.theta, slot.bearing, 1e-9) << "heading " << heading;
    }
  }
  // Left is the leader's port side: heading east, the left slot is at y = +10, 6 m behind.
  leader.psi = 0;
  const guidance::Vec2 left = control::slot_point(leader, control::Slot::left());
  EXPECT_NEAR(left.x(), -6.0, 0.01);
  EXPECT_NEAR(left.y(), 10.0, 0.01);
}

TEST(Formation, FollowerInItsSlotKeepsIt) {
  Fixture f;
  const auto path = straight(1200);
  vehicle::State x0;
  x0.u = 1.5;
  for (bool right : {false, true}) {
    sim::FormationOptions o;
    o.followers = 1;
    o.right = right;
    const sim::FormationResult r = sim::run_formation(f.integrator, f.gains, path, x0, o);
    const auto& fr = r.followers[0];
    ASSERT_GT(fr.ds.n, 900u);
    EXPECT_LT(fr.ds.max_abs, 0.5);
    EXPECT_LT(fr.dtheta.max_abs, 0.05);
    std::printf("%s slot: max |s - s*| %.3f m, max |theta - theta*| %.4f rad, RMS %.3f / %.4f, saturated %.1f %%\n",
                right ? "right" : "left", fr.ds.max_abs, fr.dtheta.max_abs, fr.ds.rms(), fr.dtheta.rms(),
                100 * r.saturation_share());
  }
}

TEST(Formation, ChainOfThreeKeepsItsShape) {
  // AUV2 follows AUV1, which itself keeps a slot: errors add up along the
  // chain, so the bound here is issue 4's RMS bound, not the single-slot max.
  Fixture f;
  const auto path = straight(1200);
  vehicle::State x0;
  x0.u = 1.5;
  sim::FormationOptions o;
  o.followers = 2;
  const sim::FormationResult r = sim::run_formation(f.integrator, f.gains, path, x0, o);
  for (std::size_t i = 0; i < r.followers.size(); ++i) {
    const auto& fr = r.followers[i];
    ASSERT_GT(fr.ds.n, 900u);
    EXPECT_LT(fr.ds.rms(), 1.0);
    EXPECT_LT(fr.dtheta.rms(), 0.05);
    std::printf("chain AUV%zu: max |ds| %.3f m, |dtheta| %.4f rad, RMS %.3f / %.4f\n", i + 1, fr.ds.max_abs,
                fr.dtheta.max_abs, fr.ds.rms(), fr.dtheta.rms());
  }
  EXPECT_GT(r.min_separation, 3.0);
}

TEST(Gathering, FarFollowersReachTheirSlotWithoutCrossingTheTrack) {
  Fixture f;
  const auto path = straight(3000);
  vehicle::State x0;
  x0.x = 150;
  x0.u = 1.5;
  for (double behind : {40.0, 100.0, 150.0}) {
    sim::FormationOptions o;
    o.followers = 1;
    o.duration = 900;
    vehicle::State s;
    s.x = x0.x - behind;
    s.y = 25;  // on the left side of the lane, 25 m out
    s.u = 1.5;
    o.starts = {s};
    const sim::FormationResult r = sim::run_formation(f.integrator, f.gains, path, x0, o);
    const auto& fr = r.followers[0];
    EXPECT_GT(fr.handover_time, 0) << behind;
    EXPECT_FALSE(fr.crossed_track) << behind;
    EXPECT_GT(fr.min_distance, 3.0) << behind;
    ASSERT_GT(fr.ds.n, 100u) << behind;
    EXPECT_LT(fr.ds.max_abs, 0.5) << behind;
    EXPECT_LT(fr.dtheta.max_abs, 0.05) << behind;
    std::printf("gathering from %.0f m behind: handover at %.1f s, then max |ds| %.3f m, |dtheta| %.4f rad\n", behind,
                fr.handover_time, fr.ds.max_abs, fr.dtheta.max_abs);
  }
}

}  // namespace
}  // namespace shoal

namespace shoal {
namespace {

TEST(AvoidanceInFormation, FollowerOnItsDetourKeepsOnlyItsDistance) {
  // The leader runs its lane (y = 0); the follower, in the left slot, meets an
  // obstacle on its own line (y = +10), bypasses it on the left on a detour
  // under eq. (4) with the k6 distance term, then goes back to keeping.
  Fixture f;
  const auto lane = straight(2000);
  const auto follower_lane =
      guidance::Path::through({guidance::Vec2(0, 10), guidance::Vec2(1000, 10), guidance::Vec2(2000, 10)});
  const guidance::Circle rock{guidance::Vec2(300, 10), 6.0};
  vehicle::State leader;
  leader.x = 200;
  leader.u = 1.5;
  vehicle::State follower = leader;
  const guidance::Vec2 slot = control::slot_point(leader, control::Slot::left());
  follower.x = slot.x();
  follower.y = slot.y();
  guidance::DetourSpec spec;
  spec.obstacle = rock;
  spec.side = guidance::Side::Left;
  spec.clearance = 5;
  const double s_from = follower_lane.project(guidance::Vec2(follower.x, follower.y), 0, 2000).s;
  const guidance::Detour detour = guidance::plan_detour(follower_lane, s_from, spec);

  control::PathFollower lead_law(f.params, f.gains, &lane, leader.x);
  control::FormationAvoider avoid(f.params, f.gains, &detour.path, 0.0);
  const double h = f.gains.h;
  double min_clearance = 1e9, max_excess = -1e9, max_lateral = 0;
  bool done = false;
  for (int k = 0; k < 2000 && !done; ++k) {
    const control::Command lc = lead_law.update(leader, {});
    const control::RelativePose rp = control::relative_pose(leader, follower);
    // Abeam at lateral offset L the distance cannot be below L: the law can
    // only be asked to keep s - s* down to what the detour's geometry allows.
    const double lateral = std::abs(follower.y - leader.y);
    max_lateral = std::max(max_lateral, lateral);
    max_excess = std::max(max_excess, std::abs(rp.s - 11.66) - std::max(0.0, lateral - 11.66));
    const control::Command fc = avoid.update(leader, follower, 1.5);
    leader = f.integrator.advance(leader, lc.input, h);
    follower = f.integrator.advance(follower, fc.input, h);
    min_clearance = std::min(min_clearance, guidance::obstacle_distance(rock, guidance::Vec2(follower.x, follower.y)));
    done = avoid.done();
  }
  EXPECT_TRUE(done);
  EXPECT_GT(min_clearance, 4.0);  // 5 m planned clearance, less the tracking error
  // |s - s*| beyond the geometric minimum: 1.53 m measured with the
  // hand-tuned gains (the follower must first move up abeam of the leader).
  EXPECT_LT(max_excess, 2.5);
  EXPECT_GT(max_lateral, 20.0);  // the detour really took it out to the side
  std::printf("detour in formation: min clearance %.2f m (planned %.1f), max lateral offset %.1f m, "
              "max |s - s*| beyond the geometric minimum %.2f m\n",
              min_clearance, spec.clearance, max_lateral, max_excess);
}

}  // namespace
}  // namespace shoal

namespace shoal {
namespace {

// Minimum clearance of a follower starting at x on the detour around `rock`
// planned on the straight lane from `start` along `dir` (planned 6 m clear,
// as the mission plans: 5 m plus the tracking allowance), its leader 110 m
// ahead so that the k6 term pushes it; +inf when no detour is needed.
double own_detour_clearance(const Fixture& f, vehicle::State x, const guidance::Vec2& start,
                            const guidance::Vec2& dir, const guidance::Circle& rock) {
  const auto lane = guidance::Path::through({start, start + dir * 150.0, start + dir * 300.0});
  guidance::DetourSpec spec;
  spec.obstacle = rock;
  spec.side = lane.frame_at(rock.center, 0).y1 > 0 ? guidance::Side::Right : guidance::Side::Left;
  spec.clearance = 6;
  guidance::Detour detour;
  try {
    detour = guidance::plan_detour(lane, 0, spec);
  } catch (const guidance::PlanningError& e) {
    if (e.kind() == guidance::PlanningError::Kind::NotNeeded) return INFINITY;
    throw;
  }
  vehicle::State leader;
  leader.x = start.x() + 110 * dir.x();
  leader.y = start.y() + 110 * dir.y();
  leader.psi = std::atan2(dir.y(), dir.x());
  leader.u = 1.5;
  control::FormationAvoider avoid(f.params, f.gains, &detour.path, 0.0);
  double min_clearance = INFINITY;
  for (int k = 0; k < 1000 && !avoid.done(); ++k) {
    const control::Command c = avoid.update(leader, x, 1.5);
    x = f.integrator.advance(x, c.input, f.gains.h);
    leader.x += 1.5 * f.gains.h * dir.x();
    leader.y += 1.5 * f.gains.h * dir.y();
    min_clearance = std::min(min_clearance, guidance::obstacle_distance(rock, guidance::Vec2(x.x, x.y)));
  }
  EXPECT_TRUE(avoid.done());
  return min_clearance;
}

TEST(AvoidanceInFormation, OwnDetourOutOfATurnIsLaidOnTheCourseItCanHold) {
  // The state of the small-area mission's third AUV when it met the obstacle
  // in a gathering turn: 2.36 m/s, 0.286 rad/s, side-slip -0.21 rad.
  Fixture f;
  vehicle::State x;
  x.psi = 0.806;
  x.u = 2.36;
  x.v = -0.49;
  x.r = 0.286;
  const control::CourseLine line = control::settled_course(f.integrator, x, f.gains.saturation.torque, f.gains.h);
  EXPECT_NEAR(line.direction.norm(), 1.0, 1e-12);
  EXPECT_NEAR(line.direction.dot(line.start), 0.0, 1e-9);  // abeam the vehicle
  const guidance::Vec2 n(-line.direction.y(), line.direction.x());
  const guidance::Vec2 heading(std::cos(x.psi), std::sin(x.psi)), heading_n(-heading.y(), heading.x());
  double worst = INFINITY, worst_on_heading = INFINITY;
  for (double ahead : {30.0, 45.0, 60.0}) {
    for (double off : {-4.0, 0.0, 4.0}) {
      const double c = own_detour_clearance(f, x, line.start, line.direction,
                                            guidance::Circle{line.start + line.direction * ahead + n * off, 6.0});
      ASSERT_TRUE(std::isfinite(c));  // every one of these rocks needs a detour
      worst = std::min(worst, c);
      // The same rocks placed on the line of the heading, and the detour
      // laid along it (how it was planned before): not asserted, printed.
      worst_on_heading = std::min(worst_on_heading, own_detour_clearance(f, x, guidance::Vec2(0, 0), heading,
                                                                         guidance::Circle{heading * ahead + heading_n * off, 6.0}));
    }
  }
  EXPECT_GT(worst, 5.0);  // the configured clearance: tracking within the 1 m allowance
  std::printf("own detour out of a turn: settled course %.2f rad (heading %.2f), min clearance %.2f m; "
              "laid along the heading instead: %.2f m\n",
              std::atan2(line.direction.y(), line.direction.x()), x.psi, worst, worst_on_heading);

  // Running straight, the line is its course through its own position.
  vehicle::State straight_run;
  straight_run.x = 3;
  straight_run.y = -2;
  straight_run.psi = 0.4;
  straight_run.u = 1.5;
  const control::CourseLine s = control::settled_course(f.integrator, straight_run, f.gains.saturation.torque, f.gains.h);
  EXPECT_NEAR(s.start.x(), 3, 1e-12);
  EXPECT_NEAR(s.start.y(), -2, 1e-12);
  EXPECT_NEAR(std::atan2(s.direction.y(), s.direction.x()), 0.4, 1e-12);
}

TEST(Gathering, FromTheWrongSideItCrossesOnlyWellBehindTheLeader) {
  // Slot on the left (y > 0), follower starts on the right, just 8 m behind
  // the leader: it must drop back first and cross the leader's track at least
  // 2 s* behind it, never close to or ahead of it.
  Fixture f;
  const auto path = straight(3000);
  vehicle::State x0;
  x0.x = 150;
  x0.u = 1.5;
  sim::FormationOptions o;
  o.followers = 1;
  o.duration = 900;
  o.record = true;
  vehicle::State s;
  s.x = x0.x - 8;
  s.y = -20;
  s.u = 1.5;
  o.starts = {s};
  const sim::FormationResult r = sim::run_formation(f.integrator, f.gains, path, x0, o);
  double behind_at_crossing = -1;
  for (std::size_t k = 1; k < r.tracks[1].size(); ++k) {
    if (r.tracks[1][k - 1].y < 0 && r.tracks[1][k].y >= 0) {
      behind_at_crossing = r.tracks[0][k].x - r.tracks[1][k].x;
      break;
    }
  }
  EXPECT_GT(behind_at_crossing, 2 * 11.66 - 1.0);
  EXPECT_GT(r.followers[0].handover_time, 0);
  EXPECT_GT(r.followers[0].min_distance, 3.0);
  ASSERT_GT(r.followers[0].ds.n, 100u);
  EXPECT_LT(r.followers[0].ds.max_abs, 0.5);
  std::printf("wrong-side start 8 m behind: crossed %.1f m behind the leader, handover at %.1f s, min distance %.1f m\n",
              behind_at_crossing, r.followers[0].handover_time, r.followers[0].min_distance);
}

}  // namespace
}  // namespace shoal

namespace shoal {
namespace {

TEST(PathFollowing, LargeInitialErrorsConvergeWithBoundedSpeed) {
  // 60 m off the lane, or heading 137 degrees away from it: the nested
  // saturations bound the speed asked for, and the vehicle still converges.
  Fixture f;
  const auto path = straight(3000);
  for (const vehicle::State x0 : {vehicle::State{0, 60, 0, 1.5, 0, 0}, vehicle::State{0, 0, 2.4, 1.5, 0, 0}}) {
    sim::FollowOptions o;
    o.duration = 400;
    o.transient = 200;
    o.record = true;
    const sim::FollowResult r = sim::run_follow(f.integrator, f.gains, path, x0, o);
    double max_u = 0;
    for (const auto& s : r.samples) max_u = std::max(max_u, s.x.u);
    EXPECT_LT(max_u, 1.5 + 1.0) << x0.y << " " << x0.psi;
    EXPECT_LT(r.y1.max_abs, 0.3);
    EXPECT_LT(r.psi.max_abs, 2 * kDeg);
    std::printf("from y=%.0f psi=%.1f: max u %.2f m/s, then max |y1| %.3f m\n", x0.y, x0.psi, max_u, r.y1.max_abs);
  }
}

TEST(PathFollowing, StopsAtTheEndOfThePath) {
  Fixture f;
  const auto path = straight(100);
  vehicle::State x0;
  x0.u = 1.5;
  sim::FollowOptions o;
  o.duration = 300;
  const sim::FollowResult r = sim::run_follow(f.integrator, f.gains, path, x0, o);
  EXPECT_TRUE(r.reached_end);
  // It stops near the end point (without speed it also loses steerage, so
  // a metre or two of lateral offset remains) instead of running on at u_d.
  EXPECT_LT(std::hypot(r.final_state.x - 100.0, r.final_state.y), 3.0);
  EXPECT_LT(std::abs(r.final_state.u), 0.1);
}

TEST(Gathering, NeverHandsOverAtTheMirrorOfTheSlot) {
  // theta is defined modulo pi: 6 m AHEAD and 10 m on the wrong side has the
  // same (s, theta) as the slot. A follower starting ahead on the wrong side
  // must not take that for its slot; it drops back and joins the real one.
  Fixture f;
  const auto path = straight(3000);
  vehicle::State x0;
  x0.x = 150;
  x0.u = 1.5;
  for (double ahead : {6.0, 30.0}) {
    sim::FormationOptions o;
    o.followers = 1;
    o.duration = 900;
    o.record = true;
    vehicle::State s;
    s.x = x0.x + ahead;
    s.y = -10;
    s.u = 1.5;
    o.starts = {s};
    const sim::FormationResult r = sim::run_formation(f.integrator, f.gains, path, x0, o);
    const auto& fr = r.followers[0];
    EXPECT_GT(fr.handover_time, 0) << ahead;
    EXPECT_EQ(fr.regathers, 0) << ahead;
    ASSERT_GT(fr.ds.n, 100u) << ahead;
    EXPECT_LT(fr.ds.max_abs, 0.5) << ahead;
    const auto& l = r.tracks[0].back();
    const auto& fe = r.tracks[1].back();
    EXPECT_LT(fe.x, l.x) << ahead;  // ends behind the leader ...
    EXPECT_GT(fe.y, 0) << ahead;    // ... on the slot's (left) side
    std::printf("start %.0f m ahead on the wrong side: handover at %.1f s, min distance %.1f m\n", ahead,
                fr.handover_time, fr.min_distance);
  }
}

}  // namespace
}  // namespace shoal

namespace shoal {
namespace {

// A leader moving straight along +x at a constant speed (a kinematic point:
// the gatherer only reads its pose and speed).
struct StraightLeader {
  vehicle::State x;
  void advance(double h) { x.x += x.u * h; }
};

TEST(Gathering, FromTheWrongSideBehindASlowLeaderItCrossesAndHandsOver) {
  // The small-area mission's AUV2: its leader's ideal pose creeping at
  // 0.45 m/s, itself 7 m on the wrong side. The wrong-side rule switched the
  // aim and the speed target at the same distance, 2 s* behind: it sped up,
  // got ahead of that distance, dropped back, period after period (surge
  // force +-F_s), and never crossed (over 1000 s in the mission).
  Fixture f;
  StraightLeader leader;
  leader.x.x = 100;
  leader.x.u = 0.45;
  vehicle::State x;
  x.x = 80;
  x.y = -7;
  x.u = 0.45;
  control::Gatherer gatherer(f.params, f.gains, control::Slot::left());
  double ready_at = -1, behind_at_crossing = -1, last_force = 0;
  int reversals = 0;
  for (int k = 0; k < 2500 && ready_at < 0; ++k) {
    const control::Command c = gatherer.update(leader.x, x, leader.x.u);
    if (c.feedback_force * last_force < 0 && std::abs(c.feedback_force - last_force) > f.gains.saturation.force) {
      ++reversals;
    }
    last_force = c.feedback_force;
    if (gatherer.ready()) ready_at = k * f.gains.h;
    const double y_before = x.y;
    x = f.integrator.advance(x, c.input, f.gains.h);
    leader.advance(f.gains.h);
    if (y_before < 0 && x.y >= 0 && behind_at_crossing < 0) behind_at_crossing = leader.x.x - x.x;
  }
  EXPECT_GT(ready_at, 0);
  EXPECT_GT(behind_at_crossing, 2 * 11.66 - 1.0);  // crossed well behind the leader
  EXPECT_LT(reversals, 5);
  std::printf("wrong side behind a leader at 0.45 m/s: crossed %.1f m behind it, handover at %.1f s, %d surge reversals\n",
              behind_at_crossing, ready_at, reversals);
}

TEST(Gathering, ComesToRestAtASlotAtRest) {
  // The group leader waits at the end of its lane in G (it may not leave the
  // lane there): its followers must reach their slots and stay. They kept
  // 0.2 m/s at least, and a slot at rest cannot be let past: they ran on
  // past it, or orbited it, and never handed over.
  Fixture f;
  vehicle::State leader;
  leader.x = 100;
  for (const guidance::Vec2& start : {guidance::Vec2(-40, 5), guidance::Vec2(-40, -15), guidance::Vec2(-8, 20),
                                     guidance::Vec2(-8, -15), guidance::Vec2(15, 20), guidance::Vec2(15, -15)}) {
    vehicle::State x;
    x.x = leader.x + start.x();
    x.y = start.y();
    x.u = 1.0;
    control::Gatherer gatherer(f.params, f.gains, control::Slot::left());
    double ready_at = -1, min_distance = INFINITY;
    for (int k = 0; k < 2500; ++k) {
      const control::Command c = gatherer.update(leader, x, 0.0);
      if (gatherer.ready() && ready_at < 0) ready_at = k * f.gains.h;
      x = f.integrator.advance(x, c.input, f.gains.h);
      min_distance = std::min(min_distance, std::hypot(x.x - leader.x, x.y - leader.y));
    }
    EXPECT_GT(ready_at, 0) << start.transpose();
    EXPECT_TRUE(gatherer.ready()) << start.transpose();  // still there at the end, at rest
    EXPECT_LT(std::abs(x.u), 0.05) << start.transpose();
    EXPECT_GT(min_distance, 5.0) << start.transpose();
    std::printf("slot at rest, start (%+.0f, %+.0f): handover at %.1f s, min distance to the leader %.1f m\n",
                start.x(), start.y(), ready_at, min_distance);
  }
}

TEST(PathFollowing, SlowingThroughRestWithSwayMakesNoTorqueSpike) {
  // The side-slip was switched to 0 at u = 0.05 m/s: beta and the model's
  // beta' jumped there, and the beta'' estimate (their difference over h)
  // with them. A follower slowing through that speed with sway got
  // G = 7715 N m in one period. Faded smoothly, the feedforward stays
  // within the range it has at cruise (243 N m at most in the default
  // mission).
  Fixture f;
  const auto path = straight(20);
  double worst_step = 0, worst_feedforward = 0;
  for (double v0 : {-0.2, 0.2}) {
    for (double u0 : {1.0, 1.5}) {
      for (double r0 : {-0.2, 0.0, 0.2}) {
        vehicle::State x;
        x.x = 12;
        x.y = 1;
        x.psi = 0.3;
        x.u = u0;
        x.v = v0;
        x.r = r0;
        control::PathFollower law(f.params, f.gains, &path, path.length());  // target at the end: stop
        double last_torque = NAN;
        for (int k = 0; k < 600; ++k) {
          const control::Command c = law.update(x, {});
          const double feedforward = c.input.G - vehicle::d_r(f.params, x.u, x.v, x.r) - c.feedback_torque;
          worst_feedforward = std::max(worst_feedforward, std::abs(feedforward));
          if (!std::isnan(last_torque)) worst_step = std::max(worst_step, std::abs(c.input.G - last_torque));
          last_torque = c.input.G;
          x = f.integrator.advance(x, c.input, f.gains.h);
        }
        EXPECT_LT(std::abs(x.u), 0.1);  // it did slow to rest
      }
    }
  }
  EXPECT_LT(worst_feedforward, 2 * f.gains.saturation.torque);
  EXPECT_LT(worst_step, 2 * f.gains.saturation.torque);
  std::printf("slowing to rest with sway: side-slip feedforward at most %.0f N m, torque step at most %.0f N m\n",
              worst_feedforward, worst_step);
  // Continuous where the fade starts and where it ends.
  for (double u : {control::kSlipFadeFrom, control::kSlipFadeTo}) {
    EXPECT_NEAR(control::side_slip(u - 1e-7, 0.2), control::side_slip(u + 1e-7, 0.2), 1e-5);
  }
  EXPECT_DOUBLE_EQ(control::side_slip(1.5, 0.2), std::atan(0.2 / 1.5));  // the paper's beta at cruise
  EXPECT_EQ(control::side_slip(-0.3, 0.2), 0.0);                          // astern: none
}

TEST(FormationKeeping, SpeedStaysBelowTheVehiclesTopSpeed) {
  // The feedforward cancels the drag, so a surge feedback held at +F_s (a
  // keeping law far outside its region: a follower kept formation on a
  // leader making a U-turn) accelerated without end: 16.7 m/s, F = 8133 N.
  Fixture f;
  ASSERT_GT(f.params.max_speed, 1.5);
  control::FormationKeeper keeper(f.params, f.gains, control::Slot::left());
  StraightLeader leader;
  leader.x.u = 5.0;  // runs away faster than the follower can go
  vehicle::State x;
  x.x = -20;
  x.y = 10;
  x.u = 1.5;
  double max_u = 0;
  for (int k = 0; k < 5000; ++k) {
    const control::Command c = keeper.update(x);
    for (int nu = 0; nu < f.gains.formation.mu; ++nu) {
      const double dt = f.gains.h / f.gains.formation.mu;
      x = f.integrator.advance(x, c.input, dt);
      leader.advance(dt);
      const control::RelativePose rp = control::relative_pose(leader.x, x);
      keeper.observe(rp.s, rp.theta);
    }
    max_u = std::max(max_u, x.u);
  }
  EXPECT_LT(max_u, f.params.max_speed + 0.05);
  EXPECT_GT(max_u, f.params.max_speed - 0.05);  // it did try
  // The same bound in the shared command: at the top speed no push is left.
  vehicle::State top;
  top.u = f.params.max_speed;
  EXPECT_LE(control::saturated_command(f.params, top, 1e4, 0, f.gains.saturation, f.gains.h).feedback_force, 0.0);
  std::printf("keeping on a leader at 5 m/s: max speed %.3f m/s (top speed %.1f)\n", max_u, f.params.max_speed);
}

// A follower on its own detour (around `rock` on the lane y = 10, passed on
// the left) whose leader runs along y = leader_y at the speed profile
// `speed(t)`; returns how far ahead of the leader it got, its speed range.
struct DetourRun {
  double max_ahead = -INFINITY, min_u = INFINITY, max_u = 0;
  bool done = false;
};
template <class Speed>
DetourRun detour_beside(const Fixture& f, double leader_x, double leader_y, Speed speed) {
  const auto lane = guidance::Path::through({guidance::Vec2(0, 10), guidance::Vec2(1000, 10), guidance::Vec2(2000, 10)});
  guidance::DetourSpec spec;
  spec.obstacle = guidance::Circle{guidance::Vec2(300, 12), 6.0};
  spec.side = guidance::Side::Left;
  spec.clearance = 6;
  const guidance::Detour detour = guidance::plan_detour(lane, 200, spec);
  StraightLeader leader;
  leader.x.x = leader_x;
  leader.x.y = leader_y;
  vehicle::State x;
  x.x = 200;
  x.y = 10;
  x.u = 1.5;
  control::FormationAvoider avoid(f.params, f.gains, &detour.path, 0.0);
  DetourRun r;
  for (int k = 0; k < 2000 && !avoid.done(); ++k) {
    leader.x.u = speed(k * f.gains.h);
    const control::Command c = avoid.update(leader.x, x, leader.x.u);
    x = f.integrator.advance(x, c.input, f.gains.h);
    leader.advance(f.gains.h);
    r.max_ahead = std::max(r.max_ahead, x.x - leader.x.x);
    r.min_u = std::min(r.min_u, x.u);
    r.max_u = std::max(r.max_u, x.u);
  }
  r.done = avoid.done();
  return r;
}

TEST(AvoidanceInFormation, FollowerFarAbeamOfItsLeaderDoesNotRunAhead) {
  // The leader 25 m to the side (on a detour of its own): the distance
  // cannot come below 25 m, but the raw s - s* in the speed and k6 terms
  // drove the follower to 2.5 m/s and 35 m ahead of its leader.
  Fixture f;
  const DetourRun r = detour_beside(f, 206, -15, [](double) { return 1.5; });
  EXPECT_TRUE(r.done);
  EXPECT_LT(r.max_ahead, 0.0);
  std::printf("detour 25 m abeam of the leader: at most %.1f m ahead of it, speed up to %.2f m/s\n", r.max_ahead, r.max_u);
}

TEST(AvoidanceInFormation, BehindALeaderThatStopsItNeverGoesAstern) {
  // The leader ahead on the lane brakes to rest: the follower too close on
  // its detour backed along it at 0.5 m/s, where its heading loop no longer
  // steers the motion.
  Fixture f;
  const DetourRun r = detour_beside(f, 210, 0, [](double t) { return std::max(0.0, 1.5 - 0.13 * t); });
  EXPECT_GT(r.min_u, -1e-6);
  EXPECT_LT(r.max_ahead, 0.0);
  std::printf("detour behind a leader that stops: min speed %.3f m/s\n", r.min_u);
}

}  // namespace
}  // namespace shoal

namespace shoal {
namespace {

// Gathering's speed and course loops have gains of their own: path
// following's k2, k4, k5 (certified for small errors) do not reach it, and
// its own do.
TEST(Gathering, UsesItsOwnLoopGains) {
  Fixture f;
  vehicle::State leader, follower;
  leader.x = 100, leader.u = 1.5;
  follower.x = 40, follower.y = 30, follower.psi = 0.6, follower.u = 1.2, follower.r = 0.05;
  auto command = [&](const control::Gains& g) {
    control::Gatherer gatherer(f.params, g, control::Slot::left());
    return gatherer.update(leader, follower, 1.5).input;
  };
  const vehicle::Input base = command(f.gains);
  control::Gains other_pf = f.gains;
  other_pf.path_following.k2 *= 3, other_pf.path_following.k4 *= 9, other_pf.path_following.k5 *= 3;
  EXPECT_EQ(command(other_pf).F, base.F);
  EXPECT_EQ(command(other_pf).G, base.G);
  control::Gains other_own = f.gains;
  other_own.gathering.course_feedback *= 0.01;  // (the base command is saturated)
  other_own.gathering.rate_feedback *= 0.01;
  other_own.gathering.speed_feedback *= 0.01;
  EXPECT_NE(command(other_own).G, base.G);
  EXPECT_NE(command(other_own).F, base.F);
}

// The rate feedforward: a follower flying its line of sight, turning with
// it at the command's own rate, needs no feedback torque; without the
// turn it is asked for one (k5 times the rate). Near another vehicle the
// command is no longer the line of sight and nothing is fed forward.
TEST(Gathering, FeedsTheLineOfSightsTurnRateForward) {
  Fixture f;
  const control::Gains& g = f.gains;
  const double L = g.gathering.lookahead, U = 1.5;
  vehicle::State leader;
  leader.x = 100, leader.u = U;
  const control::Slot slot = control::Slot::left();
  const guidance::Vec2 sp = control::slot_point(leader, slot);
  // 3 m beyond the slot's line (across, to the left of the leader's track),
  // on the commanded course, at the slot's speed.
  const double across = 3.0;
  vehicle::State x;
  x.x = sp.x(), x.y = sp.y() + across, x.u = U;
  x.psi = std::atan2(-across, L);
  // c' = U sin(course); the line of sight turns at -L c' / (L^2 + c^2).
  const double rate = -L * U * std::sin(x.psi) / (L * L + across * across);
  ASSERT_GT(std::abs(rate), 0.01);
  auto torque = [&](double r, const guidance::Vec2* others, int n) {
    control::Gatherer gatherer(f.params, g, slot);
    vehicle::State y = x;
    y.r = r;
    return gatherer.update(leader, y, U, others, n).feedback_torque;
  };
  EXPECT_NEAR(torque(rate, nullptr, 0), 0.0, 1e-9);
  EXPECT_NEAR(torque(0.0, nullptr, 0), -g.gathering.rate_feedback * rate, 1e-9);
  // A vehicle 5 m off: the repulsion bends the command; the rate term is k5 r alone.
  const guidance::Vec2 near(x.x - 5.0, x.y);
  const double with_rate = torque(rate, &near, 1), without = torque(0.0, &near, 1);
  EXPECT_NEAR(with_rate - without, g.gathering.rate_feedback * rate, 1e-9);
}

// They are required keys: a gains file without one is one error naming it.
TEST(Gathering, LoopGainsAreRequiredKeys) {
  const std::string file = std::string(SHOAL_SOURCE_DIR) + "/models/gains/hand_tuned.yaml";
  for (const std::string key : {"speed_feedback", "course_feedback", "rate_feedback", "keep_clear"}) {
    std::string text = read_text_file(file, "gains");
    const auto at = text.find("\n  " + key + ":");
    ASSERT_NE(at, std::string::npos) << key;
    text.erase(at, text.find('\n', at + 1) - at);
    try {
      control::parse_gains(text, "g.yaml");
      ADD_FAILURE() << "expected an error for " << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("gathering." + key), std::string::npos) << e.what();
    }
  }
}

// synth's --set: a value of the file replaced before it is read and
// checked like the file's own; a list, an unknown key or a malformed
// override is refused, naming it.
TEST(Gains, OverridesReplaceAValueOfTheFile) {
  const std::string file = std::string(SHOAL_SOURCE_DIR) + "/models/gains/hand_tuned.yaml";
  const control::Gains g = control::load_gains_with(file, {"gathering.keep_clear=8", "h=0.2"});
  EXPECT_EQ(g.gathering.keep_clear, 8.0);
  EXPECT_EQ(g.gathering.lookahead, control::load_gains(file).gathering.lookahead);
  for (const std::string bad : {"formation.a_s=1", "gathering.nope=1", "gathering.keep_clear", "=3", ".h=1",
                                "a.b.c=1", "gathering.keep_clear=x: 1", "gathering.keep_clear=-1"}) {
    try {
      control::load_gains_with(file, {bad});
      ADD_FAILURE() << "expected an error for " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad.substr(0, bad.find('='))), std::string::npos) << e.what();
      EXPECT_EQ(e.line(), 0) << e.what();
    }
  }
}

}  // namespace
}  // namespace shoal
