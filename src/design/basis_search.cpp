#include <cmath>
#include <limits>

#include <Eigen/LU>
#include <nlopt.hpp>

#include "design/comparison.h"

namespace shoal::design {

namespace {

struct Search {
  const SampledModel* model;
  std::vector<int> ones;  // the block structure searched (name kept from component-wise V)
  double margin;
  bool bounds_stage = false;
  Eigen::VectorXd scale;  // bounds of the certificate the second stage starts from
  LawCertificate best;
  double best_score = std::numeric_limits<double>::infinity();
};

// |e_i| <= sum over blocks of || X(i, block) || V_block, X = T^-1.
Eigen::MatrixXd block_to_state(const Eigen::MatrixXd& T, const std::vector<int>& blocks) {
  const Eigen::MatrixXd X = T.partialPivLu().inverse();
  Eigen::MatrixXd out(X.rows(), static_cast<Eigen::Index>(blocks.size()));
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    Eigen::Index at = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      out(i, static_cast<Eigen::Index>(b)) = X.block(i, at, 1, blocks[b]).norm();
      at += blocks[b];
    }
  }
  return out;
}

Eigen::MatrixXd unpack(const std::vector<double>& x, Eigen::Index n) {
  return Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n);
}

double objective(const std::vector<double>& x, std::vector<double>&, void* data) {
  auto* s = static_cast<Search*>(data);
  const auto n = static_cast<Eigen::Index>(std::sqrt(static_cast<double>(x.size())) + 0.5);
  const Eigen::MatrixXd T = unpack(x, n);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(T);
  if (!lu.isInvertible() || lu.rcond() < 1e-12) return 1e6;
  if (!s->bounds_stage) {
    const double rho = spectral_radius(comparison_matrix(*s->model, T, s->ones));
    return std::isfinite(rho) ? rho : 1e6;
  }
  const LawCertificate c = certify_with(*s->model, T, s->ones);
  if (!c.valid || c.rho > 1 - s->margin) {
    // Not a certificate yet: steer by the bounds the measurement errors
    // alone would give (the remainder closes once these are small enough).
    Eigen::VectorXd c_noise;
    const Eigen::MatrixXd M = comparison_matrix(*s->model, T, s->ones, &c_noise);
    const double rho = spectral_radius(M);
    if (!(rho < 1 - s->margin)) return 1e6 + rho;
    const auto nb = M.rows();
    const Eigen::VectorXd b = (Eigen::MatrixXd::Identity(nb, nb) - M).partialPivLu().solve(c_noise);
    return 1e3 * (1 + (block_to_state(T, s->ones) * b).sum());
  }
  const double score = (c.bounds.array() / s->scale.array()).sum() / static_cast<double>(n);
  if (score < s->best_score) {
    s->best_score = score;
    s->best = c;
  }
  return score;
}

std::vector<double> run(Search& s, const Eigen::MatrixXd& T0, int evaluations) {
  const auto n = T0.rows();
  std::vector<double> x(T0.data(), T0.data() + T0.size());
  nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(n * n));
  opt.set_min_objective(objective, &s);
  opt.set_maxeval(evaluations);
  opt.set_xtol_rel(1e-10);
  opt.set_initial_step(std::vector<double>(x.size(), 0.05));
  if (!s.bounds_stage) opt.set_stopval(0.5 * (1 - s.margin));  // contraction enough: go on to the bounds
  double f = 0;
  try {
    opt.optimize(x, f);
  } catch (const std::exception&) {
    // nlopt throws on roundoff-limited stops; x holds the best point met.
  }
  return x;
}

}  // namespace

LawCertificate search_basis(const SampledModel& model, const Eigen::MatrixXd& T0, const std::vector<int>& blocks,
                            int evaluations, double margin) {
  const auto n = static_cast<Eigen::Index>(model.states.size());
  Search s;
  s.model = &model;
  s.ones = blocks;
  s.margin = margin;
  Eigen::MatrixXd T = T0;
  for (Eigen::Index i = 0; i < n; ++i) T.row(i).normalize();  // rows scale out of rho and the bounds
  T = unpack(run(s, T, evaluations / 2), n);
  LawCertificate first = certify_with(model, T, s.ones);
  if (first.rho > 1 - margin) return first;
  s.bounds_stage = true;
  s.scale = first.valid ? Eigen::VectorXd(first.bounds.cwiseMax(1e-300)) : Eigen::VectorXd(Eigen::VectorXd::Ones(n));
  s.best = first;
  s.best_score = first.valid ? 1 : std::numeric_limits<double>::infinity();
  T = unpack(run(s, T, evaluations - evaluations / 2), n);
  if (!s.best.valid) return certify_with(model, T, s.ones);
  return s.best;
}

}  // namespace shoal::design
