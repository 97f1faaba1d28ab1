#include "design/comparison.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <fmt/format.h>

namespace shoal::design {

namespace {

std::vector<int> block_starts(const std::vector<int>& blocks) {
  std::vector<int> s;
  int at = 0;
  for (int b : blocks) {
    s.push_back(at);
    at += b;
  }
  return s;
}

double matrix_norm2(const Eigen::MatrixXd& m) {
  if (m.size() == 1) return std::abs(m(0, 0));
  return Eigen::JacobiSVD<Eigen::MatrixXd>(m).singularValues()(0);
}

// Block-wise norms: out(b, c) = || m(rows of block b, cols of block c) ||_2.
Eigen::MatrixXd block_norms(const Eigen::MatrixXd& m, const std::vector<int>& row_blocks,
                            const std::vector<int>& col_blocks) {
  const auto rs = block_starts(row_blocks), cs = block_starts(col_blocks);
  Eigen::MatrixXd out(row_blocks.size(), col_blocks.size());
  for (std::size_t b = 0; b < row_blocks.size(); ++b)
    for (std::size_t c = 0; c < col_blocks.size(); ++c)
      out(b, c) = matrix_norm2(m.block(rs[b], cs[c], row_blocks[b], col_blocks[c]));
  return out;
}

std::vector<double> vertex(const SampledModel& m, std::uint64_t mask) {
  std::vector<double> p(m.params.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = (mask >> i) & 1u ? m.params[i].hi : m.params[i].lo;
  return p;
}

}  // namespace

Eigen::MatrixXd block_norm_map(const Eigen::MatrixXd& m, const std::vector<int>& row_blocks,
                               const std::vector<int>& col_blocks) {
  return block_norms(m, row_blocks, col_blocks);
}

const char* law_name(Law law) {
  switch (law) {
    case Law::path_following: return "path_following";
    case Law::formation: return "formation";
    case Law::avoidance: return "avoidance";
    case Law::gathering: return "gathering";
  }
  return "?";
}

bool parse_law(const std::string& name, Law* law) {
  for (Law l : {Law::path_following, Law::formation, Law::avoidance, Law::gathering})
    if (name == law_name(l)) return *law = l, true;
  return false;
}

std::string rho_refusal(double rho) { return fmt::format("rho(M) = {:.6f} >= 1: no robust dissipativity", rho); }

double LawCertificate::bound(const std::string& name) const {
  for (std::size_t i = 0; i < states.size(); ++i)
    if (states[i] == name) return bounds(static_cast<Eigen::Index>(i));
  throw std::out_of_range(fmt::format("{} certificate has no state '{}'", law_name(law), name));
}

double LawCertificate::bound_from_start(const std::string& name) const {
  const double b = bound(name);
  if (!window) return b;
  for (std::size_t i = 0; i < states.size(); ++i)
    if (states[i] == name && static_cast<Eigen::Index>(i) < transient.size())
      return std::max(b, transient(static_cast<Eigen::Index>(i)));
  return b;
}

Eigen::VectorXd LawCertificate::edge_point(const std::vector<double>& angles) const {
  Eigen::VectorXd v(T.rows());
  int at = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const double a = b < angles.size() ? angles[b] : 0.0;
    if (blocks[b] == 1) {
      v(at) = std::cos(a) >= 0 ? absorbing(b) : -absorbing(b);
    } else {  // a direction in the block's first two coordinates: still at norm absorbing(b)
      v.segment(at, blocks[b]).setZero();
      v(at) = absorbing(b) * std::cos(a);
      v(at + 1) = absorbing(b) * std::sin(a);
    }
    at += blocks[b];
  }
  return T.partialPivLu().solve(v);
}

double spectral_radius(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return 0;
  return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues().cwiseAbs().maxCoeff();
}

void discretize_nilpotent(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& B0, double tau, Eigen::MatrixXd& Phi,
                          Eigen::MatrixXd& Gamma) {
  const auto n = A0.rows();
  Phi = Eigen::MatrixXd::Identity(n, n);
  Gamma = B0 * tau;
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n);
  double f = 1;
  for (int m = 1; m <= n; ++m) {
    P = P * A0;
    f *= tau / m;
    Phi += P * f;
    Gamma += P * B0 * (f * tau / (m + 1));
  }
}

Eigen::MatrixXd abs_integral(const Eigen::MatrixXd& A0_abs, double h) {
  const auto n = A0_abs.rows();
  Eigen::MatrixXd out = Eigen::MatrixXd::Identity(n, n) * h, P = Eigen::MatrixXd::Identity(n, n);
  double f = h;
  for (int m = 1; m <= n; ++m) {
    P = P * A0_abs;
    f *= h / (m + 1);
    out += P * f;
  }
  return out;
}

