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

#include "control/formation.h"
#include "control/path_following.h"
#include "design/coefficients.h"
#include "design/laws.h"

namespace shoal::design {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Indices of z and of the held values in the continuous model: the force,
// the torque, the sample values the damping acts against, and the target's
// speed above the nominal (avoidance: the leader's error and gamma ds).
enum Z : int { kS1, kDu, kY1, kPe, kV, kRt, kF, kGh, kDuK, kRtK, kVK, kTs, kZ };
constexpr int kMoving = kRt + 1;  // the states that move inside the period

// Law-state coordinates x = (s1, du, y1, psi, dr, v, j[, ds]): psi = pe + v /
// V, dr = (1 - q_r) rt - q_v v (the law's dr without its constant), j the
// law's beta'' estimate times h, i.e. its linearized beta' now less the one
// it kept from the last sample; ds (avoidance) the distance error. The model
// is built with m, the kept beta', in j's place (xM), then changed to j: the
// feedforward -m_r j / h is large only when j is, where |beta'| + |m| would
// count both in full.
enum X : int { xS1, xDu, xY1, xPsi, xDr, xV, xM, xDs, xJ = xM };
// Inputs at the sample: the five measurement errors, the curvature's
// constant in the law's dr, for avoidance the leader's speed error and the
// distance's measurement error (the noise of the model); then what the
// linearized state leaves out of the law's beta' and psi (state-dependent:
// in the remainder).
enum N : int { nS1, nDu, nY1, nPsi, nDr, nCurvature, nLeader, nDistance };

// What avoidance in formation adds to path following: the distance error ds
// (ds' = -geo (u - u_l)), the target paced at u_l + gamma ds, and k6 ds in
// the surge feedback.
struct Variant {
  bool distance = false;
  double gamma = 0, k6 = 0;
  int nx() const { return distance ? xDs + 1 : xM + 1; }
  int noise() const { return distance ? nDistance + 1 : nCurvature + 1; }
  int beta_rate() const { return noise(); }  // the two linearization errors' columns
  int psi_lin() const { return noise() + 1; }
  int inputs() const { return noise() + 2; }
};

struct Linear {
  Variant var;
  double V = 0;                       // speed at the center
  double a_u = 0, a_r = 0, kappa_u = 0, rho_r = 0, rho_v = 0, q_r = 0, q_v = 0;
  Eigen::MatrixXd Z, Z_abs, exp_abs;  // kZ x kZ: the continuous model, |Z|, e^(|Z| h)
  Eigen::MatrixXd int_abs;            // kMoving square: integral over [0, h] of e^(|Z_zz| s)
  Eigen::MatrixXd A, E;               // nx x nx, nx x inputs: the period's map at the center, no coupling
  // Their parts through the input gains a_u (the force) and a_r (the held
  // torque), at the center: the map is affine in each gain (the inputs'
  // columns of the exponential are linear in them), so those two are box
  // parameters, and the law's large feedforward keeps its correlation with
  // the state it is computed from.
  Eigen::MatrixXd A_force, E_force, A_torque, E_torque;
  // Avoidance: the follower's cross-track error moves the distance the law
  // measures by sight y1 (sight = L / s, the line of sight's sine, a box
  // parameter of its own): A's part per unit sight, and its force share.
  Eigen::MatrixXd A_sight, A_sight_force;
  // |E| columns of the two linearization errors and (avoidance) of the distance's error.
  Eigen::VectorXd to_beta_rate, to_psi, to_distance;
  Eigen::MatrixXd Q_abs;              // |z -> x| for the remainder (nx x kMoving, in the j coordinates)

