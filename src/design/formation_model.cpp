// Formation keeping's one-period model with the sway velocity as a state
// (docs/design.md), as path following's (path_following_model.cpp): the
// follower's course is psi + beta, and its rate r + beta' is linear in r and
// v at the box's center, so nothing about the side-slip is assumed.
//
// Continuous coordinates inside a period, z = (ds, dV, dtheta, dpsi, r, v):
// the distance and bearing errors, the follower's speed and course against
// the nominal motion (u_d along the lane), its yaw rate and sway; held over
// the period: the feedback force and torque, the sample values the damping
// acts against (the law cancels d_u and d_r at the sample), and the
// leader's errors' effect on ds' and dtheta' (bounded by its certificate).
//     ds'     = cos(phi) dV + V sin(phi) dpsi + L_s
//     dV'     = a_u F - kappa_u (dV - dV_k)
//     dtheta' = (-sin(phi) dV + V cos(phi) dpsi) / s* - dpsi' + L_t
//     dpsi'   = (1 - q_r) r - q_v v
//     v'      = -V (q_r r + q_v v)
//     r'      = a_r G - rho_r (r - r_k) - rho_v (v - v_k)
// The law samples ds and dtheta mu times per period; its rate observers and
// the force and torque it holds next are linear in those samples, so the
// period's map of x = (z, F, G, z_s, z_theta) is exact at the center. It is
// affine in a_u and a_r (they enter only the held inputs' columns): those
// two are the box parameters. Everything else (the box's radius on the
// other coefficients, the speed range, the nonlinear geometry and side-slip,
// the leader's errors moving inside the period) is a bounded rate in the
// remainder, integrated with |e^(Z t)| <= e^(|Z| t).
#include <algorithm>
#include <cmath>
#include <limits>

#include <unsupported/Eigen/MatrixFunctions>

#include "control/formation.h"
#include "control/path_following.h"
#include "design/coefficients.h"
#include "design/laws.h"

namespace shoal::design {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// z: the moving states (the first six, also the first six of x), then the held values.
enum Z : int { zDs, zDV, zTh, zPs, zRt, zV, zF, zG, zDVK, zRtK, zVK, zLs, zLt, kZ };
constexpr int kMoving = zV + 1;
// x: the moving states at the sample, the held force and torque (computed
// from the period just elapsed), the two rate observers.
enum X : int { xF = kMoving, xG, xZs, xZt, kX };

// The period's map at input gains (a_u, a_r), with the other coefficients at the center.
struct Construction {
  Eigen::MatrixXd A, E;
};

struct Center {
  double V = 0, a_u = 0, a_r = 0, q_r = 0, q_v = 0, kappa_u = 0, rho_r = 0, rho_v = 0;
  InputGainMap map;                 // the period's map over the input gains
  Eigen::MatrixXd Z_abs, exp_abs;  // kZ square: |Z| (input gains at the top), e^(|Z| h)
  // Integrals of e^(|Z_zz| s) over [0, h nu / mu], nu = 1..mu (the last: the whole period).
  std::vector<Eigen::MatrixXd> int_abs;
};

}  // namespace