namespace {

// Real modal basis of A: one block per real eigenvalue, one per complex
// pair. False when A has no well-conditioned modal basis (repeated poles).
bool modal_basis(const Eigen::MatrixXd& A, Eigen::MatrixXd* T, std::vector<int>* blocks) {
  const auto n = A.rows();
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  Eigen::MatrixXd X(n, n);
  blocks->clear();
  Eigen::Index col = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::complex<double> l = es.eigenvalues()(i);
    const Eigen::VectorXcd v = es.eigenvectors().col(i);
    if (std::abs(l.imag()) <= 1e-10) {
      if (col >= n) return false;
      X.col(col++) = v.real().normalized();
      blocks->push_back(1);
    } else if (l.imag() > 0) {
      if (col + 1 >= n) return false;
      const double s = std::sqrt(v.real().squaredNorm() + v.imag().squaredNorm());
      X.col(col++) = v.real() / s;
      X.col(col++) = v.imag() / s;
      blocks->push_back(2);
    }
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(X);
  if (col != n || !lu.isInvertible() || lu.rcond() < 1e-9) return false;
  *T = lu.inverse();
  return true;
}

// One quadratic Lyapunov function per subsystem of the nominal A (the
// diagonal blocks): V_b = |L_b' e_b| with A_b' P_b A_b - P_b = -I, P_b = L_b L_b'.
// False when a diagonal block is not Schur stable.
bool lyapunov_basis(const Eigen::MatrixXd& A, const std::vector<int>& subsystems, Eigen::MatrixXd* T) {
  const auto n = A.rows();
  *T = Eigen::MatrixXd::Zero(n, n);
  Eigen::Index at = 0;
  for (int size : subsystems) {
    const Eigen::MatrixXd Ab = A.block(at, at, size, size);
    if (spectral_radius(Ab) >= 1) return false;
    // vec(P) from (I - Ab' (x) Ab') vec(P) = vec(I).
    const int m = size * size;
    Eigen::MatrixXd K = Eigen::MatrixXd::Identity(m, m);
    for (int i = 0; i < size; ++i)
      for (int j = 0; j < size; ++j)
        for (int k = 0; k < size; ++k)
          for (int l = 0; l < size; ++l) K(i + j * size, k + l * size) -= Ab(k, i) * Ab(l, j);
    const Eigen::VectorXd p = K.partialPivLu().solve(Eigen::MatrixXd::Identity(size, size).reshaped());
    Eigen::MatrixXd P = p.reshaped(size, size);
    P = 0.5 * (P + P.transpose());
    Eigen::LLT<Eigen::MatrixXd> llt(P);
    if (llt.info() != Eigen::Success) return false;
    T->block(at, at, size, size) = llt.matrixL().transpose();
    at += size;
  }
  return at == n;
}

// Smaller is better: the certified bounds relative to the measurement-free
// scale of each state (invalid certificates last).
double score(const LawCertificate& c) {
  if (!c.valid) return std::numeric_limits<double>::infinity();
  // A window certificate's bounds hold once it is entered, its transient
  // from the start: both count (the others' bounds are both).
  return c.window ? c.bounds.sum() + c.transient.sum() : 2 * c.bounds.sum();
}

}  // namespace

std::vector<LawCertificate> certificate_candidates(const SampledModel& model) {
  const auto n = static_cast<Eigen::Index>(model.states.size());
  Eigen::MatrixXd A, E, T;
  model.step(model.nominal, A, E);
  std::vector<LawCertificate> tries;
  // Only the window forms show entry from a stated start set.
  if (model.start.size() > 0) {
    for (int lift : model.window_lifts) tries.push_back(certify_window(model, lift, model.subdivisions));
    if (!tries.empty()) return tries;
  }
  std::vector<int> blocks;
  if (modal_basis(A, &T, &blocks)) tries.push_back(certify_with(model, T, blocks));
  if (!model.subsystems.empty() && lyapunov_basis(A, model.subsystems, &T))
    tries.push_back(certify_with(model, T, model.subsystems));
  tries.push_back(certify_with(model, Eigen::MatrixXd::Identity(n, n), std::vector<int>(static_cast<std::size_t>(n), 1)));
  // Searched T, started from the modal one: component-wise V, one block per
  // subsystem, one block for all (a skew coupling such as the Frenet frame's
  // rotation costs nothing in a Euclidean block but its full size across blocks).
  if (model.search_evaluations > 0 && modal_basis(A, &T, &blocks)) {
    std::vector<std::vector<int>> structures = {std::vector<int>(static_cast<std::size_t>(n), 1), {static_cast<int>(n)}};
    if (!model.subsystems.empty()) structures.push_back(model.subsystems);
    for (const auto& b : structures) tries.push_back(search_basis(model, T, b, model.search_evaluations, 0.01));
  }
  for (int lift : model.lifts) tries.push_back(certify_lifted(model, lift, model.subdivisions));
  for (int lift : model.window_lifts) tries.push_back(certify_window(model, lift, model.subdivisions));
  return tries;
}

