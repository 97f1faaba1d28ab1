// Gathering's one-period model near its slot, with the sway velocity as a
// state (as formation_model.cpp), and its practical-stability certificate:
// a window certificate whose start set is the stated initial offset from
// the slot, and whose window set lies inside the keeping law's admissible
// set (docs/design.md).
//
// Where the law is linear: the speed command u_l - gamma a inside its clamp
// (|gamma a| below max_extra_speed and half the leader's speed), the follower
// on its slot's side of the leader's track (no drop-back, no crossing), no
// other vehicle within keep_clear (its own leader is checked over the
// transient by gathering_admission; the others are the mission's to keep
// away). The line of sight atan(-c / L) and its
// rate, fed forward, are linear to first order; the rest is the law's
// feedback slack. Coordinates, in the frame of the leader's course chi_l
// (Gatherer's along and across):
//     a'    = dV + (U cos dpsi - U_l - dV) + chi_l' (c + Y)
//     c'    = V dpsi + (U sin dpsi - V dpsi) + chi_l' (X - a)
//     dV'   = a_u F - kappa_u (dV - dV_k) - U_l'
//     dpsi' = (1 - q_r) r - q_v v - chi_l'
//     v'    = -V (q_r r + q_v v)
//     r'    = a_r G - rho_r (r - r_k) - rho_v (v - v_k)
// a, c: the offsets from the slot point along and across the leader's
// course; dV = u - U_l (U_l = |v_l|, the slot's speed); dpsi: the follower's
// course (psi + atan(v / u)) less the leader's; (X, Y): the slot's offset
// from the leader in that frame. Held over the period: the feedback force
// and torque, the sample values the damping acts against, and the leader's
// course rate chi_l' (a disturbance with its own bound, which the law's
// feedforward of the leader's yaw rate largely cancels: both are in the
// linear part).
//     F = k2 (dV + gamma a),
//     G = k4 (dpsi + c / L) + k5 (r - r_l + (V / L) dpsi)
// plus the navigation errors (s1 along, y1 across, du, psi, dr), which
// also reach the drag feedforward (d_u, d_r of the measured u and r): their
// columns carry its slope at the box's center, the rest is feedback slack.
// X, Y below are the slot's offsets from the leader as magnitudes.
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "control/formation.h"
#include "control/gathering.h"
#include "control/path_following.h"
#include "design/coefficients.h"
#include "design/laws.h"

namespace shoal::design {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// z: the moving states (also x, the state at the sample), then the held values.
enum Z : int { zA, zC, zDV, zPs, zRt, zV, zF, zG, zDVK, zRtK, zVK, zLc, kZ };
constexpr int kX = zV + 1;
// The noise: the follower's navigation errors, the leader's course rate
// (averaged over the period) and what the law's reading of it misses.
enum N : int { nS1, nY1, nDu, nPsi, nDr, nLc, nLb, kN };

// A bound on |e| inside the keeping law's admissible set (Gatherer::ready,
// which reads the measured state: the navigation errors are added): the
// distance to the slot below handover_ds, and the bearing error, the line
// of sight's turn plus the follower's course error, below handover_dtheta
// (and the slot, not its mirror ahead, within 2 handover_ds).
struct Handover {
  double dist = 0, bearing = 0;
  bool inside = false;
};
Handover handover(const Eigen::VectorXd& bound, const control::GatheringParams& gp, const MeasurementBounds& mb) {
  const control::Slot slot = control::Slot::left();
  Handover h;
  h.dist = std::hypot(bound(zA), bound(zC)) + std::hypot(mb.s1, mb.y1);
  h.bearing = h.dist < slot.distance ? std::asin(h.dist / slot.distance) + bound(zPs) + mb.psi : kInf;
  h.inside = h.dist < gp.handover_ds && h.bearing < gp.handover_dtheta;
  return h;
}

// The least distance from the follower to its leader while its offsets
// from the slot are within `bound` (the slot is X behind and Y beside the
// leader), less the navigation error of its own position.
double leader_distance(const Eigen::VectorXd& bound, const MeasurementBounds& mb) {
  const control::Slot slot = control::Slot::left();
  const double X = std::abs(slot.distance * std::cos(slot.bearing)), Y = std::abs(slot.distance * std::sin(slot.bearing));
  return std::hypot(X - std::min(bound(zA), X), Y - std::min(bound(zC), Y)) - std::hypot(mb.s1, mb.y1);
}

struct Center {
  double V = 0, a_u = 0, a_r = 0, q_r = 0, q_v = 0, kappa_u = 0, rho_r = 0, rho_v = 0;
  InputGainMap map;                 // the period's map over the input gains
  Eigen::MatrixXd exp_abs, whole;  // e^(|Z| h) and the integral of e^(|Z_zz| s) over the period
};

}  // namespace

