#include "design/laws.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <Eigen/LU>
#include <fmt/format.h>

#include "control/formation.h"

namespace shoal::design {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double half_width(const UncertaintyBox& b, double vehicle::Params::*f) {
  return std::max(std::abs(b.nominal.*f - b.lo.*f), std::abs(b.hi.*f - b.nominal.*f));
}

// What the box says about the quantities the models need.
struct BoxTerms {
  Interval a_u, a_r;                // 1 / m_u, 1 / m_r
  double m_r_nominal = 0;
  double m_ur_max = 0, yuv_min = 0;  // sway: |v| <= m_ur r / |Y_uv| (needs Y_uv < 0)
  double dX_uu = 0, dX_vv = 0, dN_uv = 0, dN_vv = 0, dN_ur = 0;
  double X_uu = 0, X_vv = 0, N_uv = 0, N_vv = 0, N_ur = 0, Y_uv = 0, Y_vv = 0;  // largest magnitudes
  double m_v_min = 0;
  bool sway_stable = false;

  explicit BoxTerms(const UncertaintyBox& b) {
    using P = vehicle::Params;
    const double mu_lo = b.lo.m - b.hi.X_udot, mu_hi = b.hi.m - b.lo.X_udot;
    const double mr_lo = b.lo.Iz - b.hi.N_rdot, mr_hi = b.hi.Iz - b.lo.N_rdot;
    a_u = {1 / mu_hi, 1 / mu_lo};
    a_r = {1 / mr_hi, 1 / mr_lo};
    m_r_nominal = b.nominal.m_r();
    m_ur_max = b.hi.m - b.lo.Y_r;
    // Also Y_v|v| <= 0: cross-flow drag that pushed sideways would break the bound.
    sway_stable = b.hi.Y_uv < 0 && b.hi.Y_vv <= 0;
    auto most = [&](double P::*f) { return std::max(std::abs(b.lo.*f), std::abs(b.hi.*f)); };
    X_uu = most(&P::X_uu), X_vv = most(&P::X_vv), N_uv = most(&P::N_uv), N_vv = most(&P::N_vv);
    N_ur = most(&P::N_ur), Y_uv = most(&P::Y_uv), Y_vv = most(&P::Y_vv);
    m_v_min = b.lo.m - b.hi.Y_vdot;
    yuv_min = std::abs(b.hi.Y_uv);
    dX_uu = half_width(b, &P::X_uu);
    dX_vv = half_width(b, &P::X_vv);
    dN_uv = half_width(b, &P::N_uv);
    dN_vv = half_width(b, &P::N_vv);
    dN_ur = half_width(b, &P::N_ur);
  }
  // Largest |1 - a_r m_r,nominal|: the share of beta'' the feedforward misses
  // when the true yaw inertia differs from the model's.
  double inertia_mismatch() const {
    return std::max(std::abs(1 - a_r.lo * m_r_nominal), std::abs(1 - a_r.hi * m_r_nominal));
  }
  // Sway bound from the yaw-rate bound: with Y_uv < 0 the sway equation
  // m_v v' = -m_ur u r + Y_uv u v + Y_v|v| v|v| keeps |v| <= m_ur r / |Y_uv|.
  double sway(double r_bound) const { return sway_stable ? m_ur_max * r_bound / yuv_min : kInf; }
  // Model mismatch left by the feedforward (|d_nominal - d_true|).
  double surge_mismatch(double u, double v) const { return dX_uu * u * u + dX_vv * v * v; }
  double yaw_mismatch(double u, double v, double r) const { return dN_uv * u * v + dN_vv * v * v + dN_ur * u * r; }
  // The feedforward cancels d_u and d_r at the sample and holds them: inside
  // the period the plant's own d_u, d_r move with the state. Their change for
  // changes du, dv, dr of u, v, r within the period:
  // The parts through the vehicle's own speed and yaw rate (d_u by u, d_r by
  // r) are damping: they oppose the change the held force or torque makes,
  // so they lower the input's gain over the period rather than add a
  // disturbance of either sign (gain_factor below); the rest is here.
  double surge_drift(double u, double v, double du, double dv) const {
    (void)u, (void)du;
    return 2 * X_vv * v * dv;
  }
  double yaw_drift(double u, double v, double r, double du, double dv, double dr) const {
    (void)dr;
    return N_uv * (u * dv + v * du) + 2 * N_vv * v * dv + N_ur * r * du;
  }
  // A force F held over h against damping kappa (x' = a F - kappa (x - x_k))
  // moves x by a F (1 - e^(-kappa h)) / kappa >= a F h (1 - kappa h / 2).
  static double gain_factor(double kappa, double h) { return 1 - kappa * h / 2; }
  double kappa_u(double u_max) const { return a_u.hi * 2 * X_uu * u_max; }
  double kappa_r(double u_max) const { return a_r.hi * N_ur * u_max; }
  // The input gains of the models: their box with the damping's loss inside a period.
  Interval a_u_model(double u_max, double h) const { return {a_u.lo * gain_factor(kappa_u(u_max), h), a_u.hi}; }
  Interval a_r_model(double u_max, double h) const { return {a_r.lo * gain_factor(kappa_r(u_max), h), a_r.hi}; }
  // A bound on |v'| from the sway equation.
  double sway_rate(double u, double v, double r) const { return (m_ur_max * u * r + Y_uv * u * v + Y_vv * v * v) / m_v_min; }
};

Eigen::VectorXd invalid(Eigen::Index n) { return Eigen::VectorXd::Constant(n, kInf); }

}  // namespace

