// The window certificate (comparison.h): an ultimate bound for lifted
// comparison systems without the transient between lifted steps.
//
// Over one sub-box, e_k+1 = A_c e_k + d_k with |d_k| <= A_r |e_k| + |E| n +
// w(|e_k|) (lifted.cpp). Expanded over N periods,
//     e_t = A_c^N e_t-N + sum_j<N A_c^j d_t-1-j,
// which involves the samples t-N-1 .. t-1 only (the remainder of a sample
// may use the one before it: the law's last force). If those N + 1 samples
// are within x, then |e_t| <= M x + c(x) with M = |A_c^N| and c(x) = sum
// (G_j + U_j (A_r x + w(x))); so M x + c(x) <= x makes "the last N + 1
// samples within x" invariant. The lifted form (lifted.cpp) instead makes
// the box at the lifted steps invariant and bounds the samples between by
// the transient from its edge, which for the path-following loop is about
// twice the steady bound: the remainder evaluated there is what fails to
// close on wider boxes.
//
// Entry: from |e_0| <= s, the samples 0..N are within X_0, the least X with
// X >= max_i (U_i s + sum_j<i (G_j + U_j d(X))). Then block by block (N
// samples each), Y_m+1 = M Y_m + c(Z_m) with Z_m = max(Y_m, Y_m-1) bounds
// block m+1 as long as Y_m+1 <= Z_m (its own samples feed its remainder).
// Once two consecutive blocks are within x, the window set holds.
#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <fmt/format.h>

#include "design/comparison.h"

