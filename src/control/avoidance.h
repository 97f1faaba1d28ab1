#pragma once
// Obstacle avoidance in formation: a follower on its own detour keeps only
// its distance to the leader. It follows the detour under eq. (4) with the k6
// distance term in the surge feedback, F_s = sat(k1 s1 + k2 du + k6 ds), and
// its virtual target keeps up with the leader's progress along the lane (the
// detour is longer than the lane, so a target at the nominal speed would
// fall behind the leader by the difference) plus a share of ds. ds is the
// part of s - s* that its speed can remove (see update()); the detour is
// flown forwards only.
#include "control/formation.h"
#include "control/path_following.h"
#include "vehicle/integrator.h"

namespace shoal::control {

// The straight line a follower can hold soonest, to plan its own detour on
// and to look for obstacles along. The laws' feedforward cancels the yaw
// damping, so only the feedback share G_s slows a turn (at most G_s / m_r,
// 0.044 rad/s^2 for the stand-in vehicle): caught at 0.29 rad/s in a
// gathering turn, a follower sweeps on through about 0.9 rad. A detour laid
// along its heading of that instant cannot be tracked. The line has the
// course at which the turn, arrested with the full G_s by the model, stops,
// and starts abeam the vehicle.
struct CourseLine {
  guidance::Vec2 start, direction;
};
CourseLine settled_course(const vehicle::Integrator& model, const vehicle::State& x, double torque_share, double h);

class FormationAvoider {
 public:
  FormationAvoider(const vehicle::Params& follower, const Gains& gains, const guidance::Path* detour,
                   double s0 = 0, double slot_distance = Slot::left().distance);

  // `error`: measurement errors added to the path-following errors of the
  // follower's law (as PathFollower::update takes them).
  Command update(const vehicle::State& leader, const vehicle::State& follower, double leader_speed,
                 const PathErrors& error = {});
  // Continues a law that has been running (PathFollower::resume).
  void resume(double held_force, double last_beta_rate) { law_.resume(held_force, last_beta_rate); }
  const PathFollower& law() const { return law_; }
  bool done() const { return law_.target_at_end(); }

 private:
  PathFollower law_;
  double k6_, ds_limit_, pace_gain_;
  GatheringParams g_;
  double s_star_;
  double max_speed_;
};

}  // namespace shoal::control