SampledModel formation_model(const control::Gains& g, const UncertaintyBox& box, const LawCertificate& leader) {
  SampledModel m;
  m.law = Law::formation;
  // x = (ds, dV, dtheta, dpsi, r) at t_k, then the inputs held over the
  // coming period and the two rate observers: the law's samples lie inside
  // the period just elapsed, so the loop is a map of this whole vector.
  // dV and dpsi are the follower's speed and course against the nominal
  // motion (u_d along the lane); the leader's own speed and course errors,
  // bounded by its certificate, enter as disturbances of ds and dtheta.
  m.states = {"ds", "dV", "dtheta", "dpsi", "r", "F", "G", "z_s", "z_theta"};
  const BoxTerms t(box);
  m.param_names = {"a_u", "a_r", "speed"};
  const double u_top = box.speed.hi + 1.0;
  m.params = {t.a_u_model(u_top, g.h), t.a_r_model(u_top, g.h), box.speed};
  m.nominal = {1 / box.nominal.m_u(), 1 / box.nominal.m_r(), box.speed.mid()};
  const double h = g.h;
  const control::FormationGains k = g.formation;
  const control::Slot slot = control::Slot::left();
  // The line of sight from leader to follower in the follower's course frame
  // (the right slot is its mirror image: the same bounds).
  const double phi = std::atan2(-slot.distance * std::sin(slot.bearing), -slot.distance * std::cos(slot.bearing));
  const double cphi = std::cos(phi), sphi = std::sin(phi), s_star = slot.distance;
  const int mu = k.mu;
  auto chain = [cphi, sphi, s_star](double V, double a_u, double a_r, Eigen::MatrixXd& A0, Eigen::MatrixXd& B0) {
    A0 = Eigen::MatrixXd::Zero(5, 5);
    B0 = Eigen::MatrixXd::Zero(5, 2);
    A0(0, 1) = cphi;               // ds' = cos(phi) dV + V sin(phi) dpsi
    A0(0, 3) = V * sphi;
    A0(2, 1) = -sphi / s_star;     // dtheta' = (-sin(phi) dV + V cos(phi) dpsi) / s* - r
    A0(2, 3) = V * cphi / s_star;
    A0(2, 4) = -1;
    A0(3, 4) = 1;                  // dpsi' = r (plus beta', in w)
    B0(1, 0) = a_u;                // dV' = a_u F
    B0(4, 1) = a_r;                // r' = a_r G
  };
  // Error inputs: mu distance and mu bearing errors (one per sample), then
  // three disturbances held over a period at their value at its start:
  // on ds' and dtheta' (the leader's speed and course errors) and on dpsi'
  // (beta'). Carried through the chain exactly, so the samples see them
  // as the state does; their change inside a period is in w.
  m.step = [h, k, mu, chain](const std::vector<double>& p, Eigen::MatrixXd& A, Eigen::MatrixXd& E) {
    Eigen::MatrixXd A0, B0, Phi, Gam, Gd, unused;
    chain(p[2], p[0], p[1], A0, B0);
    Eigen::MatrixXd Bd = Eigen::MatrixXd::Zero(5, 3);
    Bd(0, 0) = 1;
    Bd(2, 1) = 1;
    Bd(3, 2) = 1;
    A = Eigen::MatrixXd::Zero(9, 9);
    E = Eigen::MatrixXd::Zero(9, 2 * mu + 3);
    discretize_nilpotent(A0, B0, h, Phi, Gam);
    discretize_nilpotent(A0, Bd, h, unused, Gd);
    A.block(0, 0, 5, 5) = Phi;
    A.block(0, 5, 5, 2) = Gam;
    E.block(0, 2 * mu, 5, 3) = Gd;
    Eigen::RowVectorXd S_s = Eigen::RowVectorXd::Zero(10), O_s = S_s, S_t = S_s, O_t = S_s;
    for (int nu = 0; nu < mu; ++nu) {
      const double tau = h * (nu + 1) / mu;
      discretize_nilpotent(A0, B0, tau, Phi, Gam);
      discretize_nilpotent(A0, Bd, tau, unused, Gd);
      Eigen::RowVectorXd row_s(10), row_t(10);
      row_s << Phi.row(0), Gam.row(0), Gd.row(0);
      row_t << Phi.row(2), Gam.row(2), Gd.row(2);
      S_s += k.lambda_s[nu] * row_s;
      O_s += k.a_s[nu] * row_s;
      S_t += k.lambda_theta[nu] * row_t;
      O_t += k.a_theta[nu] * row_t;
      E(7, nu) = k.a_s[nu];
      E(8, mu + nu) = k.a_theta[nu];
      E(5, nu) = k.k1 * k.lambda_s[nu] + k.k2 * k.a_s[nu];
      E(6, mu + nu) = k.k3 * k.lambda_theta[nu] + k.k4 * k.a_theta[nu];
    }
    A.block(7, 0, 1, 7) = O_s.head(7);
    A(7, 7) = k.b_s;
    A.block(8, 0, 1, 7) = O_t.head(7);
    A(8, 8) = k.b_theta;
    A.block(5, 0, 1, 7) = (k.k1 * S_s + k.k2 * O_s).head(7);
    A(5, 7) = k.k2 * k.b_s;
    A.block(6, 0, 1, 7) = (k.k3 * S_t + k.k4 * O_t).head(7);
    A(6, 8) = k.k4 * k.b_theta;
    E.block(7, 2 * mu, 1, 3) = O_s.tail(3);
    E.block(8, 2 * mu, 1, 3) = O_t.tail(3);
    E.block(5, 2 * mu, 1, 3) = (k.k1 * S_s + k.k2 * O_s).tail(3);
    E.block(6, 2 * mu, 1, 3) = (k.k3 * S_t + k.k4 * O_t).tail(3);
  };
  const double leader_du = leader.bound("du"), leader_psi = leader.bound("psi");
  const double u_hi = box.speed.hi + leader_du;
  m.noise = Eigen::VectorXd(2 * mu + 3);
  m.noise << Eigen::VectorXd::Constant(mu, box.measurement.distance), Eigen::VectorXd::Constant(mu, box.measurement.bearing),
      std::abs(cphi) * leader_du + u_hi * std::abs(sphi) * leader_psi,
      (std::abs(sphi) * leader_du + u_hi * std::abs(cphi) * leader_psi) / s_star + box.side_slip_rate,
      box.side_slip_rate;
  m.force_row = Eigen::RowVectorXd::Zero(9);
  m.force_row(5) = 1;
  m.torque_row = Eigen::RowVectorXd::Zero(9);
  m.torque_row(6) = 1;
  m.force_sat = g.saturation.force;
  m.torque_sat = g.saturation.torque;
  m.force_gain = 0, m.torque_gain = 1;  // F and G are pure feedback over the drag cancellation
  // The handover set must contain the absorbing set, or the follower would gather again.
  m.limits = {{0, 4 * g.gathering.handover_ds}, {2, 4 * g.gathering.handover_dtheta}};
  m.subsystems = {9};
  // The window form (design/window.cpp): the loop's slow modes keep |A^N|
  // from being small for short lifts, and the remainder is evaluated at the
  // window bound itself rather than at the transient from the edge.
  m.window_lifts = {100, 400};
  // How fast the held disturbances can move: the leader's speed error by
  // its feedback force (and drag mismatch), its course error by its dr bound.
  const BoxTerms lt(box);
  const double leader_du_rate = lt.a_u.hi * (leader.force_share * g.saturation.force +
                                             lt.surge_mismatch(u_hi, lt.sway(leader.bound("dr") + box.curvature * u_hi)));
  const double leader_psi_rate = leader.bound("dr");
  const control::Saturation sat = g.saturation;
  m.remainder = [t, box, h, k, mu, chain, cphi, sphi, s_star, leader_du, leader_psi, leader_du_rate, leader_psi_rate,
                 sat](const Eigen::VectorXd& e) -> Eigen::VectorXd {
    // The plant sees the saturated feedback: however large the raw F and G
    // (under a sector bound), the intra-period motion is driven by at most
    // the saturation levels.
    const double F = std::min(e(5), sat.force), G = std::min(e(6), sat.torque);
    const double beta_rate = box.side_slip_rate;
    // Intra-period bounds of x, by a monotone fixed point.
    Eigen::VectorXd x = e.head(5);
    Eigen::VectorXd w(5), held(5);
    Eigen::MatrixXd A0, B0;
    chain(box.speed.hi, t.a_u.hi, t.a_r.hi, A0, B0);
    const Eigen::MatrixXd A0_abs = A0.cwiseAbs();
    const double u_lead = box.speed.hi + leader_du;
    held << std::abs(cphi) * leader_du + u_lead * std::abs(sphi) * leader_psi, 0,
        (std::abs(sphi) * leader_du + u_lead * std::abs(cphi) * leader_psi) / s_star + beta_rate, beta_rate, 0;
    bool closed = false;
    for (int it = 0; it < 200 && !closed; ++it) {
      const double u_lo = box.speed.lo - x(1), u_hi = box.speed.hi + x(1);
      if (u_lo <= 0.1 || u_hi > box.speed.hi + 1.0 || x(0) >= 0.5 * s_star || x(2) > 0.5 || x(3) > 0.5)
        return invalid(9);
      const double v = t.sway(x(4) + beta_rate);
      if (!std::isfinite(v)) return invalid(9);
      // Beyond the linear parts and the held disturbances: second-order
      // geometry in the relative speed and course, 1/s against 1/s*, the
      // disturbances' change inside the period (at most h times their rate).
      const double dv = x(1) + leader_du, dchi = x(3) + leader_psi;
      const double second = dv * x(2) + u_hi * (x(2) * x(2) + (x(2) + dchi) * (x(2) + dchi)) / 2;
      const double lin_t = (std::abs(sphi) * dv + u_hi * std::abs(cphi) * dchi) / s_star;
      const double drift_s = h * (std::abs(cphi) * leader_du_rate + u_hi * std::abs(sphi) * leader_psi_rate);
      const double drift_t = h * (std::abs(sphi) * leader_du_rate + u_hi * std::abs(cphi) * leader_psi_rate) / s_star;
      w(0) = second + drift_s;
      w(2) = (second + lin_t * x(0)) / (s_star - x(0)) + drift_t;
      const double Du = x(1) - e(1), Dr = x(4) - e(4), Dv = h * t.sway_rate(u_hi, v, x(4));
      w(1) = t.a_u.hi * (t.surge_mismatch(u_hi, v) + t.surge_drift(u_hi, v, Du, Dv)) + v * beta_rate * u_hi / u_lo;
      // beta' is held (its change is covered by the bound itself); the
      // torque's lower effect on the course through damping, as in path following.
      w(3) = t.a_r.hi * G * t.kappa_r(box.speed.hi + 1.0) * h * h / 12;
      w(2) += w(3);
      w(4) = t.a_r.hi * (t.yaw_mismatch(u_hi, v, x(4)) + t.yaw_drift(u_hi, v, x(4), Du, Dv, Dr));
      const Eigen::VectorXd next =
          e.head(5) + h * (A0_abs * x + B0.cwiseAbs() * Eigen::Vector2d(F, G) + w + held);
      closed = (next - x).cwiseAbs().maxCoeff() < 1e-13;
      x = next;
      if (!x.allFinite() || x.maxCoeff() > 1e3) return invalid(9);
    }
    if (!closed) return invalid(9);
    Eigen::VectorXd out = Eigen::VectorXd::Zero(9);
    out.head(5) = abs_integral(A0_abs, h) * w;
    // The samples inside the period carry the remainder too, and with them
    // the held inputs and the observers of the next period.
    for (int nu = 0; nu < mu; ++nu) {
      const Eigen::VectorXd at = abs_integral(A0_abs, h * (nu + 1) / mu) * w;
      out(5) += std::abs(k.k1 * k.lambda_s[nu] + k.k2 * k.a_s[nu]) * at(0);
      out(6) += std::abs(k.k3 * k.lambda_theta[nu] + k.k4 * k.a_theta[nu]) * at(2);
      out(7) += std::abs(k.a_s[nu]) * at(0);
      out(8) += std::abs(k.a_theta[nu]) * at(2);
    }
    return out;
  };
  return m;
}

