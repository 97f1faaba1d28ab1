// Gathering's model and certificate (practical stability: its inner loops,
// still modelled with the sway bounded by invariance and the side-slip
// assumed, and the approach's comparison system), and certify_all. The other
// laws' models: path_following_model.cpp (path following, avoidance in
// formation) and formation_model.cpp.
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
    // The law's top-speed clamp on the force must stay inactive.
    if (F > box.nominal.m_u() * (box.nominal.max_speed - u_hi) / h) return invalid(3);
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

// The approach for one sector bound sigma of the inner loops' saturation,
// with one inner certificate (its T serves the whole approach).
// A failed approach reports in `periods` the period it failed at.
LawCertificate approach(const control::Gains& g, const UncertaintyBox& box, double sigma, const SampledModel& inner,
                        LawCertificate cert, const std::shared_ptr<CommandRates>& rates, const LawCertificate& pf) {
  const control::GatheringParams& gp = g.gathering;
  const double h = g.h, L = gp.lookahead;
  const double v_max = box.speed.hi + gp.max_extra_speed;  // fastest the follower is asked to go
  // Along the approach the errors grow past the inner absorbing set, and
  // the linear comparison system holds only while the raw feedback stays
  // inside its sector (sigma times the saturation level; sigma = 1: no
  // saturation at all).
  auto feedback_level = [&](const Eigen::RowVectorXd& row, const Eigen::RowVectorXd& noise, const Eigen::VectorXd& e) {
    return row.cwiseAbs().dot(e) + noise.cwiseAbs().dot(inner.noise);
  };
  const std::vector<int> ones(3, 1);
  cert.periods = 0;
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
        // The leader's errors at every sample (its transient bounds).
        const double eps_u = e(0), eps_chi = e(1) + pf.bound_from_start("psi");
        const double room = gp.handover_dtheta - eps_chi;
        const double rho_h = room > 0 ? 0.999 * std::min(gp.handover_ds, slot.distance * std::sin(room)) : 0.0;
        if (k > 0 && std::hypot(a, c) <= rho_h) break;
        if (k > 200000) {
          cert.valid = false;
          cert.reason = "the gathering comparison system does not reach the admissible set";
          cert.periods = k;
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
        // |a'| is at most the fastest of the two ways the along offset
        // moves (the worst-case progress above is the slowest), plus the
        // leader's own speed error; the line of sight turns with c' and
        // with the leader's course (its rate bound).
        const double fastest = std::max(std::abs(along_rate), speed + eps_u - leader_speed * std::cos(eps_chi)) +
                               pf.bound_from_start("du");
        rates->speed = gp.speed_gain * (fastest + eps_u);
        rates->course = L * c_rate / (L * L + c * c) + pf.bound_from_start("dr");
        const double force = feedback_level(inner.force_row, inner.force_noise, e),
                     torque = feedback_level(inner.torque_row, inner.torque_noise, e);
        if (force > inner.force_sat || torque > inner.torque_sat) {
          cert.valid = false;
          cert.reason = fmt::format(
              "the inner loops' feedback leaves its sector at period {} (force {:.2f}, torque {:.2f} times the saturation level, "
              "the sector allows {})",
              k,
              force / g.saturation.force, torque / g.saturation.torque, sigma);
          cert.periods = k;
          return cert;
        }
        cert.force_share = std::max(cert.force_share, force / inner.force_sat);
        cert.torque_share = std::max(cert.torque_share, torque / inner.torque_sat);
        const Eigen::VectorXd w = inner.remainder(e);
        if (!w.allFinite()) {
          cert.valid = false;
          cert.reason = "the inner loops leave the region where their remainder bounds hold";
          cert.periods = k;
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

namespace {

// The approach for one sector bound, tried with each valid one-period
// inner certificate: the one with the smallest bounds for still commands
// need not be the one that carries the approach (one block over both loops
// lets the speed command's ramp inflate the course error's bound). The
// first that reaches the admissible set, else the one that got furthest.
LawCertificate certify_gathering_in(const control::Gains& g, const UncertaintyBox& box, double sigma,
                                    const LawCertificate& pf) {
  auto rates = std::make_shared<CommandRates>();
  const SampledModel inner = with_sector(gathering_inner_model(g, box, rates), sigma, sigma);
  LawCertificate furthest;
  bool tried = false;
  for (LawCertificate& c : certificate_candidates(inner)) {
    if (!c.valid || c.lift != 1) continue;
    LawCertificate r = approach(g, box, sigma, inner, std::move(c), rates, pf);
    if (r.valid) return r;
    if (!tried || r.periods > furthest.periods) furthest = std::move(r);
    tried = true;
  }
  return tried ? furthest : certify(inner);
}

}  // namespace

LawCertificate certify_gathering(const control::Gains& g, const UncertaintyBox& box) {
  const LawCertificate pf = certify(path_following_model(g, box));
  if (!pf.valid) {
    LawCertificate c;
    c.law = Law::gathering;
    c.reason = "needs a valid path-following certificate for the leader";
    return c;
  }
  // No saturation first; then sector bounds that let the feedback exceed
  // its level by 2 and 4 (the loops' gain then falls to a half, a quarter).
  LawCertificate first;
  std::string why;
  for (double sigma : {1.0, 2.0, 4.0}) {
    LawCertificate c = certify_gathering_in(g, box, sigma, pf);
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
