#include "control/path_following.h"

#include <algorithm>
#include <cmath>

#include "control/saturation.h"

namespace shoal::control {

namespace {
// The fade of the side-slip: 0 up to kSlipFadeFrom, 1 from kSlipFadeTo on,
// smoothstep (C1) between; w' with it.
double fade(double u, double* w_dot_du) {
  const double band = kSlipFadeTo - kSlipFadeFrom;
  const double z = std::clamp((u - kSlipFadeFrom) / band, 0.0, 1.0);
  *w_dot_du = 6.0 * z * (1.0 - z) / band;
  return z * z * (3.0 - 2.0 * z);
}
}  // namespace

double side_slip(double u, double v) {
  double dw = 0;
  const double w = fade(u, &dw);
  return w == 0 ? 0.0 : w * std::atan(v / u);
}

double side_slip_rate(double u, double v, double u_dot, double v_dot) {
  double dw = 0;
  const double w = fade(u, &dw);
  if (w == 0) return 0.0;
  return dw * u_dot * std::atan(v / u) + w * (u * v_dot - v * u_dot) / (u * u + v * v);
}

namespace {
// beta' from the model: u' and v' of eq. (2) at the current state and force.
double model_beta_dot(const vehicle::Params& p, const vehicle::State& x, double force) {
  const double u_dot = (force - vehicle::d_u(p, x.u, x.v)) / p.m_u();
  const double v_dot = -(p.m_ur() * x.u * x.r + vehicle::d_v(p, x.u, x.v)) / p.m_v();
  return side_slip_rate(x.u, x.v, u_dot, v_dot);
}
}  // namespace

Command saturated_command(const vehicle::Params& p, const vehicle::State& x, double force_raw, double torque_raw,
                          const Saturation& s, double h, double torque_extra) {
  Command c;
  // The force that brings u to max_speed by the end of the period.
  const double top = p.m_u() * (p.max_speed - x.u) / h;
  c.feedback_force = sat(std::min(force_raw, top), s.force);
  c.feedback_torque = sat(torque_raw, s.torque);
  c.saturated = std::abs(force_raw) >= s.force || force_raw > top || std::abs(torque_raw) >= s.torque;
  c.input.F = vehicle::d_u(p, x.u, x.v) + c.feedback_force;
  c.input.G = vehicle::d_r(p, x.u, x.v, x.r) + torque_extra + c.feedback_torque;
  return c;
}

PathErrors path_errors(const vehicle::Params& p, const guidance::Path& path, const vehicle::State& x, double s,
                       double target_speed, double force, double* beta_dot) {
  const guidance::FrenetPoint f = path.frame_at(guidance::Vec2(x.x, x.y), s);
  const double beta = side_slip(x.u, x.v);
  const double bd = model_beta_dot(p, x, force);
  if (beta_dot) *beta_dot = bd;
  PathErrors e;
  e.s1 = f.s1;
  e.y1 = f.y1;
  e.psi = wrap_angle(x.psi + beta - path.heading(s));
  e.du = x.u - target_speed;
  e.dr = x.r + bd - path.curvature(s) * target_speed;
  return e;
}

PathFollower::PathFollower(const vehicle::Params& params, const Gains& gains, const guidance::Path* path, double s0)
    : params_(&params),
      k_(gains.path_following),
      sat_(gains.saturation),
      h_(gains.h),
      u_d_(gains.nominal_speed),
      path_(path),
      s_(s0) {}

void PathFollower::set_path(const guidance::Path* path, double s0) {
  path_ = path;
  s_ = s0;
  has_last_beta_dot_ = false;
}

void PathFollower::resume(double held_force, double last_beta_rate) {
  last_force_ = held_force;
  force_known_ = true;
  last_beta_dot_ = last_beta_rate;
  has_last_beta_dot_ = true;
}

bool PathFollower::target_at_end() const { return s_ >= path_->length(); }

Command PathFollower::update(const vehicle::State& x, const PathErrors& error, double surge_extra) {
  const vehicle::Params& p = *params_;
  // At the end of the path the target stops: s' = 0, so the vehicle is
  // asked to stop there too instead of running on at u_d.
  const double target_speed = target_at_end() ? 0.0 : u_d_;
  double beta_dot = 0;
  errors_ = path_errors(p, *path_, x, s_, target_speed, last_force_, &beta_dot);
  // beta'' estimated from the model-based beta' of consecutive samples. A
  // beta' is only the model's once the force held before it is known: the
  // first one of a new law took 0 N for it, and its difference to the next
  // was a torque spike of its own.
  const double beta_ddot = has_last_beta_dot_ ? (beta_dot - last_beta_dot_) / h_ : 0.0;
  last_beta_dot_ = beta_dot;
  has_last_beta_dot_ = force_known_;
  force_known_ = true;

  const double s1 = errors_.s1 + error.s1, y1 = errors_.y1 + error.y1, psi = errors_.psi + error.psi;
  const double du = errors_.du + error.du, dr = errors_.dr + error.dr;
  double fs_raw = k_.k1 * sat(s1, k_.s1_limit) + k_.k2 * du + surge_extra;
  if (forward_only_) fs_raw = std::max(fs_raw, -p.m_u() * x.u / h_);  // at rest by the end of the period, not astern
  const double gs_raw = k_.k3 * sat(y1, k_.y1_limit) + k_.k4 * psi + k_.k5 * dr;
  // Target speed is constant, so psi_F'' = c_c'(s) s'^2.
  const double psi_f_ddot = path_->curvature_rate(s_) * target_speed * target_speed;
  const Command c = saturated_command(p, x, fs_raw, gs_raw, sat_, h_, -p.m_r() * (beta_ddot - psi_f_ddot));
  last_force_ = c.input.F;

  // The target waits for a vehicle that falls behind by more than s1_limit
  // (it stops at twice that): a target far ahead would have the vehicle cut
  // straight towards it, across whatever the path goes around.
  const double lag = -errors_.s1 - k_.s1_limit;
  const double pace = lag <= 0 ? 1.0 : std::max(0.0, 1.0 - lag / k_.s1_limit);
  s_ = std::min(s_ + pace * target_speed * h_, path_->length());
  return c;
}

}  // namespace shoal::control