namespace shoal::design {

namespace {

// The lifted powers with their sums over one lifted step.
struct Powers : LiftPowers {
  Eigen::VectorXd SG;  // sum_j<N G_j
  Eigen::MatrixXd SU;  // sum_j<N U_j
};

Powers powers(const SampledModel& model, const std::vector<Interval>& box, int N) {
  const auto n = static_cast<Eigen::Index>(model.states.size());
  Powers p;
  static_cast<LiftPowers&>(p) = lift_powers(model, box, N);
  p.SG = Eigen::VectorXd::Zero(n);
  p.SU = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < N; ++j) p.SG += p.G[static_cast<std::size_t>(j)], p.SU += p.U[static_cast<std::size_t>(j)];
  return p;
}

// The largest |k e_i| over samples i in [first, last] of a block that
// starts from |e| <= b and has per-period disturbance bound d (the
// measurement errors of the sample itself added).
double feedback(const SampledModel& m, const Powers& p, const Eigen::RowVectorXd& k, const Eigen::RowVectorXd& k_noise,
                const Eigen::VectorXd& b, const Eigen::VectorXd& d, int first, int last) {
  if (k.size() != b.size()) return 0.0;
  Eigen::RowVectorXd kP = k;
  double sum = 0, worst = 0;
  for (int i = 0; i <= last; ++i) {
    if (i >= first) worst = std::max(worst, kP.cwiseAbs().dot(b) + sum);
    if (m.noise.size()) sum += (kP * p.E_c).cwiseAbs().dot(m.noise) + kP.cwiseAbs() * p.E_r * m.noise;
    sum += kP.cwiseAbs().dot(d);
    kP = kP * p.A_c;
  }
  return worst + (k_noise.size() ? k_noise.cwiseAbs().dot(m.noise) : 0.0);
}

LawCertificate window_box(const SampledModel& model, const std::vector<Interval>& box, int N) {
  const auto n = static_cast<Eigen::Index>(model.states.size());
  const Powers p = powers(model, box, N);
  LawCertificate cert = lifted_frame(model, p, N);
  cert.window = true;
  cert.transient = Eigen::VectorXd::Zero(n);
  auto fail = [&](std::string why) {
    cert.valid = false;
    cert.reason = std::move(why);
    return cert;
  };
  if (!(cert.rho < 1)) return cert;
  const auto lu = (Eigen::MatrixXd::Identity(n, n) - cert.M).partialPivLu();
  auto disturbance = [&](const Eigen::VectorXd& x, bool* ok) {
    const Eigen::VectorXd w = model.remainder(x);
    *ok = w.allFinite();
    return Eigen::VectorXd(p.A_r * x + (*ok ? w : Eigen::VectorXd::Zero(n)));
  };
  const char* outside = "the errors leave the region where the remainder bounds hold";

  // The window bound: the least fixed point of x = M x + c(x), from below,
  // then a point just above it shown to map into itself.
  Eigen::VectorXd x = lu.solve(p.SG);
  cert.first_pass = x;
  bool ok = true, converged = false;
  for (int it = 0; it < 1000 && !converged; ++it) {
    const Eigen::VectorXd next = lu.solve(p.SG + p.SU * disturbance(x, &ok));
    if (!ok) return fail(outside);
    if (!next.allFinite() || next.maxCoeff() > 1e6) return fail("the remainder bounds do not close (fixed point diverges)");
    converged = (next - x).cwiseAbs().maxCoeff() <= 1e-12 * std::max(1.0, next.maxCoeff());
    x = next;
  }
  if (!converged) return fail("the remainder bounds do not close (no fixed point within 1000 iterations)");
  // 0.1 % above it: the blocks after the start approach the fixed point
  // geometrically, and reach this within a few tens of blocks.
  x = x * (1 + 1e-3) + lu.solve(Eigen::VectorXd::Constant(n, 1e-12));
  const Eigen::VectorXd d_x = disturbance(x, &ok);
  cert.c = p.SG + p.SU * d_x;
  if (!ok || ((cert.M * x + cert.c).array() > x.array()).any())
    return fail("the window set is not invariant (M x + c(x) <= x fails)");

  // Entry from the model's start set, else from s = alpha x, the largest
  // of these that closes.
  std::vector<Eigen::VectorXd> starts;
  std::vector<double> shares;  // of a scalable stated start set, one per start
  if (model.start.size() == n && !model.start_scalable) {
    starts.push_back(model.start);
  } else if (model.start.size() == n) {
    // The largest share of the stated set, in steps of 2^(1/4), down to 1/16.
    for (int i = 0; i <= 16; ++i) {
      shares.push_back(std::pow(2.0, -0.25 * i));
      starts.push_back(shares.back() * model.start);
    }
  } else if (model.start.size() > 0) {
    return fail(fmt::format("the model's start set has {} entries for {} states", model.start.size(), n));
  } else {
    for (double alpha : {1.0, 0.5, 0.25, 0.125, 0.0}) starts.push_back(alpha * x);
  }
  // The target as the law's variables see it (its output slack added).
  auto in_target = [&](const Eigen::VectorXd& b) {
    return model.target && model.target(model.output_slack ? Eigen::VectorXd(b + model.output_slack(b)) : b);
  };
  Eigen::VectorXd start, transient;
  double share = 0;
  int periods = 0, target_periods = -1;
  double force = 0, torque = 0;
  for (std::size_t which = 0; which < starts.size(); ++which) {
    const Eigen::VectorXd& s = starts[which];
    // The first N + 1 samples: the least X >= max_i (U_i s + partial_i(X)).
    auto block0 = [&](const Eigen::VectorXd& X, bool* good) {
      const Eigen::VectorXd d = disturbance(X, good);
      Eigen::VectorXd acc = Eigen::VectorXd::Zero(n), out = s;
      for (int i = 1; i <= N; ++i) {
        acc += p.G[static_cast<std::size_t>(i - 1)] + p.U[static_cast<std::size_t>(i - 1)] * d;
        out = out.cwiseMax(p.U[static_cast<std::size_t>(i)] * s + acc);
      }
      return out;
    };
    Eigen::VectorXd X = s;
    bool good = true, closed = false;
    for (int it = 0; it < 1000 && good && !closed; ++it) {
      const Eigen::VectorXd next = block0(X, &good);
      if (!next.allFinite() || next.maxCoeff() > 1e6) good = false;
      closed = good && (next - X).cwiseAbs().maxCoeff() <= 1e-12 * std::max(1.0, next.maxCoeff());
      X = next;
    }
    if (!good || !closed) continue;
    // A point just above the fixed point that the map takes into itself:
    // first X (1 + 1e-6). Where a stated start set pins some entries and
    // others grow with them faster than with themselves, that fails, and
    // the margin is d = (I - J)^-1 eps (X + tiny), J the map's Jacobian at X
    // by finite differences (J >= 0 and rho(J) < 1 where the iteration
    // converged, so d >= 0 and J d < d to first order). Either point is
    // checked. (Only for a stated start set: for the fractions of x it
    // would admit larger starts than before and move the searches of
    // `synth`, and those laws do not need it.)
    bool invariant = false;
    auto try_above = [&](const Eigen::VectorXd& above) {
      bool fine = true;
      if (!above.allFinite() || !((block0(above, &fine).array() <= above.array()).all() && fine)) return false;
      X = above;
      return true;
    };
    invariant = try_above(X * (1 + 1e-6) + Eigen::VectorXd::Constant(n, 1e-15));
    if (!invariant && model.start.size() > 0) {
      bool fine = true;
      const Eigen::VectorXd at = block0(X, &fine);
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
      for (Eigen::Index i = 0; i < n && fine; ++i) {
        const double step = 1e-7 * std::max(X(i), 1e-9);
        Eigen::VectorXd Xi = X;
        Xi(i) += step;
        J.col(i) = ((block0(Xi, &fine) - at) / step).cwiseMax(0.0);
      }
      const auto solve = (Eigen::MatrixXd::Identity(n, n) - J).partialPivLu();
      for (double margin : {1e-6, 1e-4, 1e-3, 1e-2}) {
        if (!fine || invariant) break;
        const Eigen::VectorXd d = solve.solve(margin * (X + Eigen::VectorXd::Constant(n, 1e-12))).cwiseMax(0.0);
        invariant = try_above(X + d + Eigen::VectorXd::Constant(n, 1e-15));
      }
    }
    if (!good || !invariant) continue;
    // The blocks after it, until two consecutive ones are within x.
    Eigen::VectorXd Y_prev = X, Y = X;
    int m = 0;
    double f = feedback(model, p, model.force_row, model.force_noise, s, disturbance(X, &good), 0, N);
    double g = feedback(model, p, model.torque_row, model.torque_noise, s, disturbance(X, &good), 0, N);
    bool reached = (Y.array() <= x.array()).all();
    // Two blocks in a row inside the target keep every later one there
    // while the blocks are followed (each is bounded by the larger of the
    // two before it); after the window set is reached only x bounds the
    // samples, so the entry counts only if x is inside the target too.
    int target_entry = in_target(X) ? N : -1;
    while (good && !reached && m < 1000) {
      const Eigen::VectorXd Z = Y.cwiseMax(Y_prev);
      const Eigen::VectorXd d = disturbance(Z, &good);
      const Eigen::VectorXd next = cert.M * Y + p.SG + p.SU * d;
      if (!good || (next.array() > Z.array()).any()) good = false;
      f = std::max(f, feedback(model, p, model.force_row, model.force_noise, Y, d, N, N));
      g = std::max(g, feedback(model, p, model.torque_row, model.torque_noise, Y, d, N, N));
      Y_prev = Y;
      Y = next;
      ++m;
      if (target_entry < 0 && in_target(Y) && in_target(Y_prev)) target_entry = N + m * N;
      reached = (Y.array() <= x.array()).all() && (Y_prev.array() <= x.array()).all();
    }
    if (!good || !reached) continue;
    // Every sample: within X until the window holds, within x after.
    start = s, transient = X.cwiseMax(x), periods = N + m * N, force = f, torque = g;
    if (!shares.empty()) share = shares[which];
    target_periods = in_target(x) ? (target_entry >= 0 ? target_entry : periods) : -1;
    break;
  }
  if (start.size() == 0) return fail("no start set from which the window set is reached");
  force = std::max(force, feedback(model, p, model.force_row, model.force_noise, x, d_x, N, N));
  torque = std::max(torque, feedback(model, p, model.torque_row, model.torque_noise, x, d_x, N, N));
  cert.force_share = model.force_sat > 0 ? force / model.force_sat : 0.0;
  cert.torque_share = model.torque_sat > 0 ? torque / model.torque_sat : 0.0;
  cert.absorbing = start;
  cert.transient = transient;
  cert.bounds = x;
  cert.periods = periods;
  cert.admissible_periods = target_periods;
  cert.start_share = share;
  cert.valid = true;
  return cert;
}

}  // namespace

