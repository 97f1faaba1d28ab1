// The path-following law's one-period model with the sway velocity as a
// state (docs/design.md). The law's psi and dr contain the side-slip beta =
// atan(v / u) and the model's beta', and its feedforward differences beta'
// over a period for beta''; with v (and the last beta') in the state vector
// those are linear in the state, and nothing about the side-slip is assumed.
//
// Physical coordinates inside a period, z = (s1, du, y1, pe, v, rt), taken
// from the steady turn on the arc (curvature c, speed u_d): pe = psi_B -
// psi_F + atan(v_eq / u_d) the heading error, v = v_B - v_eq the sway and
// rt = r - c u_d the yaw rate, with v_eq = -(m_ur / -Y_uv) c u_d the turn's
// sway; the inputs and the sample values the damping acts against are held.
// The steady turn is the arc's: the certificate holds along each arc of
// constant curvature (a path's curvature is constant or slowly varying). The linear part is taken at the box's center and
// discretized exactly (matrix exponential: the damping and the sway pole
// make the chains non-nilpotent); every departure of the true plant from it
// (the box's radius, the speed error, the nonlinear terms) is a bounded rate
// in the remainder.
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>
#include <unsupported/Eigen/MatrixFunctions>

#include "control/path_following.h"
#include "design/laws.h"

