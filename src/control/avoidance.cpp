#include "control/avoidance.h"

#include <algorithm>
#include <cmath>

#include "control/saturation.h"

namespace shoal::control {

CourseLine settled_course(const vehicle::Integrator& model, const vehicle::State& x0, double torque_share, double h) {
  const vehicle::Params& p = model.params();
  const double sign = x0.r > 0 ? 1.0 : -1.0;
  vehicle::State x = x0;
  // Bounded: no turn rate these vehicles reach takes 20 s to arrest.
  for (int k = 0; k < 100 && x.r * sign > 0; ++k) {
    vehicle::Input in;
    in.F = vehicle::d_u(p, x.u, x.v);
    in.G = vehicle::d_r(p, x.u, x.v, x.r) - sign * torque_share;
    x = model.advance(x, in, h);
  }
  // Side-slip as the path-following errors take it (0 astern or at rest).
  const double course = x.psi + side_slip(x.u, x.v);
  const guidance::Vec2 dir(std::cos(course), std::sin(course)), end(x.x, x.y);
  return {end - dir * std::max(0.0, (end - guidance::Vec2(x0.x, x0.y)).dot(dir)), dir};
}

FormationAvoider::FormationAvoider(const vehicle::Params& follower, const Gains& gains, const guidance::Path* detour,
                                   double s0, double slot_distance)
    : law_(follower, gains, detour, s0),
      k6_(gains.path_following.k6),
      ds_limit_(gains.path_following.ds_limit),
      pace_gain_(gains.path_following.pace_gain),
      g_(gains.gathering),
      s_star_(slot_distance),
      max_speed_(follower.max_speed) {
  law_.set_forward_only(true);
}

Command FormationAvoider::update(const vehicle::State& leader, const vehicle::State& follower, double leader_speed,
                                 const PathErrors& error) {
  // Offsets and speeds are taken along the follower's lane (the detour
  // leaves it and rejoins it with its heading): the formation is laid along
  // the lane, and the leader may be on a detour of its own.
  const double lane = law_.path()->heading(0.0);
  const double c = std::cos(lane), sn = std::sin(lane);
  const double ax = leader.x - follower.x, ay = leader.y - follower.y;
  const double along = ax * c + ay * sn, lateral = std::abs(-ax * sn + ay * c);
  const double s = std::hypot(ax, ay);
  // The distance error the surge can act on. At a lateral offset L > s*
  // the distance cannot be below L whatever the speed along the detour, and
  // ahead of the leader going faster only makes it larger: with the raw
  // s - s*, a follower taken out to the side by its detour ran up to
  // 2.4 m/s and ended ahead of its leader. So behind the leader the error
  // is measured from max(s*, L), and ahead of it only a too small distance
  // counts (slow down, never hurry). Both agree abeam, and equal the
  // paper's s - s* behind the leader within L <= s*.
  const double ds = along >= 0 ? s - std::max(s_star_, lateral) : std::min(0.0, s - s_star_);
  // The target is paced to keep up with the leader's progress along the
  // lane: on a leg at angle phi to the lane the detour is 1/cos(phi) longer
  // (phi bounded at 60 degrees; the extra speed is bounded anyway).
  const double leader_course = leader.psi + side_slip(leader.u, leader.v);
  const double progress = leader_speed * std::cos(leader_course - lane);
  const double cos_phi = std::cos(law_.path()->heading(law_.target_s()) - lane);
  const double pace = std::max(0.0, progress) / std::max(cos_phi, 0.5);
  law_.set_nominal_speed(std::min(
      std::clamp(pace + pace_gain_ * ds, 0.5 * leader_speed, leader_speed + g_.max_extra_speed), max_speed_));
  return law_.update(follower, error, k6_ * sat(ds, ds_limit_));
}

}  // namespace shoal::control