LawCertificate certify_window(const SampledModel& model, int periods, int subdivisions) {
  const int N = std::max(1, periods);
  std::vector<int> pieces;
  const std::vector<std::vector<Interval>> subs = sub_boxes(model, subdivisions, &pieces);
  LawCertificate out;
  for (std::size_t k = 0; k < subs.size(); ++k) {
    LawCertificate c = window_box(model, subs[k], N);
    if (!c.valid) {
      c.cuts = pieces;
      c.subdivisions = std::max(1, subdivisions);
      return c;
    }
    // The union: the largest bounds and periods, the smallest start set
    // (entry from a larger one implies entry from it), the largest rho's M.
    if (k == 0) {
      out = c;
    } else {
      out.bounds = out.bounds.cwiseMax(c.bounds);
      out.transient = out.transient.cwiseMax(c.transient);
      out.absorbing = out.absorbing.cwiseMin(c.absorbing);
      out.periods = std::max(out.periods, c.periods);
      out.start_share = std::min(out.start_share, c.start_share);
      out.admissible_periods = out.admissible_periods < 0 || c.admissible_periods < 0
                                   ? -1
                                   : std::max(out.admissible_periods, c.admissible_periods);
      out.force_share = std::max(out.force_share, c.force_share);
      out.torque_share = std::max(out.torque_share, c.torque_share);
      if (c.rho > out.rho) out.M = c.M, out.c = c.c, out.rho = c.rho;
    }
  }
  out.subdivisions = std::max(1, subdivisions);
  out.cuts = pieces;
  const Eigen::VectorXd worst = out.bounds.cwiseMax(out.transient);
  if (model.feedback_slack) {
    const Eigen::Vector2d extra = model.feedback_slack(worst);
    if (model.force_sat > 0) out.force_share += extra(0) / model.force_sat;
    if (model.torque_sat > 0) out.torque_share += extra(1) / model.torque_sat;
  }
  auto refuse = [&](std::string why) {
    out.valid = false;
    out.reason = std::move(why);
    return out;
  };
  if (out.force_share > 1 || out.torque_share > 1)
    return refuse(fmt::format("saturation may be active (force {:.2f}, torque {:.2f} of the level)", out.force_share,
                              out.torque_share));
  // The law's own variables (the state's bound and the slack), against the nested limits.
  if (model.output_slack) {
    const Eigen::VectorXd slack_b = model.output_slack(out.bounds), slack_t = model.output_slack(out.transient);
    out.bounds += slack_b;
    out.transient += slack_t;
  }
  for (const auto& [i, level] : model.limits)
    if (out.transient(i) > level || out.bounds(i) > level)
      return refuse(fmt::format("'{}' may reach its nested saturation ({:.3g} > {:.3g})",
                                model.states[static_cast<std::size_t>(i)],
                                std::max(out.transient(i), out.bounds(i)), level));
  return out;
}

}  // namespace shoal::design