namespace shoal::design {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Interval product(Interval a, Interval b) {
  const double c[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return {*std::min_element(c, c + 4), *std::max_element(c, c + 4)};
}
Interval quotient(Interval a, Interval b) { return product(a, {1 / b.hi, 1 / b.lo}); }  // b > 0
Interval negated(Interval a) { return {-a.hi, -a.lo}; }
Interval field(const UncertaintyBox& b, double vehicle::Params::*f) {
  return {std::min(b.lo.*f, b.hi.*f), std::max(b.lo.*f, b.hi.*f)};
}
double magnitude(Interval a) { return std::max(std::abs(a.lo), std::abs(a.hi)); }
// Largest |x - center| for x in a.
double deviation(Interval a, double center) { return std::max(std::abs(a.hi - center), std::abs(center - a.lo)); }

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
  bool usable() const { return q_v.lo > 0 && q_vv.lo >= 0 && n_ur.lo > 0 && x_uu.lo > 0 && hat_q_r < 1; }
};

// Indices of z and of the held values in the continuous model.
enum Z : int { kS1, kDu, kY1, kPe, kV, kRt, kF, kGh, kDuK, kRtK, kVK, kZ };

// Law-state coordinates x = (s1, du, y1, psi, dr, v, j): psi = pe + v / V,
// dr = (1 - q_r) rt - q_v v (the law's dr without its constant), j the
// law's beta'' estimate times h, i.e. its linearized beta' now less the one
// it kept from the last sample. The model is built with m, the kept beta',
// in j's place (xM), then changed to j: the feedforward -m_r j / h is large
// only when j is, where |beta'| + |m| would count both in full.
enum X : int { xS1, xDu, xY1, xPsi, xDr, xV, xM, kX, xJ = xM };
// Inputs at the sample: the five measurement errors and the curvature's
// constant in the law's dr (the noise of the model), then what the
// linearized state leaves out of the law's beta' and psi (state-dependent:
// in the remainder).
enum N : int { nS1, nDu, nY1, nPsi, nDr, nCurvature, kNoise, nBetaRate = kNoise, nPsiLin, kN };

struct Linear {
  double V = 0;                       // speed at the center
  double a_u = 0, a_r = 0, kappa_u = 0, rho_r = 0, rho_v = 0, q_r = 0, q_v = 0;
  Eigen::MatrixXd Z, Z_abs, exp_abs;  // kZ x kZ: the continuous model, |Z|, e^(|Z| h)
  Eigen::MatrixXd int_abs;            // kRt+1 square: integral over [0, h] of e^(|Z_zz| s)
  Eigen::MatrixXd A, E;               // kX x kX, kX x kN: the period's map at the center, no coupling
  // Their parts through the input gains a_u (the force) and a_r (the held
  // torque), at the center: the map is affine in each gain (the inputs'
  // columns of the exponential are linear in them), so those two are box
  // parameters, and the law's large feedforward keeps its correlation with
  // the state it is computed from.
  Eigen::MatrixXd A_force, E_force, A_torque, E_torque;
  Eigen::VectorXd to_beta_rate, to_psi;  // |E| columns of the two linearization errors
  Eigen::MatrixXd Q_abs;              // |z -> x| for the remainder (kX x 6, in the j coordinates)
};

Linear center_model(const Coefficients& k, const control::PathFollowingGains& g, const UncertaintyBox& box, double h) {
  Linear L;
  L.V = box.speed.mid();
  L.a_u = k.a_u.mid(), L.a_r = k.a_r.mid(), L.q_r = k.q_r.mid(), L.q_v = k.q_v.mid();
  L.kappa_u = L.a_u * k.x_uu.mid() * 2 * L.V;
  L.rho_r = L.a_r * k.n_ur.mid() * L.V;
  L.rho_v = L.a_r * k.n_uv.mid() * L.V;
  Eigen::MatrixXd& Z = L.Z;
  Z = Eigen::MatrixXd::Zero(kZ, kZ);
  Z(kS1, kDu) = 1;
  Z(kDu, kF) = L.a_u, Z(kDu, kDu) = -L.kappa_u, Z(kDu, kDuK) = L.kappa_u;
  Z(kY1, kPe) = L.V, Z(kY1, kV) = 1;
  Z(kPe, kRt) = 1;
  Z(kV, kRt) = -L.V * L.q_r, Z(kV, kV) = -L.V * L.q_v;
  Z(kRt, kGh) = L.a_r, Z(kRt, kRt) = -L.rho_r, Z(kRt, kRtK) = L.rho_r, Z(kRt, kV) = -L.rho_v, Z(kRt, kVK) = L.rho_v;
  const Eigen::MatrixXd Phi_all = (Z * h).exp();
  L.Z_abs = Z.cwiseAbs();
  L.exp_abs = (L.Z_abs * h).exp();
  {
    const int n = kRt + 1;
    Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    aug.topLeftCorner(n, n) = L.Z_abs.topLeftCorner(n, n);
    aug.topRightCorner(n, n).setIdentity();
    L.int_abs = (aug * h).exp().topRightCorner(n, n);
  }
  // x -> z at the sample, z -> x after the period.
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(kRt + 1, kX), Q = Eigen::MatrixXd::Zero(kRt + 1, kRt + 1);
  P(kS1, xS1) = P(kDu, xDu) = P(kY1, xY1) = P(kV, xV) = 1;
  P(kPe, xPsi) = 1, P(kPe, xV) = -1 / L.V;
  P(kRt, xDr) = 1 / (1 - k.hat_q_r), P(kRt, xV) = k.hat_q_v / (1 - k.hat_q_r);
  Q(xS1, kS1) = Q(xDu, kDu) = Q(xY1, kY1) = Q(xV, kV) = 1;
  Q(xPsi, kPe) = 1, Q(xPsi, kV) = 1 / L.V;
  Q(xDr, kRt) = 1 - k.hat_q_r, Q(xDr, kV) = -k.hat_q_v;

  // The law's linearized beta' at the sample, and the held values.
  const Eigen::RowVectorXd beta_rate = -k.hat_q_r * P.row(kRt) - k.hat_q_v * Eigen::RowVectorXd::Unit(kX, xV);
  Eigen::MatrixXd Ux = Eigen::MatrixXd::Zero(kZ - kF, kX), Un = Eigen::MatrixXd::Zero(kZ - kF, kN);
  Ux(0, xS1) = g.k1, Ux(0, xDu) = g.k2;
  Un(0, nS1) = g.k1, Un(0, nDu) = g.k2;
  // G_h = G_s - m_r beta''_hat, beta''_hat = (beta' + delta - m) / h.
  Ux(1, xY1) = g.k3, Ux(1, xPsi) = g.k4, Ux(1, xDr) = g.k5;
  Ux.row(1) -= k.hat_m_r / h * (beta_rate - Eigen::RowVectorXd::Unit(kX, xM));
  Un(1, nY1) = g.k3, Un(1, nPsi) = g.k4, Un(1, nDr) = g.k5;
  Un(1, nBetaRate) = g.k5 - k.hat_m_r / h, Un(1, nCurvature) = g.k5, Un(1, nPsiLin) = g.k4;
  Ux.row(2) = P.row(kDu), Ux.row(3) = P.row(kRt), Ux.row(4) = P.row(kV);
  const Eigen::MatrixXd Phi = Phi_all.topLeftCorner(kRt + 1, kRt + 1), Gam = Phi_all.block(0, kF, kRt + 1, kZ - kF);
  L.A = Eigen::MatrixXd::Zero(kX, kX);
  L.E = Eigen::MatrixXd::Zero(kX, kN);
  L.A.topRows(kRt + 1) = Q * (Phi * P + Gam * Ux);
  L.E.topRows(kRt + 1) = Q * Gam * Un;
  L.A.row(xM) = beta_rate;
  L.E(xM, nBetaRate) = 1;
  L.A_force = L.A_torque = Eigen::MatrixXd::Zero(kX, kX);
  L.E_force = L.E_torque = Eigen::MatrixXd::Zero(kX, kN);
  L.A_force.topRows(kRt + 1) = Q * Gam.col(0) * Ux.row(0);
  L.E_force.topRows(kRt + 1) = Q * Gam.col(0) * Un.row(0);
  L.A_torque.topRows(kRt + 1) = Q * Gam.col(1) * Ux.row(1);
  L.E_torque.topRows(kRt + 1) = Q * Gam.col(1) * Un.row(1);
  // m -> j = beta'(x) - m.
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(kX, kX);
  S.row(xJ) = beta_rate - Eigen::RowVectorXd::Unit(kX, xM);
  const Eigen::MatrixXd S_inv = S.inverse();
  for (Eigen::MatrixXd* a : {&L.A, &L.A_force, &L.A_torque}) *a = S * *a * S_inv;
  for (Eigen::MatrixXd* e : {&L.E, &L.E_force, &L.E_torque}) *e = S * *e;
  Eigen::MatrixXd Qx = Eigen::MatrixXd::Zero(kX, kRt + 1);
  Qx.topRows(kRt + 1) = Q;
  L.Q_abs = (S * Qx).cwiseAbs();
  L.to_beta_rate = L.E.col(nBetaRate).cwiseAbs();
  L.to_psi = L.E.col(nPsiLin).cwiseAbs();
  return L;
}

// What the linearized state leaves out of the law's psi (atan(v / u)
// against v / V) and of its beta' ((u v' - v u') / (u^2 + v^2) against
// -q_r r - q_v v), for |e| <= e: state-dependent measurement errors.
struct Linearization {
  double psi = 0, beta_rate = 0;
  double F = 0;  // the feedback force's bound (u' enters beta')
};
Linearization linearization(const Coefficients& co, const UncertaintyBox& box, double V,
                            const control::PathFollowingGains& k, const control::Saturation& sat,
                            const Eigen::VectorXd& noise, const Eigen::VectorXd& e) {
  Linearization out;
  const double cV = box.curvature * box.speed.hi, v_eq = co.sway_ratio.hi * cV;
  const double dv = e(xV), v = dv + v_eq, du = e(xDu), dV = deviation(box.speed, V);
  const double rt = (e(xDr) + co.hat_q_v * dv) / (1 - co.hat_q_r), r_abs = rt + cV;
  const double u_lo = std::max(box.speed.lo - du, 1e-3), u_hi = box.speed.hi + du;
  out.F = std::min(sat.force, std::abs(k.k1) * (e(xS1) + noise(nS1)) + std::abs(k.k2) * (du + noise(nDu)));
  // atan(v / u) - atan(v_eq / u_d) - dv / V
  out.psi = std::pow(v / u_lo, 3) / 3 + std::pow(v_eq / box.speed.lo, 3) / 3 + v * du / (u_lo * box.speed.lo) +
            dv * dV / (box.speed.lo * V);
  // u' from the force the law held before and the drag it cancels now.
  const double u_dot = (out.F + 4 * co.hat_x_uu * u_hi * du + 4 * co.hat_x_vv * v * dv) / co.hat_m_u;
  out.beta_rate = co.hat_q_vv * v * v / u_lo + (co.hat_q_r * r_abs + co.hat_q_v * v) * v * v / (u_lo * u_lo) +
                  v * u_dot / (u_lo * u_lo);
  return out;
}

}  // namespace

