#include "design/synthesis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlopt.hpp>

#include "design/laws.h"

namespace shoal::design {

namespace {

// The lifted comparison systems only: the T search of certify() costs a
// thousand times more and is kept for the final certificates. An invalid
// certificate gets its first pass's feedback shares in force_share and
// torque_share, so the search can steer out of saturation.
LawCertificate quick(SampledModel m) {
  m.search_evaluations = 0;
  LawCertificate c = certify(m);
  if (!c.valid && c.first_pass.size() == m.force_row.size()) {
    auto share = [&](const Eigen::RowVectorXd& row, const Eigen::RowVectorXd& noise_row, double level) {
      double total = row.cwiseAbs().dot(c.first_pass);
      if (noise_row.size() == m.noise.size()) total += noise_row.cwiseAbs().dot(m.noise);
      return level > 0 ? total / level : 0.0;
    };
    c.force_share = share(m.force_row, m.force_noise, m.force_sat);
    c.torque_share = share(m.torque_row, m.torque_noise, m.torque_sat);
  }
  return c;
}

using Scales = std::vector<std::pair<std::string, double>>;

double scaled_sum(const LawCertificate& c, const Eigen::VectorXd& b, const Scales& scales) {
  double sum = 0;
  for (const auto& [name, scale] : scales) {
    const auto at = std::find(c.states.begin(), c.states.end(), name) - c.states.begin();
    sum += b(at) / scale;
  }
  return sum / static_cast<double>(scales.size());
}

// Certified bounds relative to their scales, averaged; an invalid
// certificate costs more than any valid one, less the closer rho is to 1.
// While invalid the search steers by what the errors alone would give
// (`steer`: by default the same scales) and out of saturation.
double cost(const LawCertificate& c, const Scales& scales, double margin, const Scales* steer = nullptr) {
  if (!(c.rho < 1 - margin)) return 1e6 + std::min(c.rho, 1e3);
  const bool valid = c.valid;
  const Eigen::VectorXd& b = valid ? c.bounds : c.first_pass;
  if (b.size() != static_cast<Eigen::Index>(c.states.size())) return 1e5;
  if (valid) return scaled_sum(c, b, scales);
  const double over = std::max(0.0, c.force_share - 1) + std::max(0.0, c.torque_share - 1);
  return 1e3 * (1 + scaled_sum(c, b, steer ? *steer : scales) + over);
}

template <class F>
std::vector<double> minimize(F f, std::vector<double> x, const std::vector<double>& lo, const std::vector<double>& hi,
                             int evaluations) {
  struct Ctx {
    F* f;
  } ctx{&f};
  nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(x.size()));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_maxeval(evaluations);
  opt.set_xtol_rel(1e-6);
  opt.set_min_objective(
      [](const std::vector<double>& v, std::vector<double>&, void* data) { return (*static_cast<Ctx*>(data)->f)(v); },
      &ctx);
  double value = 0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    // roundoff-limited stop: x holds the best point met
  }
  return x;
}

const Scales kPathScales = {
    {"s1", 1.0}, {"du", 0.1}, {"y1", 1.0}, {"psi", 0.1}, {"dr", 0.05}};
const Scales kFormationScales = {{"ds", 1.0}, {"dtheta", 0.1}};
// What makes formation keeping's remainder close (measured, docs/design.md):
// the follower's own speed and course excursions (the second-order geometry
// is their product with the bearing error) and the feedback's size, not the
// distance alone. Scales of 0.01 (m/s, rad, rad/s) and the saturation levels.
Scales formation_steer(const control::Saturation& sat) {
  return {{"ds", 1.0}, {"dV", 0.01}, {"dtheta", 0.01}, {"dpsi", 0.01}, {"r", 0.01}, {"F", sat.force}, {"G", sat.torque}};
}
const Scales kAvoidanceScales = {{"s1", 1.0}, {"ds", 1.0}, {"y1", 1.0}, {"psi", 0.1}};

}  // namespace

void place_path_poles(const vehicle::Params& p, double speed, const std::vector<double>& s, const std::vector<double>& y,
                      control::PathFollowingGains& k) {
  // m_u s1'' = k1 s1 + k2 s1': s^2 - (k2/m_u) s - k1/m_u = (s - p1)(s - p2).
  k.k1 = -p.m_u() * s[0] * s[1];
  k.k2 = p.m_u() * (s[0] + s[1]);
  // m_r y1''' = k3 u_d y1 + k4 y1'/u_d ... through y1' = u_d psi, psi' = dr.
  k.k3 = p.m_r() * y[0] * y[1] * y[2] / speed;
  k.k4 = -p.m_r() * (y[0] * y[1] + y[0] * y[2] + y[1] * y[2]);
  k.k5 = p.m_r() * (y[0] + y[1] + y[2]);
}

