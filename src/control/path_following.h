#pragma once
// Sampled-data path following with a virtual target (paper eq. 4).
//
// A target P runs along the path at the nominal speed u_d; the vehicle's
// errors in P's Serret-Frenet frame are s1, y1, psi = psi_B + beta - psi_F,
// du = u - u_d and dr = r + beta' - psi_F'. At each sample t_k the law takes
// the measured errors and holds over [t_k, t_k + h)
//     F = F_c + sat(k1 s1 + k2 du [+ k6 ds], F_s)
//     G = G_c + sat(k3 y1 + k4 psi + k5 dr, G_s)
// with the model-based feedforward F_c = d_u and
// G_c = d_r - m_r (beta''_hat - psi_F''), which turn the error dynamics
// into m_u du' = F_s and m_r dr' = G_s.
#include "control/gains.h"
#include "guidance/path.h"
#include "vehicle/vehicle.h"

namespace shoal::control {

struct PathErrors {
  double s1 = 0, y1 = 0, psi = 0, du = 0, dr = 0;
};

struct Command {
  vehicle::Input input;
  double feedback_force = 0, feedback_torque = 0;
  bool saturated = false;  // either feedback term at its limit
};

// The structure every law shares: the model-based feedforward cancelling
// d_u and d_r (plus `torque_extra`), and the feedback terms saturated at the
// shares F_s, G_s reserved for stabilization. The surge feedback is also
// kept from taking the vehicle past its top speed p.max_speed within the
// period h it is held for: with the drag cancelled, a feedback term held at
// +F_s (a law far outside the region it is designed for) would otherwise
// accelerate the vehicle for ever (16.7 m/s, F = 8133 N, in a mission
// whose follower kept formation on a leader making a U-turn).
Command saturated_command(const vehicle::Params& p, const vehicle::State& x, double force_raw, double torque_raw,
                          const Saturation& s, double h, double torque_extra = 0);

// The side-slip the laws use. The paper's beta = arctan(v / u) assumes
// forward motion; astern or nearly at rest it is taken as 0, so that the
// heading error stays meaningful. Switched off at one speed, beta and the
// model's beta' jumped there, and the beta'' estimate (their difference
// over h) with them: a torque spike of 7715 N m as a follower slowed
// through 0.05 m/s with sway. Faded smoothly (C1) instead, from the paper's
// value above kSlipFadeTo to 0 at kSlipFadeFrom.
inline constexpr double kSlipFadeFrom = 0.05, kSlipFadeTo = 1.0;  // m/s
double side_slip(double u, double v);
// Its rate along a motion with accelerations u', v'.
double side_slip_rate(double u, double v, double u_dot, double v_dot);

class PathFollower {
 public:
  PathFollower(const vehicle::Params& params, const Gains& gains, const guidance::Path* path, double s0 = 0);

  // Continues a law that has been running: the force it held over the last
  // period and the model's beta' it computed at the last sample (so the
  // next sample's beta'' is differenced, as in steady operation). Used to
  // start a verification run anywhere in a certificate's set, whose states
  // include that last beta'.
  void resume(double held_force, double last_beta_rate);

  // Switches to another path (a detour, the next lane) with the target at s0.
  void set_path(const guidance::Path* path, double s0);
  // The command for [t_k, t_k + h) from the state at t_k; `error` is the
  // measurement error added to the true errors, `surge_extra` an additional
  // term inside the surge saturation (k6 ds when avoiding in formation).
  Command update(const vehicle::State& x, const PathErrors& error, double surge_extra = 0);

  const PathErrors& errors() const { return errors_; }  // true errors at the last sample
  double target_s() const { return s_; }
  bool target_at_end() const;
  const guidance::Path* path() const { return path_; }
  double nominal_speed() const { return u_d_; }
  void set_nominal_speed(double u_d) { u_d_ = u_d; }
  // A path that must be flown forwards (a detour): the surge feedback never
  // takes the vehicle astern within a period; ahead of its target it stops
  // and lets the target come up. Astern, a follower behind a leader that
  // braked backed along its detour at 0.5 m/s, where the heading loop (the
  // side-slip taken as 0) no longer steers the motion.
  void set_forward_only(bool on) { forward_only_ = on; }

 private:
  const vehicle::Params* params_;
  PathFollowingGains k_;
  Saturation sat_;
  double h_;
  double u_d_;
  const guidance::Path* path_;
  double s_ = 0;
  PathErrors errors_;
  double last_force_ = 0;        // the force held over the last period (for u')
  bool force_known_ = false;     // last_force_ is one this law applied
  bool forward_only_ = false;
  double last_beta_dot_ = 0;
  bool has_last_beta_dot_ = false;
};

// The true errors of state x against the target at arc length s moving at
// `target_speed`; beta' from the model with force `force` applied.
PathErrors path_errors(const vehicle::Params& p, const guidance::Path& path, const vehicle::State& x, double s,
                       double target_speed, double force, double* beta_dot = nullptr);

}  // namespace shoal::control