SampledModel path_following_model(const control::Gains& g, const UncertaintyBox& box) {
  SampledModel m;
  m.law = Law::path_following;
  m.states = {"s1", "du", "y1", "psi", "dr", "v", "beta_step"};
  const double h = g.h;
  const control::PathFollowingGains k = g.path_following;
  const Coefficients co(box);
  const MeasurementBounds& n = box.measurement;
  // The law's dr carries the constant -q_r c u_d the state leaves out.
  // In the steady turn the law's beta' is -(q_r c u_d + q_v v_eq) with the
  // model's q: zero but for the model's mismatch in m_ur / -Y_uv.
  const double cV_max = box.curvature * box.speed.hi;
  const double curvature_bias = cV_max * std::max(std::abs(co.hat_q_r - co.hat_q_v * co.sway_ratio.lo),
                                                  std::abs(co.hat_q_r - co.hat_q_v * co.sway_ratio.hi));
  m.noise = Eigen::VectorXd(kNoise);
  m.noise << n.s1, n.du, n.y1, n.psi, n.dr, curvature_bias;
  if (!co.usable()) {
    // Nothing to certify: an undamped sway or yaw (or drag of the wrong
    // sign) in the box. The model is then a unit map that never contracts.
    m.param_names = {};
    m.nominal = {};
    m.step = [](const std::vector<double>&, Eigen::MatrixXd& A, Eigen::MatrixXd& E) {
      A = Eigen::MatrixXd::Identity(kX, kX);
      E = Eigen::MatrixXd::Zero(kX, kNoise);
    };
    m.remainder = [](const Eigen::VectorXd&) { return Eigen::VectorXd::Constant(kX, kInf); };
    m.force_row = m.torque_row = Eigen::RowVectorXd::Zero(kX);
    m.force_noise = m.torque_noise = Eigen::RowVectorXd::Zero(kNoise);
    return m;
  }
  const Linear L = center_model(co, k, box, h);
  // Only the Frenet frame's turn is left to the vertices: s1' += c u_d y1,
  // y1' -= c u_d s1, frozen over the period (its variation is in w).
  m.param_names = {"a_u", "a_r", "speed", "curvature"};
  m.params = {co.a_u, co.a_r, box.speed, {-box.curvature, box.curvature}};
  m.nominal = {L.a_u, L.a_r, L.V, 0.0};
  m.step = [L, h](const std::vector<double>& p, Eigen::MatrixXd& A, Eigen::MatrixXd& E) {
    const double fu = p[0] / L.a_u - 1, fr = p[1] / L.a_r - 1;
    A = L.A + fu * L.A_force + fr * L.A_torque;
    E = (L.E + fu * L.E_force + fr * L.E_torque).leftCols(kNoise);
    A(xS1, xY1) += h * p[3] * p[2];
    A(xY1, xS1) -= h * p[3] * p[2];
  };
  m.force_row = Eigen::RowVectorXd::Zero(kX);
  m.force_row(xS1) = k.k1, m.force_row(xDu) = k.k2;
  m.force_noise = Eigen::RowVectorXd::Zero(kNoise);
  m.force_noise(nS1) = k.k1, m.force_noise(nDu) = k.k2;
  m.torque_row = Eigen::RowVectorXd::Zero(kX);
  m.torque_row(xY1) = k.k3, m.torque_row(xPsi) = k.k4, m.torque_row(xDr) = k.k5;
  m.torque_noise = Eigen::RowVectorXd::Zero(kNoise);
  m.torque_noise(nY1) = k.k3, m.torque_noise(nPsi) = k.k4, m.torque_noise(nDr) = k.k5;
  m.torque_noise(nCurvature) = k.k5;
  m.force_sat = g.saturation.force;
  m.torque_sat = g.saturation.torque;
  m.limits = {{xS1, k.s1_limit - n.s1}, {xY1, k.y1_limit - n.y1}};
  m.subsystems = {2, 5};
  m.cuts = {1, 1, 1, 9};  // the curvature: constant along each arc of a path
  // The sway's slow mode (0.3 1/s) and the feedforward's memory make the
  // powers of A transient for long: lifted steps of 100 periods and more
  // keep |A^N| small, so the set at the lifted steps is close to the offset.
  m.lifts = {100, 200, 400};
  const control::Saturation sat = g.saturation;
  const double max_speed = box.nominal.max_speed;
  const Eigen::VectorXd noise = m.noise;
  m.feedback_slack = [co, L, box, k, sat, noise](const Eigen::VectorXd& e) {
    const Linearization d = linearization(co, box, L.V, k, sat, noise, e);
    return Eigen::Vector2d(0, std::abs(k.k4) * d.psi + std::abs(k.k5) * d.beta_rate);
  };
  m.output_slack = [co, L, box, k, sat, noise](const Eigen::VectorXd& e) {
    const Linearization d = linearization(co, box, L.V, k, sat, noise, e);
    Eigen::VectorXd out = Eigen::VectorXd::Zero(kX);
    out(xPsi) = d.psi;
    out(xDr) = d.beta_rate;  // the law's dr also carries the constant: its bound is in the noise
    return out;
  };
  m.remainder = [co, L, box, h, k, sat, noise, max_speed](const Eigen::VectorXd& e) -> Eigen::VectorXd {
    const Eigen::VectorXd bad = Eigen::VectorXd::Constant(kX, kInf);
    const double V = L.V, cV = box.curvature * box.speed.hi, dV = deviation(box.speed, V);
    const double v_eq = co.sway_ratio.hi * cV;
    // At the sample (v: the departure from the turn's sway).
    const double v = e(xV), du = e(xDu);
    const double pe = e(xPsi) + v / V;
    const double rt = (e(xDr) + co.hat_q_v * v) / (1 - co.hat_q_r);
    const double u_lo = box.speed.lo - du, u_hi = box.speed.hi + du;
    // The side-slip is the paper's only above kSlipFadeTo (the law fades it out near rest).
    if (u_lo < control::kSlipFadeTo) return bad;
    const Linearization d = linearization(co, box, V, k, sat, noise, e);
    const double F = d.F;
    // The law's top-speed clamp must stay inactive.
    if (F > co.hat_m_u * (max_speed - u_hi) / h) return bad;
    const double G = std::min(sat.torque, std::abs(k.k3) * (e(xY1) + noise(nY1)) +
                                              std::abs(k.k4) * (e(xPsi) + noise(nPsi) + d.psi) +
                                              std::abs(k.k5) * (e(xDr) + noise(nDr) + noise(nCurvature) + d.beta_rate));
    const double beta_ddot = (e(xJ) + d.beta_rate) / h;
    const double G_h = G + co.hat_m_r * beta_ddot;

    // Inside the period: absolute bounds of z (env) and of its change (moved),
    // a monotone fixed point with the rates w.
    Eigen::VectorXd z0 = Eigen::VectorXd::Zero(kZ);
    z0 << e(xS1), du, e(xY1), pe, v, rt, F, G_h, du, rt, v;
    const Eigen::VectorXd free_env = L.exp_abs * z0, free_moved = free_env - z0;
    Eigen::VectorXd w = Eigen::VectorXd::Zero(kRt + 1), env, moved;
    bool settled = false;
    for (int it = 0; it < 200 && !settled; ++it) {
      const Eigen::VectorXd spread = L.int_abs * w;
      env = free_env.head(kRt + 1) + spread;
      moved = free_moved.head(kRt + 1) + spread;
      const double ui_lo = box.speed.lo - env(kDu), ui_hi = box.speed.hi + env(kDu);
      if (ui_lo < control::kSlipFadeTo) return bad;
      const double dvi = env(kV), vi = dvi + v_eq, ri = env(kRt) + cV;  // vi, ri: |v|, |r|
      // The Frenet heading error, side-slip included: pe + atan(v / u) - atan(v_eq / u_d).
      const double psi = env(kPe) + dvi / ui_lo + v_eq * env(kDu) / (ui_lo * box.speed.lo);
      if (psi > 0.5) return bad;                // the small-angle bounds below assume it
      const double vt = std::hypot(ui_hi, vi);
      const Interval u{ui_lo, ui_hi}, u2{2 * ui_lo, 2 * ui_hi};
      Eigen::VectorXd next(kRt + 1);
      next(kS1) = vi * vi / (2 * ui_lo) + vt * psi * psi / 2 + cV * moved(kY1);
      next(kDu) = co.a_u.hi * (co.dX_uu * ui_hi * ui_hi + co.dX_vv * vi * vi) +
                  deviation(product(product(co.a_u, co.x_uu), u2), L.kappa_u) * moved(kDu) +
                  co.a_u.hi * magnitude(co.x_vv) * 2 * vi * moved(kV);
      // v_t sin psi against V pe + v: (v_t - V) psi, V (sin psi - psi), V (psi - pe - v / V).
      const double lin_psi = std::pow(vi / ui_lo, 3) / 3 + std::pow(v_eq / box.speed.lo, 3) / 3 +
                             vi * env(kDu) / (ui_lo * box.speed.lo) + dvi * dV / (box.speed.lo * V);
      next(kY1) = (dV + env(kDu) + vi * vi / (2 * ui_lo)) * psi + V * std::pow(psi, 3) / 6 + V * lin_psi +
                  cV * moved(kS1);
      next(kPe) = 0;
      // The turn's own forcing, -u (q_r c u_d + q_v v_eq), is zero.
      next(kV) = deviation(product(u, co.q_r), V * L.q_r) * env(kRt) + deviation(product(u, co.q_v), V * L.q_v) * dvi +
                 co.q_vv.hi * vi * vi;
      next(kRt) = co.a_r.hi * (co.dN_uv * ui_hi * vi + co.dN_vv * vi * vi + co.dN_ur * ui_hi * ri) +
                  deviation(product(product(co.a_r, co.n_ur), u), L.rho_r) * moved(kRt) +
                  co.a_r.hi * magnitude(co.n_ur) * ri * moved(kDu) +
                  deviation(product(product(co.a_r, co.n_uv), u), L.rho_v) * moved(kV) +
                  co.a_r.hi * magnitude(co.n_uv) * vi * moved(kDu) + co.a_r.hi * magnitude(co.n_vv) * 2 * vi * moved(kV);
      if (!next.allFinite() || next.maxCoeff() > 1e6) return bad;
      settled = (next - w).cwiseAbs().maxCoeff() <= 1e-14 * std::max(1e-6, next.maxCoeff());
      w = next;
    }
    if (!settled) return bad;
    // The linearization errors act at the sample, like measurement errors.
    return Eigen::VectorXd(L.Q_abs * (L.int_abs * w) + L.to_beta_rate * d.beta_rate + L.to_psi * d.psi);
  };
  return m;
}

}  // namespace shoal::design