SynthesisResult synthesize(const control::Gains& start, const UncertaintyBox& box, const SynthesisOptions& opt) {
  SynthesisResult r;
  r.gains = start;
  r.gains.certified = false;
  const double speed = box.speed.mid();

  // Path following: x = log(-pole), surge then yaw.
  auto pf_gains = [&](const std::vector<double>& x) {
    control::Gains g = r.gains;
    std::vector<double> p(5);
    for (int i = 0; i < 5; ++i) p[static_cast<std::size_t>(i)] = -std::exp(x[static_cast<std::size_t>(i)]);
    place_path_poles(box.nominal, speed, {p[0], p[1]}, {p[2], p[3], p[4]}, g.path_following);
    return g;
  };
  auto pf_cost = [&](const std::vector<double>& x) {
    return cost(quick(path_following_model(pf_gains(x), box)), kPathScales, opt.margin);
  };
  // Start: well-separated poles a decade below the sampling rate.
  std::vector<double> x0 = {std::log(0.3), std::log(0.6), std::log(0.25), std::log(0.5), std::log(1.0)};
  // Poles up to 1.2 1/s: a sixth of the sampling rate 1/h, so the zero-order hold stays a small lag.
  const std::vector<double> lo(5, std::log(0.02)), hi(5, std::log(1.2));
  std::vector<double> x = minimize(pf_cost, x0, lo, hi, opt.evaluations);
  r.gains = pf_gains(x);
  r.path_poles.clear();
  for (double v : x) r.path_poles.push_back(-std::exp(v));
  const LawCertificate pf = certify(path_following_model(r.gains, box));

  if (pf.valid && !opt.path_following_only) {
    // Formation: x = (log k1..k4, b_s, b_theta).
    auto f_gains = [&](const std::vector<double>& v) {
      control::Gains g = r.gains;
      g.formation.k1 = std::exp(v[0]);
      g.formation.k2 = std::exp(v[1]);
      g.formation.k3 = std::exp(v[2]);
      g.formation.k4 = std::exp(v[3]);
      g.formation.b_s = v[4];
      g.formation.b_theta = v[5];
      return g;
    };
    const Scales steer = formation_steer(r.gains.saturation);
    auto f_cost = [&](const std::vector<double>& v) {
      const LawCertificate c = quick(formation_model(f_gains(v), box, pf));
      // With a stated start shape, the largest share of it first (a
      // certified region of attraction towards the handover set), then the
      // bounds: a share of 2^(-1/4) less costs more than the bounds vary.
      const double shortfall = c.valid && box.formation_start.stated ? 1 - c.start_share : 0.0;
      const double headroom = c.valid && box.formation_start.stated ? c.force_share + c.torque_share : 0.0;
      return cost(c, kFormationScales, opt.margin, &steer) + 10 * shortfall + headroom;
    };
    const control::FormationGains& f = r.gains.formation;
    std::vector<double> v0 = {std::log(std::max(f.k1, 1.0)), std::log(std::max(f.k2, 1.0)),
                              std::log(std::max(f.k3, 1.0)), std::log(std::max(f.k4, 1.0)), f.b_s, f.b_theta};
    const std::vector<double> flo = {std::log(1.0), std::log(1.0), std::log(1.0), std::log(1.0), 0.0, 0.0};
    const std::vector<double> fhi = {std::log(1e5), std::log(1e5), std::log(1e5), std::log(1e5), 0.95, 0.95};
    r.gains = f_gains(minimize(f_cost, v0, flo, fhi, opt.evaluations));

    // Avoidance in formation: x = log k6.
    auto a_gains = [&](const std::vector<double>& v) {
      control::Gains g = r.gains;
      g.path_following.k6 = std::exp(v[0]);
      return g;
    };
    auto a_cost = [&](const std::vector<double>& v) {
      return cost(quick(avoidance_model(a_gains(v), box, pf)), kAvoidanceScales, opt.margin);
    };
    r.gains = a_gains(minimize(a_cost, {std::log(std::max(r.gains.path_following.k6, 1.0))}, {std::log(1.0)},
                               {std::log(1e4)}, opt.evaluations / 4));
  }
  r.certificates = certify_all(r.gains, box);
  r.valid = std::all_of(r.certificates.begin(), r.certificates.end(), [](const LawCertificate& c) { return c.valid; });
  r.gains.certified = r.valid;
  return r;
}

}  // namespace shoal::design
