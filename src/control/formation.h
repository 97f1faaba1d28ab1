#pragma once
// Leader-follower formation keeping by distance and bearing (paper eq. 5).
//
//   s     = |p_l - p_f|
//   theta = arctan((y_f - y_l) / (x_f - x_l)) - psi_Wf      (psi_W: course, psi + beta)
// The single-argument arctan makes theta defined modulo pi; it is reduced to
// (-pi/2, pi/2], which is what makes theta* = -1.03 rad the rear-left slot and
// +1.03 rad the rear-right slot (6 m behind, 10 m abeam) for any heading.
//
// Inside each period the follower samples s and theta mu times (at
// t_k-1 + nu h / mu); at t_k the filters and observers give
//   ds_k = sum lambda_nu (s_nu - s*),   z_k = sum a_nu (s_nu - s*) + b z_k-1
// (and the same for theta: the observer is updated with the period just
// elapsed and used at once), and the law holds over [t_k, t_k + h)
//   F = d_u + sat(k1 ds_k + k2 z_k, F_s),  G = d_r + sat(k3 dtheta_k + k4 ztheta_k, G_s).
#include <array>

#include "control/gains.h"
#include "control/path_following.h"
#include "vehicle/vehicle.h"

namespace shoal::control {

struct Slot {
  double distance = 11.66;  // s*, m
  double bearing = -1.03;   // theta*, rad (left; +1.03 right)
  static Slot left() { return {11.66, -1.03}; }
  static Slot right() { return {11.66, 1.03}; }
};

// Distance and bearing of the follower as the paper defines them.
struct RelativePose {
  double s = 0, theta = 0;
};
RelativePose relative_pose(const vehicle::State& leader, const vehicle::State& follower);

// The earth-frame point where a follower in `slot` should be, given the
// leader's pose (its course taken as the follower's).
guidance::Vec2 slot_point(const vehicle::State& leader, const Slot& slot);

class FormationKeeper {
 public:
  static constexpr int kMaxMemory = 16;

  FormationKeeper(const vehicle::Params& follower, const Gains& gains, Slot slot);

  void set_slot(Slot slot);
  const Slot& slot() const { return slot_; }
  // One sub-sample inside the current period (call mu times per period), with
  // its measurement errors already added by the caller.
  void observe(double s_measured, double theta_measured);
  // The command for [t_k, t_k + h) from the sub-samples of the last period.
  Command update(const vehicle::State& follower);
  // Filtered errors of the last update (ds_k, dtheta_k) and observer states.
  double distance_error() const { return ds_; }
  double bearing_error() const { return dtheta_; }
  void reset();  // observers to zero, samples cleared (on entering the mode)
  // Samples cleared and the rate observers at these values: a keeper taken
  // up with its memory (the certificate's model starts from any such state).
  void resume(double z_s, double z_theta);
  double distance_observer() const { return z_s_; }
  double bearing_observer() const { return z_theta_; }

 private:
  const vehicle::Params* params_;
  FormationGains k_;
  Saturation sat_;
  double h_;
  Slot slot_;
  std::array<double, kMaxMemory> s_samples_{}, theta_samples_{};
  int n_samples_ = 0;
  double z_s_ = 0, z_theta_ = 0;
  double ds_ = 0, dtheta_ = 0;
};

}  // namespace shoal::control