  // The period's map at parameters p (a_u, a_r, speed, curvature or geometry).
  void at(const std::vector<double>& p, double h, Eigen::MatrixXd& Ap, Eigen::MatrixXd& Ep) const {
    const double fu = p[0] / a_u - 1, fr = p[1] / a_r - 1;
    Ap = A + fu * A_force + fr * A_torque;
    if (var.distance) Ap += p[4] * (A_sight + fu * A_sight_force);
    Ep = (E + fu * E_force + fr * E_torque).leftCols(var.noise());
    if (!var.distance) {
      // The Frenet frame's turn: s1' += c u_d y1, y1' -= c u_d s1, frozen over the period.
      Ap(xS1, xY1) += h * p[3] * p[2];
      Ap(xY1, xS1) -= h * p[3] * p[2];
      return;
    }
    // ds' = -geo (u - u_l) and s1' = u - u_l - gamma (ds_k + n_ds + sight
    // y1_k): the distance moves by -geo times s1's change plus h gamma (ds_k
    // + n_ds + sight y1_k), exactly, with s1's row at these parameters.
    // (The target's speed also has gamma sight y1.)
    const double geo = p[3], sight = p[4];
    Ap.row(xDs) = Eigen::RowVectorXd::Unit(var.nx(), xDs) -
                  geo * (Ap.row(xS1) - Eigen::RowVectorXd::Unit(var.nx(), xS1) +
                         h * var.gamma * Eigen::RowVectorXd::Unit(var.nx(), xDs) +
                         h * var.gamma * sight * Eigen::RowVectorXd::Unit(var.nx(), xY1));
    Ep.row(xDs) = -geo * (Ep.row(xS1) + h * var.gamma * Eigen::RowVectorXd::Unit(var.noise(), nDistance));
  }
};

Linear center_model(const Coefficients& k, const control::PathFollowingGains& g, const UncertaintyBox& box, double h,
                    const Variant& var) {
  Linear L;
  L.var = var;
  const int nx = var.nx(), ni = var.inputs();
  L.V = box.speed.mid();
  L.a_u = k.a_u.mid(), L.a_r = k.a_r.mid(), L.q_r = k.q_r.mid(), L.q_v = k.q_v.mid();
  L.kappa_u = L.a_u * k.x_uu.mid() * 2 * L.V;
  L.rho_r = L.a_r * k.n_ur.mid() * L.V;
  L.rho_v = L.a_r * k.n_uv.mid() * L.V;
  Eigen::MatrixXd& Z = L.Z;
  Z = Eigen::MatrixXd::Zero(kZ, kZ);
  Z(kS1, kDu) = 1, Z(kS1, kTs) = -1;
  Z(kDu, kF) = L.a_u, Z(kDu, kDu) = -L.kappa_u, Z(kDu, kDuK) = L.kappa_u;
  Z(kY1, kPe) = L.V, Z(kY1, kV) = 1;
  Z(kPe, kRt) = 1;
  Z(kV, kRt) = -L.V * L.q_r, Z(kV, kV) = -L.V * L.q_v;
  Z(kRt, kGh) = L.a_r, Z(kRt, kRt) = -L.rho_r, Z(kRt, kRtK) = L.rho_r, Z(kRt, kV) = -L.rho_v, Z(kRt, kVK) = L.rho_v;
  const Eigen::MatrixXd Phi_all = (Z * h).exp();
  // |Z| bounds the true plant's motion inside the period: the input gains
  // at the box's top, and the Frenet frame's coupling c u_d (frozen in A).
  L.Z_abs = Z.cwiseAbs();
  L.Z_abs(kDu, kF) = k.a_u.hi, L.Z_abs(kRt, kGh) = k.a_r.hi;
  L.Z_abs(kS1, kY1) = L.Z_abs(kY1, kS1) = box.curvature * box.speed.hi;
  L.exp_abs = (L.Z_abs * h).exp();
  {
    Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(2 * kMoving, 2 * kMoving);
    aug.topLeftCorner(kMoving, kMoving) = L.Z_abs.topLeftCorner(kMoving, kMoving);
    aug.topRightCorner(kMoving, kMoving).setIdentity();
    L.int_abs = (aug * h).exp().topRightCorner(kMoving, kMoving);
  }
  // x -> z at the sample, z -> x after the period.
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(kMoving, nx), Q = Eigen::MatrixXd::Zero(kMoving, kMoving);
  P(kS1, xS1) = P(kDu, xDu) = P(kY1, xY1) = P(kV, xV) = 1;
  P(kPe, xPsi) = 1, P(kPe, xV) = -1 / L.V;
  P(kRt, xDr) = 1 / (1 - k.hat_q_r), P(kRt, xV) = k.hat_q_v / (1 - k.hat_q_r);
  Q(xS1, kS1) = Q(xDu, kDu) = Q(xY1, kY1) = Q(xV, kV) = 1;
  Q(xPsi, kPe) = 1, Q(xPsi, kV) = 1 / L.V;
  Q(xDr, kRt) = 1 - k.hat_q_r, Q(xDr, kV) = -k.hat_q_v;

  // The law's linearized beta' at the sample, and the held values.
  const Eigen::RowVectorXd beta_rate = -k.hat_q_r * P.row(kRt) - k.hat_q_v * Eigen::RowVectorXd::Unit(nx, xV);
  Eigen::MatrixXd Ux = Eigen::MatrixXd::Zero(kZ - kF, nx), Un = Eigen::MatrixXd::Zero(kZ - kF, ni);
  Ux(0, xS1) = g.k1, Ux(0, xDu) = g.k2;
  Un(0, nS1) = g.k1, Un(0, nDu) = g.k2;
  // G_h = G_s - m_r beta''_hat, beta''_hat = (beta' + delta - m) / h.
  Ux(1, xY1) = g.k3, Ux(1, xPsi) = g.k4, Ux(1, xDr) = g.k5;
  Ux.row(1) -= k.hat_m_r / h * (beta_rate - Eigen::RowVectorXd::Unit(nx, xM));
  Un(1, nY1) = g.k3, Un(1, nPsi) = g.k4, Un(1, nDr) = g.k5;
  Un(1, var.beta_rate()) = g.k5 - k.hat_m_r / h, Un(1, nCurvature) = g.k5, Un(1, var.psi_lin()) = g.k4;
  Ux.row(2) = P.row(kDu), Ux.row(3) = P.row(kRt), Ux.row(4) = P.row(kV);
  if (var.distance) {
    // The law's du is u less its target's speed u_l + gamma (ds + n_ds), so
    // F = k1 s1 + k2 (du - dl - gamma (ds + n_ds)) + k6 (ds + n_ds), with du
    // = u - V and dl the leader's speed error; the target runs gamma (ds +
    // n_ds) + dl faster than V.
    const double k_ds = var.k6 - g.k2 * var.gamma;
    Ux(0, xDs) = k_ds, Un(0, nLeader) = -g.k2, Un(0, nDistance) = k_ds;
    Ux(5, xDs) = var.gamma, Un(5, nLeader) = 1, Un(5, nDistance) = var.gamma;
  }
  const Eigen::MatrixXd Phi = Phi_all.topLeftCorner(kMoving, kMoving), Gam = Phi_all.block(0, kF, kMoving, kZ - kF);
  // Per unit sight: k_ds y1 in the force, gamma y1 in the target's speed.
  Eigen::MatrixXd Ux_sight = Eigen::MatrixXd::Zero(kZ - kF, nx);
  if (var.distance) {
    Ux_sight(0, xY1) = var.k6 - g.k2 * var.gamma;
    Ux_sight(5, xY1) = var.gamma;
  }
  L.A = Eigen::MatrixXd::Zero(nx, nx);
  L.E = Eigen::MatrixXd::Zero(nx, ni);
  L.A.topRows(kMoving) = Q * (Phi * P + Gam * Ux);
  L.E.topRows(kMoving) = Q * Gam * Un;
  L.A.row(xM) = beta_rate;
  L.E(xM, var.beta_rate()) = 1;
  L.A_force = L.A_torque = Eigen::MatrixXd::Zero(nx, nx);
  L.E_force = L.E_torque = Eigen::MatrixXd::Zero(nx, ni);
  L.A_force.topRows(kMoving) = Q * Gam.col(0) * Ux.row(0);
  L.E_force.topRows(kMoving) = Q * Gam.col(0) * Un.row(0);
  L.A_torque.topRows(kMoving) = Q * Gam.col(1) * Ux.row(1);
  L.A_sight = L.A_sight_force = Eigen::MatrixXd::Zero(nx, nx);
  L.A_sight.topRows(kMoving) = Q * Gam * Ux_sight;
  L.A_sight_force.topRows(kMoving) = Q * Gam.col(0) * Ux_sight.row(0);
  L.E_torque.topRows(kMoving) = Q * Gam.col(1) * Un.row(1);
  // m -> j = beta'(x) - m.
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(nx, nx);
  S.row(xJ) = beta_rate - Eigen::RowVectorXd::Unit(nx, xM);
  const Eigen::MatrixXd S_inv = S.inverse();
  for (Eigen::MatrixXd* a : {&L.A, &L.A_force, &L.A_torque, &L.A_sight, &L.A_sight_force}) *a = S * *a * S_inv;
  for (Eigen::MatrixXd* e : {&L.E, &L.E_force, &L.E_torque}) *e = S * *e;
  Eigen::MatrixXd Qx = Eigen::MatrixXd::Zero(nx, kMoving);
  Qx.topRows(kMoving) = Q;
  L.Q_abs = (S * Qx).cwiseAbs();
  // The state-dependent errors' columns, entry-wise largest over the input
  // gains' vertices, with the distance row they move too (largest at geo's top).
  Eigen::MatrixXd E_abs = Eigen::MatrixXd::Zero(nx, ni);
  for (double au : {k.a_u.lo, k.a_u.hi})
    for (double ar : {k.a_r.lo, k.a_r.hi}) {
      Eigen::MatrixXd Ev = L.E + (au / L.a_u - 1) * L.E_force + (ar / L.a_r - 1) * L.E_torque;
      if (var.distance)
        Ev.row(xDs) = -box.avoidance_geometry.hi *
                      (Ev.row(xS1) + h * var.gamma * Eigen::RowVectorXd::Unit(ni, nDistance));
      E_abs = E_abs.cwiseMax(Ev.cwiseAbs());
    }
  L.to_distance = var.distance ? Eigen::VectorXd(E_abs.col(nDistance)) : Eigen::VectorXd::Zero(nx);
  L.to_beta_rate = E_abs.col(var.beta_rate());
  L.to_psi = E_abs.col(var.psi_lin());
  return L;
}

// What the linearized state leaves out of the law's psi (atan(v / u)
// against v / V) and of its beta' ((u v' - v u') / (u^2 + v^2) against
// -q_r r - q_v v), for |e| <= e and a force bound F: state-dependent
// measurement errors.
struct Linearization {
  double psi = 0, beta_rate = 0;
};
Linearization linearization(const Coefficients& co, const UncertaintyBox& box, double V, double F,
                            const Eigen::VectorXd& e) {
  Linearization out;
  const double cV = box.curvature * box.speed.hi, v_eq = co.sway_ratio.hi * cV;
  const double dv = e(xV), v = dv + v_eq, du = e(xDu), dV = deviation(box.speed, V);
  const double rt = (e(xDr) + co.hat_q_v * dv) / (1 - co.hat_q_r), r_abs = rt + cV;
  const double u_lo = std::max(box.speed.lo - du, 1e-3), u_hi = box.speed.hi + du;
  // atan(v / u) - atan(v_eq / u_d) - dv / V
  out.psi = std::pow(v / u_lo, 3) / 3 + std::pow(v_eq / box.speed.lo, 3) / 3 + v * du / (u_lo * box.speed.lo) +
            dv * dV / (box.speed.lo * V);
  // u' from the force the law held before and the drag it cancels now.
  // This uses the last period's force and states, so it needs |e_k-1| <=
  // e too: true along the invariance induction, and at the first sample of
  // a run resumed with the feedforward as its held force (verify).
  const double u_dot = (F + 4 * co.hat_x_uu * u_hi * du + 4 * co.hat_x_vv * v * dv) / co.hat_m_u;
  out.beta_rate = co.hat_q_vv * v * v / u_lo + (co.hat_q_r * r_abs + co.hat_q_v * v) * v * v / (u_lo * u_lo) +
                  v * u_dot / (u_lo * u_lo);
  return out;
}

// For avoidance: the leader's errors (its certificate) and how fast its
// speed error moves.
struct LeaderTerms {
  double du = 0, psi = 0, y1 = 0, v = 0, du_rate = 0;
  double psi_rate = 0;  // its course error's rate bound over a period (leader_course_drift)
};

// Avoidance: ds is the distance error's part through the along-lane offset
// (ds' = -geo (u - u_l)); the follower's cross-track error adds sight y1
// (in the linear part), the leader's at most sight |y1_l|, and the
// distance's curvature in the offsets their squares over 2 s. What the
// linear part leaves out is a state-dependent error of the distance the law
// measures.
double lateral_error(const Eigen::VectorXd& e, const LeaderTerms& leader, double sight, double geo_lo, double s_min) {
  const double lateral = e(xY1) + leader.y1, along = e(xDs) / geo_lo;
  return sight * leader.y1 + (along * along + lateral * lateral) / (2 * s_min);
}

// The model of path following (var.distance false) or avoidance in
// formation (true), on `box` (avoidance: straight parallel paths, the box's
// curvature taken as 0 by the caller).
SampledModel sway_model(const control::Gains& g, const UncertaintyBox& box, const Variant& var,
                        const LeaderTerms& leader) {
  SampledModel m;
  const int nx = var.nx(), nn = var.noise();
  m.law = var.distance ? Law::avoidance : Law::path_following;
  m.states = {"s1", "du", "y1", "psi", "dr", "v", "beta_step"};
  if (var.distance) m.states.push_back("ds");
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
  m.noise = Eigen::VectorXd(nn);
  m.noise.head(nCurvature + 1) << n.s1, n.du, n.y1, n.psi, n.dr, curvature_bias;
  if (var.distance) m.noise.tail(2) << leader.du, n.distance;
  if (!co.usable()) {
    // Nothing to certify: an undamped sway or yaw (or drag of the wrong
    // sign) in the box. The model is then a unit map that never contracts.
    m.step = [nx, nn](const std::vector<double>&, Eigen::MatrixXd& A, Eigen::MatrixXd& E) {
      A = Eigen::MatrixXd::Identity(nx, nx);
      E = Eigen::MatrixXd::Zero(nx, nn);
    };
    m.remainder = [nx](const Eigen::VectorXd&) { return Eigen::VectorXd::Constant(nx, kInf); };
    m.force_row = m.torque_row = Eigen::RowVectorXd::Zero(nx);
    m.force_noise = m.torque_noise = Eigen::RowVectorXd::Zero(nn);
    return m;
  }
  const Linear L = center_model(co, k, box, h, var);
  if (var.distance) {
    // geo and sight = sqrt(1 - geo^2) as two parameters (a box around the
    // circle arc: every geometric pair is in it).
    const Interval geo = box.avoidance_geometry;
    const Interval sight{std::sqrt(1 - geo.hi * geo.hi), std::sqrt(1 - geo.lo * geo.lo)};
    m.param_names = {"a_u", "a_r", "speed", "geometry", "sight"};
    m.params = {co.a_u, co.a_r, box.speed, geo, sight};
    m.nominal = {L.a_u, L.a_r, L.V, geo.mid(), std::sqrt(1 - geo.mid() * geo.mid())};
  } else {
    m.param_names = {"a_u", "a_r", "speed", "curvature"};
    m.params = {co.a_u, co.a_r, box.speed, {-box.curvature, box.curvature}};
    m.nominal = {L.a_u, L.a_r, L.V, 0.0};
  }
  m.step = [L, h](const std::vector<double>& p, Eigen::MatrixXd& A, Eigen::MatrixXd& E) { L.at(p, h, A, E); };
  const double k_ds = var.k6 - k.k2 * var.gamma;
  m.force_row = Eigen::RowVectorXd::Zero(nx);
  m.force_row(xS1) = k.k1, m.force_row(xDu) = k.k2;
  m.force_noise = Eigen::RowVectorXd::Zero(nn);
  m.force_noise(nS1) = k.k1, m.force_noise(nDu) = k.k2;
  if (var.distance) m.force_row(xDs) = k_ds, m.force_noise(nLeader) = -k.k2, m.force_noise(nDistance) = k_ds;
  m.torque_row = Eigen::RowVectorXd::Zero(nx);
  m.torque_row(xY1) = k.k3, m.torque_row(xPsi) = k.k4, m.torque_row(xDr) = k.k5;
  m.torque_noise = Eigen::RowVectorXd::Zero(nn);
  m.torque_noise(nY1) = k.k3, m.torque_noise(nPsi) = k.k4, m.torque_noise(nDr) = k.k5;
  m.torque_noise(nCurvature) = k.k5;
  m.force_sat = g.saturation.force;
  m.torque_sat = g.saturation.torque;
  m.limits = {{xS1, k.s1_limit - n.s1}, {xY1, k.y1_limit - n.y1}};
  if (var.distance) {
    // Inside the set: k6's saturation at ds_limit and the target's speed
    // clamps inactive (at most max_extra_speed above the leader, at least
    // half its speed, never above the vehicle's top speed).
    const double gamma = std::max(var.gamma, 1e-9);
    const double upper = (g.gathering.max_extra_speed - leader.du) / gamma;
    const double lower = 0.5 * (box.speed.lo - leader.du) / gamma;
    const double top = (box.nominal.max_speed - box.speed.hi - leader.du) / gamma;
    m.limits.push_back({xDs, std::min({k.ds_limit, upper, lower, top}) - n.distance});
  }
  m.subsystems = var.distance ? std::vector<int>{2, 5, 1} : std::vector<int>{2, 5};
  // The curvature (path following): constant along each arc of a path.
  m.cuts = var.distance ? std::vector<int>{1, 1, 1, 1, 1} : std::vector<int>{1, 1, 1, 9};
  // The sway's slow mode (0.3 1/s) and the feedforward's memory make the
  // powers of A transient for long: lifted steps of 100 periods and more
  // keep |A^N| small, so the set at the lifted steps is close to the offset.
  m.lifts = {100, 200, 400};
  // And the window form over 100 periods: no transient between lifted steps
  // in its bound, entered within a few hundred seconds (design/window.cpp).
  m.window_lifts = {100};
  const control::Saturation sat = g.saturation;
  const double max_speed = box.nominal.max_speed;
  const Eigen::VectorXd noise = m.noise;
  const Eigen::RowVectorXd f_row = m.force_row.cwiseAbs(), f_noise = m.force_noise.cwiseAbs();
  const double geo_hi = box.avoidance_geometry.hi, geo_lo = box.avoidance_geometry.lo;
  const double sight = std::sqrt(std::max(0.0, 1 - geo_lo * geo_lo));
  const double s_min = control::Slot::left().distance - k.ds_limit;
  auto lateral = [var, leader, sight, geo_lo, s_min](const Eigen::VectorXd& e) {
    return var.distance ? lateral_error(e, leader, sight, geo_lo, s_min) : 0.0;
  };
  const double sight_y1 = var.distance ? sight : 0.0;  // the largest sight on the follower's y1
  auto force = [sat, f_row, f_noise, noise, lateral, k_ds, sight_y1](const Eigen::VectorXd& e) {
    return std::min(sat.force,
                    f_row.dot(e) + f_noise.dot(noise) + std::abs(k_ds) * (sight_y1 * e(xY1) + lateral(e)));
  };
  m.feedback_slack = [co, L, box, k, force, lateral, k_ds, sight_y1](const Eigen::VectorXd& e) {
    const Linearization d = linearization(co, box, L.V, force(e), e);
    // (The force row leaves sight y1 out: its coefficient is a parameter.)
    return Eigen::Vector2d(std::abs(k_ds) * (sight_y1 * e(xY1) + lateral(e)),
                           std::abs(k.k4) * d.psi + std::abs(k.k5) * d.beta_rate);
  };
  m.output_slack = [co, L, box, force, lateral, var, nx, noise](const Eigen::VectorXd& e) {
    const Linearization d = linearization(co, box, L.V, force(e), e);
    Eigen::VectorXd out = Eigen::VectorXd::Zero(nx);
    out(xPsi) = d.psi;
    out(xDr) = d.beta_rate + noise(nCurvature);  // the law's dr also carries the constant
    if (var.distance) out(xDs) = lateral(e);
    return out;
  };
  m.remainder = [co, L, box, h, k, sat, noise, max_speed, force, lateral, var, leader, geo_hi, sight_y1,
                 nx](const Eigen::VectorXd& e) -> Eigen::VectorXd {
    const Eigen::VectorXd bad = Eigen::VectorXd::Constant(nx, kInf);
    const double V = L.V, cV = box.curvature * box.speed.hi, dV = deviation(box.speed, V);
    const double v_eq = co.sway_ratio.hi * cV;
    // At the sample (v: the departure from the turn's sway).
    const double v = e(xV), du = e(xDu);
    const double pe = e(xPsi) + v / V;
    const double rt = (e(xDr) + co.hat_q_v * v) / (1 - co.hat_q_r);
    const double u_lo = box.speed.lo - du, u_hi = box.speed.hi + du;
    // The side-slip is the paper's only above kSlipFadeTo (the law fades it out near rest).
    if (u_lo < control::kSlipFadeTo) return bad;
    const double F = force(e);
    const Linearization d = linearization(co, box, V, F, e);
    // The law's top-speed clamp (and, on a detour, its forward-only clamp) must stay inactive.
    if (F > co.hat_m_u * (max_speed - u_hi) / h || F > co.hat_m_u * u_lo / h) return bad;
    const double G = std::min(sat.torque, std::abs(k.k3) * (e(xY1) + noise(nY1)) +
                                              std::abs(k.k4) * (e(xPsi) + noise(nPsi) + d.psi) +
                                              std::abs(k.k5) * (e(xDr) + noise(nDr) + noise(nCurvature) + d.beta_rate));
    const double beta_ddot = (e(xJ) + d.beta_rate) / h;
    const double G_h = G + co.hat_m_r * beta_ddot;
    const double ds_error = lateral(e);
    const double ts =
        var.distance ? leader.du + var.gamma * (e(xDs) + noise(nDistance) + sight_y1 * e(xY1) + ds_error) : 0.0;

    // Inside the period: absolute bounds of z (env) and of its change (moved),
    // a monotone fixed point with the rates w.
    Eigen::VectorXd z0 = Eigen::VectorXd::Zero(kZ);
    z0 << e(xS1), du, e(xY1), pe, v, rt, F, G_h, du, rt, v, ts;
    const Eigen::VectorXd free_env = L.exp_abs * z0, free_moved = free_env - z0;
    Eigen::VectorXd env, moved;
    double psi = 0;
    // The rates w' = R(w) for rates w inside the period; false outside the
    // region the bounds assume.
    auto rates = [&](const Eigen::VectorXd& w, Eigen::VectorXd& next) {
      const Eigen::VectorXd spread = L.int_abs * w;
      env = free_env.head(kMoving) + spread;
      moved = free_moved.head(kMoving) + spread;
      const double ui_lo = box.speed.lo - env(kDu), ui_hi = box.speed.hi + env(kDu);
      if (ui_lo < control::kSlipFadeTo) return false;
      const double dvi = env(kV), vi = dvi + v_eq, ri = env(kRt) + cV;  // vi, ri: |v|, |r|
      // The Frenet heading error, side-slip included: pe + atan(v / u) - atan(v_eq / u_d).
      psi = env(kPe) + dvi / ui_lo + v_eq * env(kDu) / (ui_lo * box.speed.lo);
      if (psi > 0.5) return false;  // the small-angle bounds below assume it
      const double vt = std::hypot(ui_hi, vi);
      const Interval u{ui_lo, ui_hi}, u2{2 * ui_lo, 2 * ui_hi};
      next.resize(kMoving);
      next(kS1) = vi * vi / (2 * ui_lo) + vt * psi * psi / 2 + cV * moved(kY1);
      // Avoidance: the target's pace is the leader's progress along the lane,
      // hypot(u_l, v_l) cos(its course error), against u_l.
      if (var.distance) {
        const double psi_l = leader.psi + h * leader.psi_rate, u_l = box.speed.hi + leader.du;
        next(kS1) += u_l * psi_l * psi_l / 2 + leader.v * leader.v / (2 * (box.speed.lo - leader.du));
      }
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
      next(kRt) = yaw_rate_rest(co, u, vi, ri, moved(kDu), moved(kV), moved(kRt), L.rho_r, L.rho_v);
      return next.allFinite() && next.maxCoeff() <= 1e6;
    };
    Eigen::VectorXd w;
    if (!verified_rates(rates, kMoving, w)) return bad;
    Eigen::VectorXd out = Eigen::VectorXd::Zero(nx);
    const Eigen::VectorXd moved_by_w = L.int_abs * w;
    out = L.Q_abs * moved_by_w;
    if (var.distance) {
      // ds' + geo (u - u_l): the courses' cosines along the lane, the
      // leader's speed error moving inside the period; and u's own
      // remainder, which the exact ds row (through s1) does not see.
      const double ui_hi = box.speed.hi + env(kDu) + leader.du;
      // (The along-lane speeds are v_t cos: the sways' v^2 / 2u too.)
      const double psi_l = leader.psi + h * leader.psi_rate, vi = env(kV);
      const double rate = ui_hi * (psi * psi + psi_l * psi_l) / 2 + vi * vi / (2 * (box.speed.lo - env(kDu))) +
                          leader.v * leader.v / (2 * (box.speed.lo - leader.du)) + geo_hi * leader.du_rate * h;
      out(xDs) += h * rate + geo_hi * h * moved_by_w(kDu);
    }
    // The linearization errors act at the sample, like measurement errors.
    return Eigen::VectorXd(out + L.to_beta_rate * d.beta_rate + L.to_psi * d.psi + L.to_distance * ds_error);
  };
  return m;
}

}  // namespace