LawCertificate certify(const SampledModel& model) {
  const std::vector<LawCertificate> tries = certificate_candidates(model);
  // From a scalable start set the larger share wins first, then the bounds.
  auto better = [](const LawCertificate& a, const LawCertificate& b) {
    if (a.valid && b.valid && a.start_share != b.start_share) return a.start_share > b.start_share;
    return score(a) < score(b) || (!b.valid && !a.valid && a.rho < b.rho);
  };
  std::size_t best = 0;
  for (std::size_t i = 1; i < tries.size(); ++i)
    if (better(tries[i], tries[best])) best = i;
  return tries[best];
}

Eigen::MatrixXd comparison_matrix(const SampledModel& model, const Eigen::MatrixXd& T, const std::vector<int>& blocks,
                                  Eigen::VectorXd* c_noise) {
  const Eigen::MatrixXd X = T.partialPivLu().inverse();
  const auto nb = static_cast<Eigen::Index>(blocks.size());
  const std::vector<int> noise_ones(static_cast<std::size_t>(model.noise.size()), 1);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nb, nb);
  if (c_noise) *c_noise = Eigen::VectorXd::Zero(nb);
  const std::uint64_t vertices = std::uint64_t{1} << model.params.size();
  Eigen::MatrixXd A, E;
  for (std::uint64_t mask = 0; mask < vertices; ++mask) {
    model.step(vertex(model, mask), A, E);
    M = M.cwiseMax(block_norms(T * A * X, blocks, blocks));
    if (c_noise && model.noise.size() > 0) *c_noise = c_noise->cwiseMax(block_norms(T * E, blocks, noise_ones) * model.noise);
  }
  return M;
}