SampledModel gathering_model(const control::Gains& g, const UncertaintyBox& box, const LawCertificate& leader) {
  SampledModel m;
  m.law = Law::gathering;
  m.states = {"a", "c", "dV", "dpsi", "r", "v"};
  const double h = g.h;
  const control::GatheringParams gp = g.gathering;
  const double k2 = gp.speed_feedback, k4 = gp.course_feedback, k5 = gp.rate_feedback;
  const double gamma = gp.speed_gain, L = gp.lookahead;
  const Coefficients co(box);
  const MeasurementBounds& mb = box.measurement;
  const control::Slot slot = control::Slot::left();  // the right slot is its mirror image
  const double X = std::abs(slot.distance * std::cos(slot.bearing)), Y = std::abs(slot.distance * std::sin(slot.bearing));
  auto leader_bound = [&leader](const char* name) { return leader.valid ? leader.bound_from_start(name) : kInf; };
  const double leader_du = leader_bound("du"), leader_v = leader_bound("v");
  const double u_hi = box.speed.hi + leader_du;
  const LeaderCourseRate lc = leader_course_rate(co, u_hi, leader_bound("dr"), leader_v, leader_bound("beta_step"),
                                                 leader.applied_torque_share() * g.saturation.torque, h);
  // The leader's course rate on average over a period, and the law's
  // reading of it (its yaw rate at the sample) against that average: its
  // side-slip rate and the rate's drift over half a period.
  const double lc_mean = lc.sample + lc.change * h / 2;
  const double lc_read = co.q_r.hi * lc.yaw_rate + co.q_v.hi * leader_v + lc.change * h / 2;
  m.noise = Eigen::VectorXd(kN);
  m.noise << mb.s1, mb.y1, mb.du, mb.psi, mb.dr, lc_mean, lc_read;
  m.param_names = {"a_u", "a_r"};
  m.force_sat = g.saturation.force;
  m.torque_sat = g.saturation.torque;
  m.force_gain = 0, m.torque_gain = 1;
  m.subsystems = {kX};
  m.lifts = {};
  m.window_lifts = {50, 100, 250, 500, 1000};
  m.target = [gp, mb](const Eigen::VectorXd& bound) { return handover(bound, gp, mb).inside; };
  m.start = Eigen::VectorXd::Zero(kX);
  m.start(zA) = box.gathering_along, m.start(zC) = box.gathering_across;
  // The law's branches stay out: the speed command inside its clamp, the
  // follower on its slot's side of the leader's track.
  const double u_l_lo = box.speed.lo - leader_du;
  m.limits = {{zA, std::min(gp.max_extra_speed, 0.5 * u_l_lo) / gamma - mb.s1}, {zC, Y - 1.0 - mb.y1}};

  const double V = box.speed.mid();
  // The feedforward's slopes in the measured surge and yaw rate at the
  // center (d_u(u_m) - d_u(u) adds to the force what k2 n_du does).
  const vehicle::Params& nom = box.nominal;
  const double eps = 1e-6;
  const double du_du = (vehicle::d_u(nom, V + eps, 0) - vehicle::d_u(nom, V - eps, 0)) / (2 * eps);
  const double dr_dr = (vehicle::d_r(nom, V, 0, eps) - vehicle::d_r(nom, V, 0, -eps)) / (2 * eps);
  m.force_row = Eigen::RowVectorXd::Zero(kX);
  m.force_row(zDV) = k2, m.force_row(zA) = k2 * gamma;
  m.force_noise = Eigen::RowVectorXd::Zero(kN);
  m.force_noise(nDu) = k2 + du_du, m.force_noise(nS1) = k2 * gamma;
  m.torque_row = Eigen::RowVectorXd::Zero(kX);
  m.torque_row(zPs) = k4 + k5 * V / L, m.torque_row(zC) = k4 / L, m.torque_row(zRt) = k5;
  m.torque_noise = Eigen::RowVectorXd::Zero(kN);
  m.torque_noise(nPsi) = k4 + k5 * V / L, m.torque_noise(nY1) = k4 / L, m.torque_noise(nDr) = k5 + dr_dr;
  m.torque_noise(nLc) = -k5, m.torque_noise(nLb) = k5;

  if (!co.usable() || !std::isfinite(leader_du) || !std::isfinite(leader_v) || !std::isfinite(lc_mean) ||
      box.leader_curvature > 0 || !(u_l_lo - std::min(gp.max_extra_speed, 0.5 * u_l_lo) > control::Gatherer::kMinSpeed) ||
      !(L > 0) || !(gamma > 0)) {
    m.params = {co.a_u, co.a_r};
    m.nominal = {co.a_u.mid(), co.a_r.mid()};
    m.step = [](const std::vector<double>&, Eigen::MatrixXd& A, Eigen::MatrixXd& E) {
      A = Eigen::MatrixXd::Identity(kX, kX);
      E = Eigen::MatrixXd::Zero(kX, kN);
    };
    m.remainder = [](const Eigen::VectorXd&) { return Eigen::VectorXd::Constant(kX, kInf); };
    return m;
  }

  Center c;
  c.V = V;
  c.a_u = co.a_u.mid(), c.a_r = co.a_r.mid(), c.q_r = co.q_r.mid(), c.q_v = co.q_v.mid();
  c.kappa_u = c.a_u * co.x_uu.mid() * 2 * V;
  c.rho_r = c.a_r * co.n_ur.mid() * V;
  c.rho_v = c.a_r * co.n_uv.mid() * V;
  auto continuous = [&](double a_u, double a_r) {
    Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(kZ, kZ);
    Z(zA, zDV) = 1;
    Z(zC, zPs) = V;
    Z(zDV, zF) = a_u, Z(zDV, zDV) = -c.kappa_u, Z(zDV, zDVK) = c.kappa_u;
    Z(zPs, zRt) = 1 - c.q_r, Z(zPs, zV) = -c.q_v, Z(zPs, zLc) = -1;
    Z(zV, zRt) = -V * c.q_r, Z(zV, zV) = -V * c.q_v;
    Z(zRt, zG) = a_r, Z(zRt, zRt) = -c.rho_r, Z(zRt, zRtK) = c.rho_r, Z(zRt, zV) = -c.rho_v, Z(zRt, zVK) = c.rho_v;
    return Z;
  };
  // x -> z at the sample (the law's force and torque from it), n -> z.
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(kZ, kX), Pn = Eigen::MatrixXd::Zero(kZ, kN);
  for (int i = 0; i < kX; ++i) P(i, i) = 1;
  P.row(zF) = m.force_row, P.row(zG) = m.torque_row;
  Pn.row(zF) = m.force_noise, Pn.row(zG) = m.torque_noise;
  P(zDVK, zDV) = P(zRtK, zRt) = P(zVK, zV) = 1;
  Pn(zLc, nLc) = 1;
  auto construct = [&](double a_u, double a_r, Eigen::MatrixXd& A, Eigen::MatrixXd& E) {
    const Eigen::MatrixXd Phi = (continuous(a_u, a_r) * h).exp().topRows(kX);
    A = Phi * P;
    E = Phi * Pn;
  };
  c.map = InputGainMap(c.a_u, c.a_r, construct);
  const Eigen::MatrixXd Z_abs = continuous(co.a_u.hi, co.a_r.hi).cwiseAbs();
  c.exp_abs = (Z_abs * h).exp();
  c.whole = exp_integral(Z_abs.topLeftCorner(kX, kX), h);
  m.params = {co.a_u, co.a_r};
  m.nominal = {c.a_u, c.a_r};
  m.step = [map = c.map](const std::vector<double>& p, Eigen::MatrixXd& A, Eigen::MatrixXd& E) { map.at(p, A, E); };

  // The torque the law applies beyond its linear row: the line of sight's
  // atan against c / L, and its fed-forward rate L c' / (L^2 + c^2) against
  // (V / L) dpsi, with c' = U sin(dpsi) + r_l (distance behind the leader),
  // all as the law reads them.
  const double dV_box = deviation(box.speed, V);
  const double leader_slip = leader_v * leader_v / (2 * u_l_lo);
  const double r_l = lc.yaw_rate;
  // The drag feedforward of the measured state against the linear columns:
  // d_u's curvature in u over the speed's spread and the error itself;
  // d_r's slope in u (through v and r) and its slope in r's change with u.
  const double x_uu = std::abs(nom.X_uu), n_uv = std::abs(nom.N_uv), n_ur = std::abs(nom.N_ur);
  auto speed_spread = [=](const Eigen::VectorXd& e) {
    const double slip = e(zV) * e(zV) / (2 * std::max(0.1, u_l_lo - e(zDV)));
    return dV_box + leader_du + leader_slip + e(zDV) + slip;  // |u - V| (and |U - V|)
  };
  auto force_slack = [=](const Eigen::VectorXd&e) {
    return x_uu * (2 * speed_spread(e) * mb.du + mb.du * mb.du);
  };
  auto torque_slack = [=](const Eigen::VectorXd& e) {
    const double cm = e(zC) + mb.y1, dm = e(zPs) + mb.psi;
    const double U = u_hi + leader_slip + e(zDV) + e(zV) * e(zV) / (2 * std::max(0.1, u_l_lo - e(zDV))) + mb.du;
    const double U_gap = speed_spread(e) + mb.du;
    const double behind = e(zA) + mb.s1 + X;
    const double x = cm / L;
    const double c_rate = U * std::sin(std::min(dm, M_PI / 2)) + r_l * behind;
    const double los = std::abs(k4) * x * x * x / 3;
    const double fed = std::abs(k5) * (c_rate * cm * cm / (L * L * L) +
                                       (U_gap * dm + U * dm * dm * dm / 6 + r_l * behind) / L);
    // The law's side-slip from the measured surge: |v| du / u^2 on its course.
    const double u_lo = std::max(0.1, u_l_lo - e(zDV) - mb.du);
    const double slip_read = (std::abs(k4) + std::abs(k5) * U / L) * e(zV) * mb.du / (u_lo * u_lo);
    const double drag = (n_uv * e(zV) + n_ur * (e(zRt) + mb.dr)) * mb.du + n_ur * speed_spread(e) * mb.dr;
    return los + fed + slip_read + drag;
  };
  m.feedback_slack = [force_slack, torque_slack](const Eigen::VectorXd& e) {
    return Eigen::Vector2d(force_slack(e), torque_slack(e));
  };

  const double leader_du_rate = co.a_u.hi * (leader.applied_force_share() * g.saturation.force +
                                             co.dX_uu * u_hi * u_hi +
                                             (co.dX_vv + 4 * magnitude(co.x_vv)) * leader_v * leader_v);
  const control::Saturation sat = g.saturation;
  const Eigen::VectorXd noise = m.noise;
  const Eigen::RowVectorXd Fr = m.force_row.cwiseAbs(), Fn = m.force_noise.cwiseAbs();
  const Eigen::RowVectorXd Gr = m.torque_row.cwiseAbs(), Gn = m.torque_noise.cwiseAbs();
  const double max_speed = box.nominal.max_speed;
  const double lc_change = lc.change;
  m.remainder = [c, co, box, sat, noise, Fr, Fn, Gr, Gn, force_slack, torque_slack, X, Y, V, u_hi, u_l_lo, dV_box,
                 leader_du, leader_slip, leader_du_rate, lc_mean, lc_change, gamma, max_speed, h](const Eigen::VectorXd& e) {
    const Eigen::VectorXd bad = Eigen::VectorXd::Constant(kX, kInf);
    const double F = std::min(Fr.dot(e) + Fn.dot(noise) + force_slack(e), sat.force);
    const double G = std::min(Gr.dot(e) + Gn.dot(noise) + torque_slack(e), sat.torque);
    // The speed command stays below the top speed, and the law's clamp on the force inactive.
    const double u_top = u_hi + leader_slip + gamma * (e(zA) + noise(nS1));
    if (u_top > max_speed || F > co.hat_m_u * (max_speed - (u_top + e(zDV) + noise(nDu))) / h) return bad;
    Eigen::VectorXd z0(kZ);
    z0 << e, F, G, e(zDV), e(zRt), e(zV), lc_mean;
    const Eigen::VectorXd free_env = c.exp_abs * z0, free_moved = free_env - z0;
    Eigen::VectorXd env, moved;
    auto rates = [&](const Eigen::VectorXd& w, Eigen::VectorXd& next) {
      const Eigen::VectorXd spread = c.whole * w;
      env = free_env.head(kX) + spread;
      moved = free_moved.head(kX) + spread;
      const double ui_lo = u_l_lo - env(zDV), ui_hi = u_hi + leader_slip + env(zDV);
      if (ui_lo < std::max(0.1, control::kSlipFadeTo) || env(zPs) > 0.5) return false;
      const double vi = env(zV), ri = env(zRt), d = env(zPs);
      const Interval u{ui_lo, ui_hi}, u2{2 * ui_lo, 2 * ui_hi};
      const double slip_speed = vi * vi / (2 * ui_lo);  // hypot(u, v) - u
      next.resize(kX);
      // The frame turns with the leader's course; its rate moves inside the period.
      const double lc_now = lc_mean + lc_change * h;
      next(zA) = slip_speed + ui_hi * d * d / 2 + lc_now * (env(zC) + Y);
      next(zC) = (dV_box + leader_du + leader_slip + env(zDV) + slip_speed) * d + ui_hi * d * d * d / 6 +
                 lc_now * (env(zA) + X);
      // The damping acts on u's change, dV's and the leader's speed's
      // (U_l moves by leader_du_rate h at most); the slack of the drag
      // feedforward of the measured surge is a force.
      next(zDV) = co.a_u.hi * (co.dX_uu * ui_hi * ui_hi + co.dX_vv * vi * vi) +
                  deviation(product(product(co.a_u, co.x_uu), u2), c.kappa_u) * moved(zDV) +
                  co.a_u.hi * magnitude(co.x_vv) * 2 * vi * moved(zV) + leader_du_rate +
                  co.a_u.hi * co.x_uu.hi * 2 * ui_hi * leader_du_rate * h + co.a_u.hi * force_slack(env);
      const double u_dot = co.a_u.hi * F + next(zDV) + c.kappa_u * moved(zDV);
      next(zV) = deviation(product(u, co.q_r), V * c.q_r) * ri + deviation(product(u, co.q_v), V * c.q_v) * vi +
                 co.q_vv.hi * vi * vi;
      const double v_dot = ui_hi * (co.q_r.hi * ri + co.q_v.hi * vi) + co.q_vv.hi * vi * vi;
      next(zPs) = deviation(co.q_r, c.q_r) * ri + deviation(co.q_v, c.q_v) * vi + co.q_vv.hi * vi * vi / ui_lo +
                  v_dot * vi * vi / (ui_lo * ui_lo * ui_lo) + vi * u_dot / (ui_lo * ui_lo) + lc_change * h;
      next(zRt) = yaw_rate_rest(co, u, vi, ri, moved(zDV), moved(zV), moved(zRt), c.rho_r, c.rho_v) +
                  co.a_r.hi * torque_slack(env);
      return next.allFinite() && next.maxCoeff() <= 1e6;
    };
    Eigen::VectorXd w;
    if (!verified_rates(rates, kX, w)) return bad;
    return Eigen::VectorXd(c.whole * w);
  };
  return m;
}

LawCertificate gathering_admission(LawCertificate cert, const control::Gains& g, const MeasurementBounds& mb) {
  if (!cert.valid) return cert;
  const Handover in = handover(cert.bounds, g.gathering, mb);
  // The keep-clear branch stays out: the follower's own leader beyond
  // keep_clear over the transient (other vehicles are the mission's to keep away).
  const double nearest = leader_distance(cert.transient.cwiseMax(cert.bounds), mb);
  if (!in.inside || cert.admissible_periods < 0) {
    cert.valid = false;
    cert.reason = fmt::format(
        "the window set is not inside the keeping law's admissible set (distance to the slot {:.3g} m, bearing error "
        "{:.3g} rad, as the law reads them; handover at {} m, {} rad)",
        in.dist, in.bearing, g.gathering.handover_ds, g.gathering.handover_dtheta);
  } else if (!(nearest > g.gathering.keep_clear)) {
    cert.valid = false;
    cert.reason = fmt::format(
        "the follower may come within keep_clear of its leader ({:.3g} m against {} m) inside the transient bound: "
        "the law then steers away, which the model leaves out",
        nearest, g.gathering.keep_clear);
  }
  return cert;
}

}  // namespace shoal::design
