#pragma once
// 3-DOF (surge, sway, yaw) AUV model of the paper's eqs. (1)-(2), after
// Lapierre & Soetanto (2007). Every coefficient is data (models/vehicles/*.yaml):
// the paper fixes only m and I_z; the hydrodynamic derivatives shipped by
// default are a labelled STAND-IN (see ../shared/reference/vehicle-and-control.md).
// Conventions (docs/vehicle.md): {U} is the earth frame, {B} the body frame;
// psi is measured from the x axis of {U} towards its y axis, u along the bow,
// v along the bow rotated +90 degrees (port, with {U} drawn x east, y north),
// r = psi' (> 0 turns left, as the guidance module's positive curvature).
// Psi is never wrapped, so a heading history stays continuous.
#include <cmath>
#include <string>

#include <Eigen/Core>

namespace shoal::vehicle {

struct Params {
  std::string name;
  bool stand_in = false;  // true when coefficients are not the real vehicle's
  std::string source;     // file it was read from (messages)
  double m = 0, Iz = 0;   // kg, kg m^2
  double X_udot = 0, Y_vdot = 0, N_rdot = 0;          // added mass
  double X_uu = 0, X_vv = 0;                          // surge damping
  double Y_uv = 0, Y_r = 0, Y_vv = 0;                 // sway (Y_vv is Y_v|v|)
  double N_uv = 0, N_vv = 0, N_ur = 0;                // yaw  (N_vv is N_v|v|)
  // Top surge speed, m/s: the controllers' feedforward cancels the drag
  // that would otherwise bound it, so no law may ask for more (see
  // control::saturated_command).
  double max_speed = 0;

  double m_u() const { return m - X_udot; }
  double m_v() const { return m - Y_vdot; }
  double m_ur() const { return m - Y_r; }
  double m_r() const { return Iz - N_rdot; }
};

struct State {
  double x = 0, y = 0, psi = 0;  // m, m, rad (earth frame {U})
  double u = 0, v = 0, r = 0;    // m/s, m/s, rad/s (body frame {B}), over ground
};

struct Input {
  double F = 0;  // surge force, N
  double G = 0;  // yaw torque, N m
};

// d_u, d_v, d_r of eq. (2), on the velocity relative to the water.
// d_u uses u|u| where the paper writes u^2: the two agree for u >= 0 (every
// case the paper considers), and the odd form keeps surge drag opposing the
// motion when the relative surge turns negative (astern, or a following
// current faster than the vehicle).
double d_u(const Params& p, double u, double v);
double d_v(const Params& p, double u, double v);
double d_r(const Params& p, double u, double v, double r);

// The water's velocity at one point, earth frame {U}, with its spatial
// gradient: the gradient is needed because the body-frame current a moving
// vehicle feels changes along its track even when the field is steady.
struct CurrentSample {
  double vx = 0, vy = 0;                                   // m/s
  double dvx_dx = 0, dvx_dy = 0, dvy_dx = 0, dvy_dy = 0;   // 1/s
};

// Time derivative of the state: eqs. (1)-(2) with the current convention of
// docs/vehicle.md (eq. (2) holds for the velocity relative to the water,
// nu_r = nu - R(psi)^T V_c; the kinematics (1) move the vehicle with its
// over-ground velocity nu). With a zero sample this is eqs. (1)-(2) verbatim.
// The result uses State's fields for the rates: x', y', psi', u', v', r'.
State rates(const Params& p, const State& s, const Input& in, const CurrentSample& c);
State rates(const Params& p, const State& s, const Input& in);  // still water

// Body-frame components of an earth-frame velocity at heading psi.
inline Eigen::Vector2d to_body(double psi, double vx, double vy) {
  const double c = std::cos(psi), s = std::sin(psi);
  return {c * vx + s * vy, -s * vx + c * vy};
}

}  // namespace shoal::vehicle
