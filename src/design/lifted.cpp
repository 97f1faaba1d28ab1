#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <fmt/format.h>

#include "design/comparison.h"

namespace shoal::design {

// A and E at the sub-box's center, and the entry-wise radius around it:
// the entries are multilinear in the parameters, so |A(p) - A(center)| is
// largest at a vertex. Taking the center value (not the midrange) keeps the
// certificate monotone: a box shrunk about its center has a smaller radius.
void enclose(const SampledModel& m, const std::vector<Interval>& box, Eigen::MatrixXd& A_c, Eigen::MatrixXd& A_r,
             Eigen::MatrixXd& E_c, Eigen::MatrixXd& E_r) {
  Eigen::MatrixXd a, e;
  std::vector<double> p(box.size());
  for (std::size_t i = 0; i < box.size(); ++i) p[i] = box[i].mid();
  m.step(p, A_c, E_c);
  A_r = Eigen::MatrixXd::Zero(A_c.rows(), A_c.cols());
  E_r = Eigen::MatrixXd::Zero(E_c.rows(), E_c.cols());
  for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << box.size()); ++mask) {
    for (std::size_t i = 0; i < box.size(); ++i) p[i] = (mask >> i) & 1u ? box[i].hi : box[i].lo;
    m.step(p, a, e);
    A_r = A_r.cwiseMax((a - A_c).cwiseAbs());
    E_r = E_r.cwiseMax((e - E_c).cwiseAbs());
  }
}

std::vector<std::vector<Interval>> sub_boxes(const SampledModel& model, int subdivisions, std::vector<int>* pieces) {
  const int S = std::max(1, subdivisions);
  const std::size_t np = model.params.size();
  std::vector<int> cuts(np, S);
  for (std::size_t i = 0; i < np && i < model.cuts.size(); ++i) cuts[i] = S * std::max(1, model.cuts[i]);
  // A sector-widened input gain stands for theta times the gain, theta
  // changing every period: a union over its pieces would not hold.
  auto whole = [&](int param, double sector) {
    if (sector != 1 && param >= 0 && static_cast<std::size_t>(param) < np) cuts[static_cast<std::size_t>(param)] = 1;
  };
  whole(model.force_gain, model.force_sector);
  whole(model.torque_gain, model.torque_sector);
  std::size_t boxes = 1;
  for (std::size_t i = 0; i < np; ++i) boxes *= static_cast<std::size_t>(cuts[i]);
  std::vector<std::vector<Interval>> out(boxes, std::vector<Interval>(np));
  for (std::size_t k = 0; k < boxes; ++k) {
    std::size_t code = k;
    for (std::size_t i = 0; i < np; ++i) {
      const int P = cuts[i];
      const int piece = static_cast<int>(code % static_cast<std::size_t>(P));
      code /= static_cast<std::size_t>(P);
      const Interval& full = model.params[i];
      const double w = (full.hi - full.lo) / P;
      out[k][i] = {full.lo + piece * w, piece + 1 == P ? full.hi : full.lo + (piece + 1) * w};
    }
  }
  if (pieces) *pieces = cuts;
  return out;
}

LiftPowers lift_powers(const SampledModel& m, const std::vector<Interval>& box, int N) {
  const auto n = static_cast<Eigen::Index>(m.states.size());
  LiftPowers p;
  enclose(m, box, p.A_c, p.A_r, p.E_c, p.E_r);
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n);
  for (int j = 0; j <= N; ++j) {
    p.U.push_back(P.cwiseAbs());
    p.G.push_back(m.noise.size() ? Eigen::VectorXd(((P * p.E_c).cwiseAbs() + P.cwiseAbs() * p.E_r) * m.noise)
                                 : Eigen::VectorXd(Eigen::VectorXd::Zero(n)));
    P = P * p.A_c;
  }
  return p;
}

LawCertificate lifted_frame(const SampledModel& m, const LiftPowers& p, int N) {
  const auto n = static_cast<Eigen::Index>(m.states.size());
  LawCertificate cert;
  cert.law = m.law;
  cert.states = m.states;
  cert.force_sector = m.force_sector, cert.torque_sector = m.torque_sector;
  cert.blocks.assign(static_cast<std::size_t>(n), 1);
  cert.T = Eigen::MatrixXd::Identity(n, n);
  cert.lift = N;
  cert.M = p.U.back();
  cert.rho = spectral_radius(cert.M);
  cert.absorbing = cert.bounds = Eigen::VectorXd::Zero(n);
  if (!(cert.rho < 1)) cert.reason = rho_refusal(cert.rho);
  return cert;
}