namespace {

// How fast the gathering commands move (set by the outer comparison system).
struct CommandRates {
  double speed = 0;   // m/s^2
  double course = 0;  // rad/s
};

// The inner loops of gathering: speed (du = u - u_cmd) under F = k2 du and
// course (chi = course - course_cmd, r) under G = k4 chi + k5 r, with
// gathering's gains (speed_feedback, course_feedback, rate_feedback). Their
// commands move at the samples, by at most h times `rates` (in w).
SampledModel gathering_inner_model(const control::Gains& g, const UncertaintyBox& box,
                                   std::shared_ptr<const CommandRates> rates) {
  SampledModel m;
  m.law = Law::gathering;
  m.states = {"du", "chi", "r"};
  const BoxTerms t(box);
  m.param_names = {"a_u", "a_r"};
  const double u_top = box.speed.hi + g.gathering.max_extra_speed + 0.5;
  m.params = {t.a_u_model(u_top, g.h), t.a_r_model(u_top, g.h)};
  m.nominal = {1 / box.nominal.m_u(), 1 / box.nominal.m_r()};
  const double h = g.h;
  // Gathering's own loop gains, named as path following's.
  struct {
    double k2, k4, k5;
  } const k{g.gathering.speed_feedback, g.gathering.course_feedback, g.gathering.rate_feedback};
  m.step = [h, k](const std::vector<double>& p, Eigen::MatrixXd& A, Eigen::MatrixXd& E) {
    const double a_u = p[0], a_r = p[1];
    A = Eigen::MatrixXd::Zero(3, 3);
    E = Eigen::MatrixXd::Zero(3, 3);
    A(0, 0) = 1 + a_u * h * k.k2;
    E(0, 0) = a_u * h * k.k2;
    Eigen::Matrix2d Phi;
    Phi << 1, h, 0, 1;
    const Eigen::Vector2d Gam(a_r * h * h / 2, a_r * h);
    const Eigen::RowVector2d K(k.k4, k.k5);
    A.block(1, 1, 2, 2) = Phi + Gam * K;
    E.block(1, 1, 2, 2) = Gam * K;
  };
  m.noise = Eigen::VectorXd(3);
  m.noise << box.measurement.du, box.measurement.psi, box.measurement.dr;
  m.force_row = Eigen::RowVectorXd::Zero(3);
  m.force_row(0) = k.k2;
  m.force_noise = m.force_row;
  m.torque_row = Eigen::RowVectorXd::Zero(3);
  m.torque_row << 0, k.k4, k.k5;
  m.torque_noise = m.torque_row;
  m.force_sat = g.saturation.force;
  m.torque_sat = g.saturation.torque;
  m.force_gain = 0, m.torque_gain = 1;  // pure feedback over the drag cancellation
  m.subsystems = {1, 2};
  m.lifts = {};  // the outer comparison system steps period by period
  const control::GatheringParams gp = g.gathering;
  const control::Saturation sat = g.saturation;
  m.remainder = [t, box, h, k, gp, sat, rates](const Eigen::VectorXd& e) -> Eigen::VectorXd {
    const double u_hi = box.speed.hi + gp.max_extra_speed + e(0);
    const double G = std::min(sat.torque, std::abs(k.k4) * (e(1) + box.measurement.psi) +
                                              std::abs(k.k5) * (e(2) + box.measurement.dr));
    const double r = e(2) + h * t.a_r.hi * G + rates->course;  // intra-period, and the course command's own turn
    const double v = t.sway(r + box.side_slip_rate);
    if (!std::isfinite(v) || e(1) > 0.5 || e(0) > 0.5) return invalid(3);  // 0.5: within the model's u_top
    Eigen::VectorXd w(3);
    const double F = std::min(sat.force, std::abs(k.k2) * (e(0) + box.measurement.du));
    const double Du = h * t.a_u.hi * (F + t.surge_mismatch(u_hi, v)), Dr = r - e(2);
    const double Dv = h * t.sway_rate(u_hi, v, r);
    const double r_w =
        h * t.a_r.hi * (t.yaw_mismatch(u_hi, v, r) + t.yaw_drift(u_hi, v, r, Du, Dv, Dr));
    w(0) = h * (t.a_u.hi * (t.surge_mismatch(u_hi, v) + t.surge_drift(u_hi, v, Du, Dv)) + rates->speed);
    w(1) = h * (rates->course + box.side_slip_rate) + h * r_w / 2;
    w(2) = r_w;
    return w;
  };
  return m;
}

}  // namespace