LawCertificate certify_with(const SampledModel& model, const Eigen::MatrixXd& T, const std::vector<int>& blocks) {
  LawCertificate cert;
  cert.law = model.law;
  cert.states = model.states;
  cert.force_sector = model.force_sector, cert.torque_sector = model.torque_sector;
  cert.blocks = blocks;
  cert.T = T;
  const auto n = static_cast<Eigen::Index>(model.states.size());
  const auto nb = static_cast<Eigen::Index>(blocks.size());
  // A stored T (a file) must fit the model before anything is computed with it.
  long covered = 0;
  for (int size : blocks) covered += size > 0 ? size : n + 1;
  if (T.rows() != n || T.cols() != n || covered != n) {
    cert.valid = false;
    cert.reason = fmt::format("T is {} x {} with blocks covering {} states; the model has {} states", T.rows(),
                              T.cols(), covered, n);
    cert.absorbing = Eigen::VectorXd::Zero(nb);
    cert.bounds = Eigen::VectorXd::Zero(n);
    return cert;
  }
  if (Eigen::FullPivLU<Eigen::MatrixXd>(T).rank() < n) {
    cert.valid = false;
    cert.reason = "T is singular";
    cert.absorbing = Eigen::VectorXd::Zero(nb);
    cert.bounds = Eigen::VectorXd::Zero(n);
    return cert;
  }
  const Eigen::MatrixXd X = T.partialPivLu().inverse();
  const std::vector<int> ones(static_cast<std::size_t>(n), 1);
  Eigen::VectorXd c_noise;
  cert.M = comparison_matrix(model, T, blocks, &c_noise);
  cert.rho = spectral_radius(cert.M);
  const Eigen::MatrixXd T_to_V = block_norms(T, blocks, ones);  // |w| in e  ->  bound in V
  const Eigen::MatrixXd V_to_e = block_norms(X, ones, blocks);  // V  ->  |e|
  auto fail = [&](std::string why) {
    cert.valid = false;
    cert.reason = std::move(why);
    return cert;
  };
  cert.absorbing = Eigen::VectorXd::Zero(nb);
  cert.bounds = Eigen::VectorXd::Zero(n);
  cert.c = c_noise;
  if (!(cert.rho < 1)) return fail(rho_refusal(cert.rho));

  const Eigen::MatrixXd I_minus_M = Eigen::MatrixXd::Identity(nb, nb) - cert.M;
  const auto lu = I_minus_M.partialPivLu();
  auto offset = [&](const Eigen::VectorXd& b, bool* ok) {
    const Eigen::VectorXd w = model.remainder(V_to_e * b);
    *ok = w.allFinite();
    return Eigen::VectorXd(c_noise + T_to_V * (w.allFinite() ? w : Eigen::VectorXd::Zero(n)));
  };
  // The least fixed point of b = (I - M)^-1 c(b), approached from below:
  // c(b) grows with b, so the iterates increase to it or diverge.
  Eigen::VectorXd b = lu.solve(c_noise);
  bool converged = false;
  for (int it = 0; it < 500; ++it) {
    bool ok = true;
    const Eigen::VectorXd next = lu.solve(offset(b, &ok));
    if (!ok) return fail("the errors leave the region where the remainder bounds hold");
    if (!next.allFinite() || next.maxCoeff() > 1e6) return fail("the remainder bounds do not close (fixed point diverges)");
    const double change = (next - b).cwiseAbs().maxCoeff();
    b = next;
    if (change <= 1e-12 * std::max(1.0, b.maxCoeff())) {
      converged = true;
      break;
    }
  }
  if (!converged) return fail("the remainder bounds do not close (no fixed point within 500 iterations)");
  // Step just above the fixed point and show invariance there: M b + c(b) <= b.
  // (1 + d) b* + (I - M)^-1 eps leaves M b + c(b*) <= b - eps: room for the
  // remainder's growth (a constant slack fails where rows of M sum above 1).
  b = b * (1 + 1e-6) + lu.solve(Eigen::VectorXd::Constant(nb, 1e-12));
  bool ok = true;
  cert.c = offset(b, &ok);
  if (!cert.c.allFinite() || (cert.c.array() < 0).any() || (b.array() < 0).any())
    return fail("numerical failure: a negative or non-finite bound");
  if (!ok || ((cert.M * b + cert.c).array() > b.array()).any())
    return fail("the absorbing set is not invariant (M b + c(b) <= b fails)");
  cert.absorbing = b;
  cert.bounds = V_to_e * b;

  auto share = [&](const Eigen::RowVectorXd& row, const Eigen::RowVectorXd& noise_row, double level) {
    if (level <= 0) return 0.0;
    const Eigen::MatrixXd r = row * X;
    double total = 0;
    for (Eigen::Index j = 0, at = 0; j < nb; at += blocks[static_cast<std::size_t>(j)], ++j)
      total += r.block(0, at, 1, blocks[static_cast<std::size_t>(j)]).norm() * b(j);
    if (noise_row.size() > 0) total += noise_row.cwiseAbs().dot(model.noise);
    return total / level;
  };
  cert.force_share = share(model.force_row, model.force_noise, model.force_sat);
  cert.torque_share = share(model.torque_row, model.torque_noise, model.torque_sat);
  if (model.feedback_slack) {
    const Eigen::Vector2d extra = model.feedback_slack(cert.bounds);
    if (model.force_sat > 0) cert.force_share += extra(0) / model.force_sat;
    if (model.torque_sat > 0) cert.torque_share += extra(1) / model.torque_sat;
  }
  if (cert.force_share > 1 || cert.torque_share > 1)
    return fail(fmt::format("saturation may be active on the absorbing set (force {:.2f}, torque {:.2f} of the level)",
                            cert.force_share, cert.torque_share));
  // The law's own variables (the state's bound and the slack), against the nested limits.
  if (model.output_slack) cert.bounds += model.output_slack(cert.bounds);
  for (const auto& [i, level] : model.limits)
    if (cert.bounds(i) > level)
      return fail(fmt::format("'{}' may reach its nested saturation ({:.3g} > {:.3g})",
                              model.states[static_cast<std::size_t>(i)], cert.bounds(i), level));
  cert.valid = true;
  return cert;
}

SampledModel with_sector(SampledModel m, double force_sigma, double torque_sigma) {
  auto widen = [&m](int param, double sigma, double& level, double& stored, const char* what) {
    if (!(sigma >= 1) || !std::isfinite(sigma))
      throw std::invalid_argument(fmt::format("the {} sector must be a finite factor >= 1 (got {})", what, sigma));
    if (sigma == 1) return;
    if (param < 0 || static_cast<std::size_t>(param) >= m.params.size())
      throw std::invalid_argument(fmt::format("this law's {} has no sector bound (its input gain also carries feedforward)", what));
    if (!(m.params[static_cast<std::size_t>(param)].lo > 0))
      throw std::invalid_argument(fmt::format("the {} sector needs a positive input gain", what));
    m.params[static_cast<std::size_t>(param)].lo /= sigma;
    level *= sigma;
    stored = sigma;
  };
  widen(m.force_gain, force_sigma, m.force_sat, m.force_sector, "force");
  widen(m.torque_gain, torque_sigma, m.torque_sat, m.torque_sector, "torque");
  return m;
}

}  // namespace shoal::design