namespace {

// The lifted certificate of one sub-box. With A = A_c + D, |D| <= A_r, the
// loop is e_k+1 = A_c e_k + (D e_k + E n_k + w_k): the deviation from the
// center joins the remainder, and the center's exact powers carry the rest.
LawCertificate lifted_box(const SampledModel& model, const std::vector<Interval>& box, int N) {
  const auto n = static_cast<Eigen::Index>(model.states.size());
  const LiftPowers lp = lift_powers(model, box, N);
  const Eigen::MatrixXd &A_c = lp.A_c, &A_r = lp.A_r, &E_c = lp.E_c, &E_r = lp.E_r;
  const std::vector<Eigen::MatrixXd>& U = lp.U;
  const std::vector<Eigen::VectorXd>& G = lp.G;
  LawCertificate cert = lifted_frame(model, lp, N);
  auto fail = [&](std::string why) {
    cert.valid = false;
    cert.reason = std::move(why);
    return cert;
  };
  if (!(cert.rho < 1)) return cert;
  const auto lu = (Eigen::MatrixXd::Identity(n, n) - cert.M).partialPivLu();

  // From a bound `all` on every sample's errors: the per-period disturbance
  // d = |D| all + w(all), the lifted offset c = sum_j (G_j + U_j d), the
  // bound b at the lifted steps and the bound on every sample between.
  struct Pass {
    Eigen::VectorXd b, all, c;
    bool ok = true;
  };
  auto pass = [&](const Eigen::VectorXd& all, const Eigen::VectorXd* b_given) {
    Pass r;
    const Eigen::VectorXd w = model.remainder(all);
    r.ok = w.allFinite();
    const Eigen::VectorXd d = A_r * all + (r.ok ? w : Eigen::VectorXd::Zero(n));
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    std::vector<Eigen::VectorXd> partial(static_cast<std::size_t>(N + 1), c);
    for (int i = 1; i <= N; ++i) {
      const auto j = static_cast<std::size_t>(i - 1);
      c += G[j] + U[j] * d;
      partial[static_cast<std::size_t>(i)] = c;
    }
    r.c = c;
    r.b = b_given ? *b_given : Eigen::VectorXd(lu.solve(c));
    r.all = r.b;
    for (int i = 1; i <= N; ++i)
      r.all = r.all.cwiseMax(U[static_cast<std::size_t>(i)] * r.b + partial[static_cast<std::size_t>(i)]);
    return r;
  };
  Pass p = pass(Eigen::VectorXd::Zero(n), nullptr);
  cert.first_pass = p.all;
  bool converged = false;
  for (int it = 0; it < 1000; ++it) {
    const Pass next = pass(p.all, nullptr);
    if (!next.ok) return fail("the errors leave the region where the remainder bounds hold");
    if (!next.all.allFinite() || next.all.maxCoeff() > 1e6)
      return fail("the remainder bounds do not close (fixed point diverges)");
    const double change = (next.all - p.all).cwiseAbs().maxCoeff();
    p = next;
    if (change <= 1e-12 * std::max(1.0, p.all.maxCoeff())) {
      converged = true;
      break;
    }
  }
  if (!converged) return fail("the remainder bounds do not close (no fixed point within 1000 iterations)");
  // Invariance just above the fixed point: if |e| <= b at a lifted step and
  // the remainder holds for |e| <= all, the next lifted step is again <= b
  // and every sample between stays <= all.
  // Inflated by (1 + d) b* + (I - M)^-1 eps: then M b + c(b*) <= b - eps,
  // room for the remainder's growth over the inflation (a constant slack
  // could fail where rows of M sum above 1).
  const Eigen::VectorXd slack = lu.solve(Eigen::VectorXd::Constant(n, 1e-12));
  const Eigen::VectorXd b = p.b * (1 + 1e-6) + slack;
  // The bound between lifted steps from b, approached from above: a bound
  // `all` the remainder is evaluated at must contain what it yields.
  Eigen::VectorXd all = p.all * (1 + 1e-6);
  Pass check;
  bool contained = false;
  for (int k = 0; k < 20 && !contained; ++k) {
    check = pass(all, &b);
    if (!check.ok) return fail("the errors leave the region where the remainder bounds hold");
    contained = (check.all.array() <= all.array()).all();
    if (!contained) all = check.all * (1 + 1e-9);
  }
  if (!contained) return fail("the absorbing set is not invariant (the bound between lifted steps does not close)");
  cert.c = check.c;
  if (((cert.M * b + cert.c).array() > b.array()).any() || (check.all.array() > all.array()).any())
    return fail("the absorbing set is not invariant (M b + c(b) <= b fails)");
  cert.absorbing = b;
  cert.bounds = all;
  // The feedback terms on the set, with the center's signed powers (a row
  // of gains over correlated errors is far below the sum of its parts):
  // k e_k+i = k A_c^i e_k + sum_j k A_c^j (E n + D e + w), the largest over
  // i = 0..N. The measurement errors of the sample itself are added.
  const Eigen::VectorXd d = A_r * all + model.remainder(all);
  auto feedback = [&](const Eigen::RowVectorXd& k, const Eigen::RowVectorXd& k_noise) {
    if (k.size() != n) return 0.0;
    Eigen::RowVectorXd kP = k;
    double sum = 0, worst = 0;
    for (int i = 0; i <= N; ++i) {
      worst = std::max(worst, kP.cwiseAbs().dot(b) + sum);
      if (model.noise.size()) sum += (kP * E_c).cwiseAbs().dot(model.noise) + kP.cwiseAbs() * E_r * model.noise;
      sum += kP.cwiseAbs().dot(d);
      kP = kP * A_c;
    }
    return worst + (k_noise.size() ? k_noise.cwiseAbs().dot(model.noise) : 0.0);
  };
  cert.force_share = model.force_sat > 0 ? feedback(model.force_row, model.force_noise) / model.force_sat : 0.0;
  cert.torque_share = model.torque_sat > 0 ? feedback(model.torque_row, model.torque_noise) / model.torque_sat : 0.0;
  cert.valid = true;
  return cert;
}

}  // namespace