namespace {

// The approach for one sector bound sigma of the inner loops' saturation.
LawCertificate certify_gathering_in(const control::Gains& g, const UncertaintyBox& box, double sigma) {
  auto rates = std::make_shared<CommandRates>();
  const control::GatheringParams& gp = g.gathering;
  const double h = g.h, L = gp.lookahead;
  const double v_max = box.speed.hi + gp.max_extra_speed;  // fastest the follower is asked to go
  // The inner certificate for still commands (its T serves the whole
  // approach), then the comparison system driven by the commands' rates.
  const SampledModel inner = with_sector(gathering_inner_model(g, box, rates), sigma, sigma);
  LawCertificate cert = certify(inner);
  if (!cert.valid) return cert;
  // Along the approach the errors grow past the inner absorbing set, and
  // the linear comparison system holds only while the raw feedback stays
  // inside its sector (sigma times the saturation level; sigma = 1: no
  // saturation at all).
  auto feedback_level = [&](const Eigen::RowVectorXd& row, const Eigen::RowVectorXd& noise, const Eigen::VectorXd& e) {
    return row.cwiseAbs().dot(e) + noise.cwiseAbs().dot(inner.noise);
  };
  const LawCertificate pf = certify(path_following_model(g, box));
  if (!pf.valid) {
    cert.valid = false;
    cert.reason = "needs a valid path-following certificate for the leader";
    return cert;
  }
  const std::vector<int> ones(3, 1);
  const Eigen::MatrixXd V_to_e = block_norm_map(cert.T.inverse(), ones, cert.blocks);
  const Eigen::MatrixXd T_to_V = block_norm_map(cert.T, cert.blocks, ones);
  Eigen::VectorXd c_noise;
  const Eigen::MatrixXd M = comparison_matrix(inner, cert.T, cert.blocks, &c_noise);
  const control::Slot slot = control::Slot::left();
  int worst = 0;
  // Worst-case comparison system of the offsets from the slot, |a| along and
  // |c| across, together with the inner loops' V: the follower's speed is
  // the leader's plus min(gamma |a|, cap) less the speed error, its course
  // the line of sight atan(c / L) give or take its course error and the
  // leader's heading error. The inner loops start at rest on their commands.
  for (double leader_speed : {box.speed.lo, box.speed.hi}) {
    for (bool behind : {true, false}) {
      const double cap = behind ? gp.max_extra_speed : 0.5 * leader_speed;
      double a = box.gathering_along, c = box.gathering_across;
      rates->speed = rates->course = 0;
      Eigen::VectorXd V = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(cert.blocks.size()));
      int k = 0;
      for (;; ++k) {
        const Eigen::VectorXd e = V_to_e * V;
        const double eps_u = e(0), eps_chi = e(1) + pf.bound("psi");
        const double room = gp.handover_dtheta - eps_chi;
        const double rho_h = room > 0 ? 0.999 * std::min(gp.handover_ds, slot.distance * std::sin(room)) : 0.0;
        if (k > 0 && std::hypot(a, c) <= rho_h) break;
        if (k > 200000) {
          cert.valid = false;
          cert.reason = "the gathering comparison system does not reach the admissible set";
          return cert;
        }
        const double extra = std::min(gp.speed_gain * a, cap);
        const double speed = behind ? leader_speed + extra : leader_speed - extra;
        const double los = std::atan2(c, L);
        const double along_rate = behind ? (speed - eps_u) * std::cos(los + eps_chi) - leader_speed
                                         : leader_speed - (speed + eps_u) * std::cos(std::max(0.0, los - eps_chi));
        const double across_rate =
            (speed - eps_u) * std::sin(std::max(0.0, los - eps_chi)) - (speed + eps_u) * std::sin(eps_chi);
        // The commands' rates for the next period.
        const double c_rate = v_max * std::min(1.0, std::sin(los + eps_chi));
        rates->speed = gp.speed_gain * (std::abs(along_rate) + eps_u);
        rates->course = L * c_rate / (L * L + c * c);
        const double force = feedback_level(inner.force_row, inner.force_noise, e),
                     torque = feedback_level(inner.torque_row, inner.torque_noise, e);
        if (force > inner.force_sat || torque > inner.torque_sat) {
          cert.valid = false;
          cert.reason = fmt::format(
              "the inner loops' feedback leaves its sector at period {} (force {:.2f}, torque {:.2f} times the saturation level, "
              "the sector allows {})",
              k,
              force / g.saturation.force, torque / g.saturation.torque, sigma);
          return cert;
        }
        cert.force_share = std::max(cert.force_share, force / inner.force_sat);
        cert.torque_share = std::max(cert.torque_share, torque / inner.torque_sat);
        const Eigen::VectorXd w = inner.remainder(e);
        if (!w.allFinite()) {
          cert.valid = false;
          cert.reason = "the inner loops leave the region where their remainder bounds hold";
          return cert;
        }
        V = M * V + c_noise + T_to_V * w;
        a = std::max(0.0, a - h * along_rate);
        c = std::max(0.0, c - h * across_rate);
      }
      worst = std::max(worst, k);
    }
  }
  cert.periods = worst;
  return cert;
}

}  // namespace

