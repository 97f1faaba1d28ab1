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
  const double course = x.psi + (x.u > 0.05 ? std::atan(x.v / x.u) : 0.0);
  const guidance::Vec2 dir(std::cos(course), std::sin(course)), end(x.x, x.y);
  return {end - dir * std::max(0.0, (end - guidance::Vec2(x0.x, x0.y)).dot(dir)), dir};
}

FormationAvoider::FormationAvoider(const vehicle::Params& follower, const Gains& gains, const guidance::Path* detour,
                                   double s0, double slot_distance)
    : law_(follower, gains, detour, s0),
      k6_(gains.path_following.k6),
      ds_limit_(gains.path_following.ds_limit),
      g_(gains.gathering),
      s_star_(slot_distance) {}

Command FormationAvoider::update(const vehicle::State& leader, const vehicle::State& follower, double leader_speed) {
  const double ds = relative_pose(leader, follower).s - s_star_;
  law_.set_nominal_speed(
      std::clamp(leader_speed + g_.speed_gain * ds, 0.5 * leader_speed, leader_speed + g_.max_extra_speed));
  return law_.update(follower, {}, k6_ * sat(ds, ds_limit_));
}

}  // namespace shoal::control
