#include "control/formation.h"

#include <cmath>

#include "control/saturation.h"

namespace shoal::control {

namespace {
// psi_W = psi + beta with the laws' side-slip: at rest or astern the course
// is the heading (atan2(v, u) of a stopped vehicle, u = -0.00, put the slot
// ahead of its leader).
double course(const vehicle::State& x) { return x.psi + side_slip(x.u, x.v); }

}  // namespace

RelativePose relative_pose(const vehicle::State& leader, const vehicle::State& follower) {
  const double dx = follower.x - leader.x, dy = follower.y - leader.y;
  return {std::hypot(dx, dy), modulo_pi(std::atan2(dy, dx) - course(follower))};
}

guidance::Vec2 slot_point(const vehicle::State& leader, const Slot& slot) {
  // theta* = atan(Y / X) with the follower behind (X < 0) in the leader's frame.
  const double X = -slot.distance * std::cos(slot.bearing);
  const double Y = -slot.distance * std::sin(slot.bearing);
  const double c = course(leader);
  return {leader.x + X * std::cos(c) - Y * std::sin(c), leader.y + X * std::sin(c) + Y * std::cos(c)};
}

FormationKeeper::FormationKeeper(const vehicle::Params& follower, const Gains& gains, Slot slot)
    : params_(&follower), k_(gains.formation), sat_(gains.saturation), h_(gains.h), slot_(slot) {}

void FormationKeeper::set_slot(Slot slot) { slot_ = slot; }

void FormationKeeper::reset() {
  n_samples_ = 0;
  z_s_ = z_theta_ = 0;
  ds_ = dtheta_ = 0;
}

void FormationKeeper::resume(double z_s, double z_theta) {
  n_samples_ = 0;
  z_s_ = z_s, z_theta_ = z_theta;
}

void FormationKeeper::observe(double s_measured, double theta_measured) {
  if (n_samples_ == kMaxMemory) return;  // more than mu samples: extra ones are ignored
  s_samples_[n_samples_] = s_measured - slot_.distance;
  theta_samples_[n_samples_] = modulo_pi(theta_measured - slot_.bearing);
  ++n_samples_;
}

Command FormationKeeper::update(const vehicle::State& f) {
  const int mu = k_.mu;
  if (n_samples_ >= mu) {
    // The mu latest samples, oldest first.
    const int first = n_samples_ - mu;
    double ds = 0, dth = 0, zs = 0, zth = 0;
    for (int nu = 0; nu < mu; ++nu) {
      const double es = s_samples_[first + nu], et = theta_samples_[first + nu];
      ds += k_.lambda_s[nu] * es;
      dth += k_.lambda_theta[nu] * et;
      zs += k_.a_s[nu] * es;
      zth += k_.a_theta[nu] * et;
    }
    ds_ = ds;
    dtheta_ = dth;
    // The samples of the period just elapsed (k-1) give z_k, used at once:
    // z_k = sum a_nu (s_k-1,nu - s*) + b z_k-1.
    z_s_ = zs + k_.b_s * z_s_;
    z_theta_ = zth + k_.b_theta * z_theta_;
    n_samples_ = 0;
    const double fs_raw = k_.k1 * ds_ + k_.k2 * z_s_;
    const double gs_raw = k_.k3 * dtheta_ + k_.k4 * z_theta_;
    return saturated_command(*params_, f, fs_raw, gs_raw, sat_, h_);
  }
  // Not enough samples yet (first period in the mode): hold speed and turn rate.
  n_samples_ = 0;
  Command c;
  c.input.F = vehicle::d_u(*params_, f.u, f.v);
  c.input.G = vehicle::d_r(*params_, f.u, f.v, f.r);
  return c;
}

}  // namespace shoal::control