LawCertificate certify_gathering(const control::Gains& g, const UncertaintyBox& box) {
  // No saturation first; then sector bounds that let the feedback exceed
  // its level by 2 and 4 (the loops' gain then falls to a half, a quarter).
  LawCertificate first;
  std::string why;
  for (double sigma : {1.0, 2.0, 4.0}) {
    LawCertificate c = certify_gathering_in(g, box, sigma);
    if (c.valid) return c;
    why += sigma == 1.0 ? c.reason : fmt::format("; under a sector bound of {}: {}", sigma, c.reason);
    if (sigma == 1.0) first = std::move(c);
  }
  first.reason = why;
  return first;
}

std::vector<LawCertificate> certify_all(const control::Gains& g, const UncertaintyBox& box) {
  std::vector<LawCertificate> out;
  out.push_back(certify(path_following_model(g, box)));
  const LawCertificate leader = out.front();  // a copy: out grows below
  if (leader.valid) {
    out.push_back(certify(formation_model(g, box, leader)));
    out.push_back(certify(avoidance_model(g, box, leader)));
  } else {
    for (Law l : {Law::formation, Law::avoidance}) {
      LawCertificate c;
      c.law = l;
      c.reason = "needs a valid path-following certificate for the leader";
      out.push_back(c);
    }
  }
  out.push_back(certify_gathering(g, box));
  return out;
}
}  // namespace shoal::design