LawCertificate certify_lifted(const SampledModel& model, int periods, int subdivisions) {
  const int N = std::max(1, periods), S = std::max(1, subdivisions);
  std::vector<int> pieces;
  const std::vector<std::vector<Interval>> subs = sub_boxes(model, S, &pieces);
  LawCertificate out;
  double force = 0, torque = 0;  // the feedback's largest shares of their levels
  for (std::size_t k = 0; k < subs.size(); ++k) {
    const std::vector<Interval>& sub = subs[k];
    LawCertificate c = lifted_box(model, sub, N);
    if (k == 0) out.first_pass = c.first_pass;
    else if (c.first_pass.size() == out.first_pass.size()) out.first_pass = out.first_pass.cwiseMax(c.first_pass);
    if (!c.valid) {
      c.cuts = pieces;
      c.first_pass = out.first_pass;
      c.subdivisions = S;
      return c;
    }
    // The union: every bound the largest of any sub-box; M, c, rho of the
    // sub-box with the largest rho (reported).
    force = std::max(force, c.force_share);
    torque = std::max(torque, c.torque_share);
    if (k == 0) {
      out = c;
    } else {
      out.bounds = out.bounds.cwiseMax(c.bounds);
      out.absorbing = out.absorbing.cwiseMax(c.absorbing);
      if (c.rho > out.rho) out.M = c.M, out.c = c.c, out.rho = c.rho;
    }
  }
  out.subdivisions = S;
  out.cuts = pieces;
  const Eigen::VectorXd all = out.bounds;  // the states' bounds (the slack is added below)
  // Each sub-box's feedback share (lifted_box), the largest.
  out.force_share = force;
  out.torque_share = torque;
  if (model.feedback_slack) {
    const Eigen::Vector2d extra = model.feedback_slack(all);
    if (model.force_sat > 0) out.force_share += extra(0) / model.force_sat;
    if (model.torque_sat > 0) out.torque_share += extra(1) / model.torque_sat;
  }
  if (out.force_share > 1 || out.torque_share > 1) {
    out.valid = false;
    out.reason = fmt::format("saturation may be active on the absorbing set (force {:.2f}, torque {:.2f} of the level)",
                             out.force_share, out.torque_share);
    return out;
  }
  // The law's own variables (the state's bound and the slack), against the nested limits.
  if (model.output_slack) out.bounds += model.output_slack(all);
  for (const auto& [i, level] : model.limits)
    if (out.bounds(i) > level) {
      out.valid = false;
      out.reason = fmt::format("'{}' may reach its nested saturation ({:.3g} > {:.3g})",
                               model.states[static_cast<std::size_t>(i)], out.bounds(i), level);
      return out;
    }
  return out;
}

}  // namespace shoal::design
