#pragma once
// What an uncertainty box says about the coefficients of the laws' error
// dynamics, as intervals, and the interval arithmetic the models' remainder
// bounds use. Shared by the sway models (path following, avoidance in
// formation, formation keeping).
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/MatrixFunctions>

#include "design/uncertainty.h"
#include "vehicle/vehicle.h"

namespace shoal::design {

inline Interval product(Interval a, Interval b) {
  const double c[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return {*std::min_element(c, c + 4), *std::max_element(c, c + 4)};
}
inline Interval quotient(Interval a, Interval b) { return product(a, {1 / b.hi, 1 / b.lo}); }  // b > 0
inline Interval negated(Interval a) { return {-a.hi, -a.lo}; }
inline Interval field(const UncertaintyBox& b, double vehicle::Params::*f) {
  return {std::min(b.lo.*f, b.hi.*f), std::max(b.lo.*f, b.hi.*f)};
}
inline double magnitude(Interval a) { return std::max(std::abs(a.lo), std::abs(a.hi)); }
// Largest |x - center| for x in a.
inline double deviation(Interval a, double center) { return std::max(std::abs(a.hi - center), std::abs(center - a.lo)); }

// What the box says about the coefficients of the error dynamics.
struct Coefficients {
  Interval a_u, a_r;  // 1 / m_u, 1 / m_r
  Interval x_uu;      // -X_uu: surge drag, d_u = x_uu u^2 - X_vv v^2
  Interval x_vv;      // X_vv
  Interval n_ur, n_uv, n_vv;  // -N_ur, -N_uv, -N_vv: d_r = n_uv u v + n_vv v|v| + n_ur u r
  Interval q_r, q_v, q_vv;    // m_ur / m_v, -Y_uv / m_v, -Y_vv / m_v: v' = -u (q_r r + q_v v) - q_vv v|v|
  Interval sway_ratio;        // q_r / q_v = m_ur / -Y_uv: a steady turn at r has the sway v = -ratio r
  // The feedforward's model (the nominal vehicle).
  double hat_m_u = 0, hat_m_r = 0, hat_q_r = 0, hat_q_v = 0, hat_q_vv = 0;
  double hat_x_uu = 0, hat_x_vv = 0;
  // The model's mismatch half-widths (|d_nominal - d_true| per term).
  double dX_uu = 0, dX_vv = 0, dN_uv = 0, dN_vv = 0, dN_ur = 0;

  explicit Coefficients(const UncertaintyBox& b) {
    using P = vehicle::Params;
    const Interval m = field(b, &P::m), iz = field(b, &P::Iz);
    const Interval m_u = {m.lo - b.hi.X_udot, m.hi - b.lo.X_udot};
    const Interval m_v = {m.lo - std::max(b.lo.Y_vdot, b.hi.Y_vdot), m.hi - std::min(b.lo.Y_vdot, b.hi.Y_vdot)};
    const Interval m_r = {iz.lo - std::max(b.lo.N_rdot, b.hi.N_rdot), iz.hi - std::min(b.lo.N_rdot, b.hi.N_rdot)};
    const Interval m_ur = {m.lo - std::max(b.lo.Y_r, b.hi.Y_r), m.hi - std::min(b.lo.Y_r, b.hi.Y_r)};
    a_u = {1 / m_u.hi, 1 / m_u.lo};
    a_r = {1 / m_r.hi, 1 / m_r.lo};
    x_uu = negated(field(b, &P::X_uu));
    x_vv = field(b, &P::X_vv);
    n_ur = negated(field(b, &P::N_ur));
    n_uv = negated(field(b, &P::N_uv));
    n_vv = negated(field(b, &P::N_vv));
    q_r = quotient(m_ur, m_v);
    q_v = quotient(negated(field(b, &P::Y_uv)), m_v);
    q_vv = quotient(negated(field(b, &P::Y_vv)), m_v);
    sway_ratio = quotient(m_ur, negated(field(b, &P::Y_uv)));
    const P& n = b.nominal;
    hat_m_u = n.m_u();
    hat_m_r = n.m_r();
    hat_q_r = n.m_ur() / n.m_v();
    hat_q_v = -n.Y_uv / n.m_v();
    hat_q_vv = -n.Y_vv / n.m_v();
    hat_x_uu = std::abs(n.X_uu);
    hat_x_vv = std::abs(n.X_vv);
    auto half = [&](double P::*f) { return std::max(std::abs(n.*f - b.lo.*f), std::abs(b.hi.*f - n.*f)); };
    dX_uu = half(&P::X_uu), dX_vv = half(&P::X_vv), dN_uv = half(&P::N_uv), dN_vv = half(&P::N_vv);
    dN_ur = half(&P::N_ur);
  }
  // The structure the model needs: sway and yaw damped, the law's beta'
  // from r not reversing the sign of dr (1 - q_r > 0), surge drag positive.
  // m_ur > 0 too: the bounds take v_eq and q_r r as magnitudes.
  bool usable() const {
    return q_v.lo > 0 && q_vv.lo >= 0 && n_ur.lo > 0 && x_uu.lo > 0 && q_r.lo > 0 && hat_q_r >= 0 && hat_q_r < 1;
  }
};

// The yaw rate's rate left out of a sway model's linear part (r' = a_r G -
// rho_r (r - r_k) - rho_v (v - v_k) at the center): the yaw-damping mismatch
// under the nominal feedforward, the box's radius on rho_r and rho_v over
// the speeds u, and the damping's cross terms with the speed's change. vi,
// ri: bounds on |v|, |r|; moved_*: on their change since the sample.
inline double yaw_rate_rest(const Coefficients& co, Interval u, double vi, double ri, double moved_u, double moved_v,
                            double moved_r, double rho_r, double rho_v) {
  return co.a_r.hi * (co.dN_uv * u.hi * vi + co.dN_vv * vi * vi + co.dN_ur * u.hi * ri) +
         deviation(product(product(co.a_r, co.n_ur), u), rho_r) * moved_r + co.a_r.hi * magnitude(co.n_ur) * ri * moved_u +
         deviation(product(product(co.a_r, co.n_uv), u), rho_v) * moved_v + co.a_r.hi * magnitude(co.n_uv) * vi * moved_u +
         co.a_r.hi * magnitude(co.n_vv) * 2 * vi * moved_v;
}

// A leader's course rate (r + beta'): its bound at the samples, from its
// certificate's dr there (the law's linearized course rate, dr = (1 - q_r)
// r - q_v v at the nominal q) and its sway bound v, and a bound on its rate
// of change, from its beta'' estimate (beta_step / h, which its torque
// feedforward follows) and its feedback torque. u: the leader's top speed.
struct LeaderCourseRate {
  double yaw_rate = 0;  // |r| at the samples
  double sample = 0;    // |r + beta'| at the samples
  double change = 0;    // |(r + beta')'|
};
inline LeaderCourseRate leader_course_rate(const Coefficients& co, double u, double dr, double v, double beta_step,
                                           double feedback_torque, double h) {
  LeaderCourseRate out;
  const double r = (dr + co.hat_q_v * v) / (1 - co.hat_q_r);
  const double r_dot = co.a_r.hi * (feedback_torque + co.hat_m_r * beta_step / h + co.dN_uv * u * v +
                                    co.dN_vv * v * v + co.dN_ur * u * r);
  const double v_dot = u * (co.q_r.hi * r + co.q_v.hi * v) + co.q_vv.hi * v * v;
  // (r + beta')' with beta' = -(q_r r + q_v v) to first order, and the
  // model's q against the true ones in dr itself.
  out.yaw_rate = r;
  out.change = (1 + co.q_r.hi) * r_dot + co.q_v.hi * v_dot;
  const double q_gap = deviation(co.q_r, co.hat_q_r) * r + deviation(co.q_v, co.hat_q_v) * v;
  out.sample = dr + q_gap;
  return out;
}
// A bound on the leader's course rate over a period: it moves by at most
// h / 2 times its own rate of change on average over the period.
inline double leader_course_drift(const Coefficients& co, double u, double dr, double v, double beta_step,
                                  double feedback_torque, double h) {
  const LeaderCourseRate c = leader_course_rate(co, u, dr, v, beta_step, feedback_torque, h);
  return c.sample + c.change * h / 2;
}

// A sway model's one-period map, affine in the input gains: a_u and a_r
// enter only the held force's and torque's columns, so three constructions
// give the map at any gains exactly, A(p) = A + (p_u / a_u - 1) A_force +
// (p_r / a_r - 1) A_torque (and E alike). construct(a_u, a_r, A, E) builds
// the map at given gains.
struct InputGainMap {
  double a_u = 0, a_r = 0;
  Eigen::MatrixXd A, E, A_force, E_force, A_torque, E_torque;
  InputGainMap() = default;
  template <class Construct>
  InputGainMap(double a_u_center, double a_r_center, Construct&& construct) : a_u(a_u_center), a_r(a_r_center) {
    Eigen::MatrixXd A2, E2;
    construct(a_u, a_r, A, E);
    construct(2 * a_u, a_r, A2, E2);
    A_force = A2 - A, E_force = E2 - E;
    construct(a_u, 2 * a_r, A2, E2);
    A_torque = A2 - A, E_torque = E2 - E;
  }
  void at(const std::vector<double>& p, Eigen::MatrixXd& A_out, Eigen::MatrixXd& E_out) const {
    const double fu = p[0] / a_u - 1, fr = p[1] / a_r - 1;
    A_out = A + fu * A_force + fr * A_torque;
    E_out = E + fu * E_force + fr * E_torque;
  }
};

// The integral of e^(Z s) over [0, t], from the exponential of [[Z, I], [0, 0]] t.
inline Eigen::MatrixXd exp_integral(const Eigen::MatrixXd& Z, double t) {
  const Eigen::Index n = Z.rows();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  aug.topLeftCorner(n, n) = Z;
  aug.topRightCorner(n, n).setIdentity();
  return (aug * t).exp().topRightCorner(n, n);
}

// The intra-period rate bounds w as a verified fixed point of `rates`
// (bool rates(const w, next): false outside the region the bounds assume):
// the least fixed point from below, then a point just above it that rates
// maps into itself, so a bound and not only a limit. False if there is none.
template <class Rates>
bool verified_rates(Rates&& rates, Eigen::Index n, Eigen::VectorXd& w) {
  w = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd next;
  bool settled = false;
  for (int it = 0; it < 200 && !settled; ++it) {
    if (!rates(w, next)) return false;
    settled = (next - w).cwiseAbs().maxCoeff() <= 1e-14 * std::max(1e-6, next.maxCoeff());
    w = next;
  }
  if (!settled) return false;
  w = w * (1 + 1e-9) + Eigen::VectorXd::Constant(n, 1e-18);
  if (!rates(w, next) || (next.array() > w.array()).any()) return false;
  return rates(w, next);  // the callers' envelopes at the verified w
}

}  // namespace shoal::design