SampledModel path_following_model(const control::Gains& g, const UncertaintyBox& box) {
  return sway_model(g, box, Variant{}, LeaderTerms{});
}

SampledModel avoidance_model(const control::Gains& g, const UncertaintyBox& box, const LawCertificate& leader) {
  // Straight parallel paths: the follower's detour leg beside the leader's lane.
  UncertaintyBox straight = box;
  straight.curvature = 0;
  Variant var;
  var.distance = true;
  var.gamma = g.path_following.pace_gain;
  var.k6 = g.path_following.k6;
  LeaderTerms lt;
  if (leader.valid) {
    // At every sample from t = 0 (a window certificate's transient bounds).
    lt.du = leader.bound_from_start("du");
    lt.psi = leader.bound_from_start("psi");
    lt.y1 = leader.bound_from_start("y1");
    lt.v = leader.bound_from_start("v");
    // The leader's speed error moves by its feedback force, the drag
    // mismatch, and the drag's own change inside the period (against the
    // feedforward held from the sample): u' <= a (F + mismatch + 4 |X_vv|
    // v^2 + 2 |X_uu| u h u'), solved for u'.
    const Coefficients co(box);
    const double u = box.speed.hi + lt.du;
    // Its course rate, over the period (bounded at the samples by its dr).
    lt.psi_rate = leader_course_drift(co, u, leader.bound_from_start("dr"), lt.v, leader.bound_from_start("beta_step"),
                                      leader.applied_torque_share() * g.saturation.torque, g.h);
    const double drag = co.a_u.hi * magnitude(co.x_uu) * 2 * u * g.h;
    lt.du_rate = drag < 1 ? co.a_u.hi *
                                (leader.applied_force_share() * g.saturation.force + co.dX_uu * u * u + co.dX_vv * lt.v * lt.v +
                                 4 * magnitude(co.x_vv) * lt.v * lt.v) /
                                (1 - drag)
                          : kInf;
  } else {
    lt.du = lt.psi = lt.y1 = lt.v = lt.psi_rate = kInf;
  }
  return sway_model(g, straight, var, lt);
}

}  // namespace shoal::design