SampledModel formation_model(const control::Gains& g, const UncertaintyBox& box, const LawCertificate& leader) {
  SampledModel m;
  m.law = Law::formation;
  m.states = {"ds", "dV", "dtheta", "dpsi", "r", "v", "F", "G", "z_s", "z_theta"};
  const double h = g.h;
  const control::FormationGains k = g.formation;
  const int mu = k.mu;
  const int nn = 2 * mu + 2;  // distance and bearing errors per sample, the leader's two
  const Coefficients co(box);
  const control::Slot slot = control::Slot::left();
  // The line of sight from leader to follower in the follower's course frame
  // (the right slot is its mirror image: the same bounds).
  const double phi = std::atan2(-slot.distance * std::sin(slot.bearing), -slot.distance * std::cos(slot.bearing));
  const double cphi = std::cos(phi), sphi = std::sin(phi), s_star = slot.distance;
  // The leader's errors at every sample: a window certificate's transient
  // bound holds from t = 0, its window bound only after the entry time.
  auto leader_bound = [&leader](const char* name) { return leader.valid ? leader.bound_from_start(name) : kInf; };
  const double leader_du = leader_bound("du"), leader_psi = leader_bound("psi");
  const double u_hi = box.speed.hi + leader_du;
  m.noise = Eigen::VectorXd(nn);
  m.noise << Eigen::VectorXd::Constant(mu, box.measurement.distance), Eigen::VectorXd::Constant(mu, box.measurement.bearing),
      std::abs(cphi) * leader_du + u_hi * std::abs(sphi) * leader_psi,
      (std::abs(sphi) * leader_du + u_hi * std::abs(cphi) * leader_psi) / s_star;
  m.param_names = {"a_u", "a_r"};
  m.force_row = Eigen::RowVectorXd::Unit(kX, xF);
  m.torque_row = Eigen::RowVectorXd::Unit(kX, xG);
  m.force_sat = g.saturation.force;
  m.torque_sat = g.saturation.torque;
  m.force_gain = 0, m.torque_gain = 1;  // F and G are pure feedback over the drag cancellation
  // Inside the set the follower never falls back to gathering (beyond 4
  // times the handover thresholds, sim/formation.cpp). (The converse, a
  // start set containing the handover set, is not shown: docs/design.md.)
  m.limits = {{zDs, 4 * g.gathering.handover_ds}, {zTh, 4 * g.gathering.handover_dtheta}};
  // A stated start set (a shape: the certificate enters from the largest
  // share of it that closes): the keeper's first period holds the drag
  // cancellation alone (no feedback) and its observers start at zero.
  if (box.formation_start.stated) {
    const FormationStart& s = box.formation_start;
    m.start = Eigen::VectorXd::Zero(kX);
    m.start.head(kMoving) << s.ds, s.dV, s.dtheta, s.dpsi, s.r, s.v;
    m.start_scalable = true;
  }
  m.subsystems = {kX};
  m.lifts = {100, 200};
  m.window_lifts = {100, 400};
  // Nothing to certify without a leader certificate, or (the model's
  // nominal motion is a straight lane) for a leader on arcs.
  if (!co.usable() || !std::isfinite(leader_du) || !std::isfinite(leader_psi) || box.leader_curvature > 0) {
    m.params = {co.a_u, co.a_r};
    m.nominal = {co.a_u.mid(), co.a_r.mid()};
    m.step = [nn](const std::vector<double>&, Eigen::MatrixXd& A, Eigen::MatrixXd& E) {
      A = Eigen::MatrixXd::Identity(kX, kX);
      E = Eigen::MatrixXd::Zero(kX, nn);
    };
    m.remainder = [](const Eigen::VectorXd&) { return Eigen::VectorXd::Constant(kX, kInf); };
    return m;
  }

  Center c;
  c.V = box.speed.mid();
  c.a_u = co.a_u.mid(), c.a_r = co.a_r.mid(), c.q_r = co.q_r.mid(), c.q_v = co.q_v.mid();
  c.kappa_u = c.a_u * co.x_uu.mid() * 2 * c.V;
  c.rho_r = c.a_r * co.n_ur.mid() * c.V;
  c.rho_v = c.a_r * co.n_uv.mid() * c.V;
  auto continuous = [&](double a_u, double a_r) {
    Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(kZ, kZ);
    const double V = c.V;
    Z(zDs, zDV) = cphi, Z(zDs, zPs) = V * sphi, Z(zDs, zLs) = 1;
    Z(zDV, zF) = a_u, Z(zDV, zDV) = -c.kappa_u, Z(zDV, zDVK) = c.kappa_u;
    Z(zPs, zRt) = 1 - c.q_r, Z(zPs, zV) = -c.q_v;
    Z(zTh, zDV) = -sphi / s_star, Z(zTh, zPs) = V * cphi / s_star, Z(zTh, zLt) = 1;
    Z(zTh, zRt) = -(1 - c.q_r), Z(zTh, zV) = c.q_v;
    Z(zV, zRt) = -V * c.q_r, Z(zV, zV) = -V * c.q_v;
    Z(zRt, zG) = a_r, Z(zRt, zRt) = -c.rho_r, Z(zRt, zRtK) = c.rho_r, Z(zRt, zV) = -c.rho_v, Z(zRt, zVK) = c.rho_v;
    return Z;
  };
  // x -> z at the sample, n -> z (the leader's held errors).
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(kZ, kX), Pn = Eigen::MatrixXd::Zero(kZ, nn);
  for (int i = 0; i < kMoving; ++i) P(i, i) = 1;
  P(zF, xF) = P(zG, xG) = 1;
  P(zDVK, zDV) = P(zRtK, zRt) = P(zVK, zV) = 1;
  Pn(zLs, 2 * mu) = Pn(zLt, 2 * mu + 1) = 1;
  auto construct = [&](double a_u, double a_r) {
    const Eigen::MatrixXd Z = continuous(a_u, a_r);
    Construction out;
    out.A = Eigen::MatrixXd::Zero(kX, kX);
    out.E = Eigen::MatrixXd::Zero(kX, nn);
    const Eigen::MatrixXd Phi = (Z * h).exp();
    out.A.topRows(kMoving) = Phi.topRows(kMoving) * P;
    out.E.topRows(kMoving) = Phi.topRows(kMoving) * Pn;
    Eigen::RowVectorXd S_s = Eigen::RowVectorXd::Zero(kX + nn), O_s = S_s, S_t = S_s, O_t = S_s;
    for (int nu = 0; nu < mu; ++nu) {
      const Eigen::MatrixXd Ph = (Z * (h * (nu + 1) / mu)).exp();
      Eigen::RowVectorXd row_s(kX + nn), row_t(kX + nn);
      row_s << Ph.row(zDs) * P, Ph.row(zDs) * Pn;
      row_t << Ph.row(zTh) * P, Ph.row(zTh) * Pn;
      row_s(kX + nu) += 1;       // the sample's distance error
      row_t(kX + mu + nu) += 1;  // and bearing error
      S_s += k.lambda_s[static_cast<std::size_t>(nu)] * row_s;
      O_s += k.a_s[static_cast<std::size_t>(nu)] * row_s;
      S_t += k.lambda_theta[static_cast<std::size_t>(nu)] * row_t;
      O_t += k.a_theta[static_cast<std::size_t>(nu)] * row_t;
    }
    // z_k+1 = O + b z_k, used at once: F = k1 S + k2 z_k+1.
    O_s(xZs) += k.b_s;
    O_t(xZt) += k.b_theta;
    const Eigen::RowVectorXd F = k.k1 * S_s + k.k2 * O_s, G = k.k3 * S_t + k.k4 * O_t;
    out.A.row(xZs) = O_s.head(kX), out.E.row(xZs) = O_s.tail(nn);
    out.A.row(xZt) = O_t.head(kX), out.E.row(xZt) = O_t.tail(nn);
    out.A.row(xF) = F.head(kX), out.E.row(xF) = F.tail(nn);
    out.A.row(xG) = G.head(kX), out.E.row(xG) = G.tail(nn);
    return out;
  };
  c.map = InputGainMap(c.a_u, c.a_r, [&](double a_u, double a_r, Eigen::MatrixXd& A, Eigen::MatrixXd& E) {
    Construction k = construct(a_u, a_r);
    A = std::move(k.A), E = std::move(k.E);
  });
  // |Z| bounds the true plant's motion inside the period, the input gains at the box's top.
  c.Z_abs = continuous(co.a_u.hi, co.a_r.hi).cwiseAbs();
  c.exp_abs = (c.Z_abs * h).exp();
  for (int nu = 1; nu <= mu; ++nu)
    c.int_abs.push_back(exp_integral(c.Z_abs.topLeftCorner(kMoving, kMoving), h * nu / mu));  // the last: the whole period
  m.params = {co.a_u, co.a_r};
  m.nominal = {c.a_u, c.a_r};
  m.step = [map = c.map](const std::vector<double>& p, Eigen::MatrixXd& A, Eigen::MatrixXd& E) { map.at(p, A, E); };

  // How fast the leader's held errors can move inside a period: its speed
  // error by its feedback force and the drag mismatch; its course error by
  // its course rate, which is bounded at the samples (its dr) and moves in
  // between by its torque's effect (leader_course_drift).
  const double leader_v = leader_bound("v");
  const double leader_du_rate = co.a_u.hi * (leader.applied_force_share() * g.saturation.force + co.dX_uu * u_hi * u_hi +
                                             (co.dX_vv + 4 * magnitude(co.x_vv)) * leader_v * leader_v);
  const double leader_psi_rate =
      leader_course_drift(co, u_hi, leader_bound("dr"), leader_v, leader_bound("beta_step"),
                          leader.applied_torque_share() * g.saturation.torque, h);
  const double drift_s = h * (std::abs(cphi) * leader_du_rate + u_hi * std::abs(sphi) * leader_psi_rate);
  const double drift_t = h * (std::abs(sphi) * leader_du_rate + u_hi * std::abs(cphi) * leader_psi_rate) / s_star;
  const control::Saturation sat = g.saturation;
  const Eigen::VectorXd noise = m.noise;
  const double dV_box = deviation(box.speed, c.V);
  const double leader_slip = leader_v * leader_v / (2 * (box.speed.lo - leader_du));
  const double max_speed = box.nominal.max_speed;
  m.remainder = [c, co, box, k, mu, sat, noise, cphi, sphi, s_star, leader_du, leader_psi, drift_s, drift_t, dV_box,
                 leader_slip, max_speed, h](const Eigen::VectorXd& e) -> Eigen::VectorXd {
    const Eigen::VectorXd bad = Eigen::VectorXd::Constant(kX, kInf);
    // The plant sees the saturated feedback, whatever the raw F and G (a sector bound).
    const double F = std::min(e(xF), sat.force), G = std::min(e(xG), sat.torque);
    // The law's top-speed clamp on the force must stay inactive.
    if (F > co.hat_m_u * (max_speed - (box.speed.hi + e(zDV))) / h) return bad;
    Eigen::VectorXd z0(kZ);
    z0 << e.head(kMoving), F, G, e(zDV), e(zRt), e(zV), noise(2 * mu), noise(2 * mu + 1);
    const Eigen::VectorXd free_env = c.exp_abs * z0, free_moved = free_env - z0;
    Eigen::VectorXd env, moved;
    const Eigen::MatrixXd& whole = c.int_abs.back();
    auto rates = [&](const Eigen::VectorXd& w, Eigen::VectorXd& next) {
      const Eigen::VectorXd spread = whole * w;
      env = free_env.head(kMoving) + spread;
      moved = free_moved.head(kMoving) + spread;
      const double ui_lo = box.speed.lo - env(zDV), ui_hi = box.speed.hi + env(zDV);
      // The small-angle and slow-speed bounds below assume these.
      if (ui_lo < std::max(0.1, control::kSlipFadeTo) || env(zDs) >= 0.5 * s_star || env(zTh) > 0.5 ||
          env(zPs) + leader_psi > 0.5)
        return false;
      const double vi = env(zV), ri = env(zRt);
      const Interval u{ui_lo, ui_hi}, u2{2 * ui_lo, 2 * ui_hi};
      // The follower's along-track speed is hypot(u, v), not u.
      const double slip_speed = vi * vi / (2 * ui_lo);
      // Second-order geometry in the relative speed and course; the speed
      // range against the center's V; the leader's errors moving inside the period.
      // (The leader's speed error b multiplies its whole line-of-sight angle
      // change, dtheta + dchi; its along-track speed is hypot(u_l, v_l).)
      const double b = leader_du + leader_slip, dchi = env(zPs) + leader_psi;
      const double dv = env(zDV) + slip_speed + b;
      const double second = (env(zDV) + slip_speed) * env(zTh) + b * (env(zTh) + dchi) +
                            ui_hi * (env(zTh) * env(zTh) + (env(zTh) + dchi) * (env(zTh) + dchi)) / 2;
      next.resize(kMoving);
      next(zDs) = second + std::abs(cphi) * (slip_speed + leader_slip) + dV_box * std::abs(sphi) * env(zPs) + drift_s;
      // u' from the held force, the drag mismatch and the drag's change
      // against the feedforward held from the sample.
      next(zDV) = co.a_u.hi * (co.dX_uu * ui_hi * ui_hi + co.dX_vv * vi * vi) +
                  deviation(product(product(co.a_u, co.x_uu), u2), c.kappa_u) * moved(zDV) +
                  co.a_u.hi * magnitude(co.x_vv) * 2 * vi * moved(zV);
      const double u_dot = co.a_u.hi * F + next(zDV) + c.kappa_u * moved(zDV);
      // v' = -u (q_r r + q_v v) - q_vv v|v| against -V (q_r,c r + q_v,c v).
      next(zV) = deviation(product(u, co.q_r), c.V * c.q_r) * ri + deviation(product(u, co.q_v), c.V * c.q_v) * vi +
                 co.q_vv.hi * vi * vi;
      // beta' = (u v' - v u') / (u^2 + v^2) against -(q_r,c r + q_v,c v).
      const double v_dot = ui_hi * (co.q_r.hi * ri + co.q_v.hi * vi) + co.q_vv.hi * vi * vi;
      const double beta_rate_error = deviation(co.q_r, c.q_r) * ri + deviation(co.q_v, c.q_v) * vi +
                                     co.q_vv.hi * vi * vi / ui_lo + v_dot * vi * vi / (ui_lo * ui_lo * ui_lo) +
                                     vi * u_dot / (ui_lo * ui_lo);
      next(zPs) = beta_rate_error;
      next(zTh) = (second + std::abs(sphi) * (slip_speed + leader_slip) + dV_box * std::abs(cphi) * env(zPs) +
                   ((std::abs(sphi) * dv + ui_hi * std::abs(cphi) * dchi) / s_star) * env(zDs)) /
                      (s_star - env(zDs)) +
                  beta_rate_error + drift_t;
      next(zRt) = yaw_rate_rest(co, u, vi, ri, moved(zDV), moved(zV), moved(zRt), c.rho_r, c.rho_v);
      return next.allFinite() && next.maxCoeff() <= 1e6;
    };
    Eigen::VectorXd w;
    if (!verified_rates(rates, kMoving, w)) return bad;
    Eigen::VectorXd out = Eigen::VectorXd::Zero(kX);
    out.head(kMoving) = whole * w;
    // The samples inside the period carry the remainder too, and with them
    // the held inputs and the observers of the next period.
    for (int nu = 0; nu < mu; ++nu) {
      const Eigen::VectorXd at = c.int_abs[static_cast<std::size_t>(nu)] * w;
      const auto i = static_cast<std::size_t>(nu);
      out(xF) += std::abs(k.k1 * k.lambda_s[i] + k.k2 * k.a_s[i]) * at(zDs);
      out(xG) += std::abs(k.k3 * k.lambda_theta[i] + k.k4 * k.a_theta[i]) * at(zTh);
      out(xZs) += std::abs(k.a_s[i]) * at(zDs);
      out(xZt) += std::abs(k.a_theta[i]) * at(zTh);
    }
    return out;
  };
  return m;
}

}  // namespace shoal::design
