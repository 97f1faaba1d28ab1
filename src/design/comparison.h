#pragma once
// The generic part of a certificate: from a law's parametrized one-period
// model to the comparison system V_k+1 <= M V_k + c and its absorbing set.
// The law files (laws.h) build the models; nothing here knows a vehicle.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "design/certificate.h"
#include "design/uncertainty.h"

namespace shoal::design {

// e_k+1 = A(p) e_k + E(p) n_k + w_k over one period. Every entry of A and E
// must be multilinear in p (degree at most one in each parameter): then the
// largest block norm of T A(p) T^-1 over the box is reached at a vertex
// (a norm of an affine function of one parameter is convex in it), so the
// maximum over the 2^np vertices is the maximum over the box.
struct SampledModel {
  Law law = Law::path_following;
  std::vector<std::string> states;
  std::vector<std::string> param_names;
  std::vector<Interval> params;
  std::vector<double> nominal;                  // where T is taken
  std::function<void(const std::vector<double>& p, Eigen::MatrixXd& A, Eigen::MatrixXd& E)> step;
  Eigen::VectorXd noise;                        // |n_j| <= noise(j)
  // w: a bound on |w_k| per state, valid whenever |e_k,i| <= e_bound(i).
  // It may report that the region leaves the model's validity by returning
  // a vector with a non-finite entry.
  std::function<Eigen::VectorXd(const Eigen::VectorXd& e_bound)> remainder;
  // Feedback terms (force, torque) as rows over e and n, and their levels.
  Eigen::RowVectorXd force_row, torque_row, force_noise, torque_noise;
  double force_sat = 0, torque_sat = 0;
  // Sizes of the loop's subsystems (contiguous state ranges), each of which
  // may get one quadratic Lyapunov function as its block of V.
  std::vector<int> subsystems;
  // Budget of the search over T in certify() (0: no search).
  int search_evaluations = 4000;
  // Lifted comparison systems certify() tries (periods per step), and the
  // cuts per parameter of their enclosures.
  std::vector<int> lifts = {10, 25, 50, 100};
  // Window certificates (certify_window) to try, periods per lifted step.
  std::vector<int> window_lifts;
  int subdivisions = 1;
  // Pieces each parameter's interval is cut into for the lifted systems
  // (times `subdivisions`; empty: one each). A parameter constant along a
  // piece of path (the curvature) is cut finely: each piece's own center
  // then carries the coupling exactly, instead of as a worst-case radius.
  std::vector<int> cuts;
  // Where a law acts on a nonlinear function of the state and the model's
  // state is its linearization, the difference is a state-dependent error of
  // the law's measurement: its effect on the next state is in the remainder,
  // its share of the feedback (force, torque) here, and its share of the
  // law's variable in the reported bounds; both functions of the bound on
  // |e| (empty: none).
  std::function<Eigen::Vector2d(const Eigen::VectorXd& e_bound)> feedback_slack;
  std::function<Eigen::VectorXd(const Eigen::VectorXd& e_bound)> output_slack;
  // Nested saturations that must stay inactive: (state index, level).
  std::vector<std::pair<int, double>> limits;
  // The parameters that scale the saturated feedback force and torque and
  // nothing else (-1: none; with_sector needs them).
  int force_gain = -1, torque_gain = -1;
  // A target set whose entry a window certificate reports (its
  // admissible_periods), as a test on a bound on |e| (monotone: true for a
  // bound, true for every smaller one); empty: none.
  std::function<bool(const Eigen::VectorXd& bound)> target;
  // The window certificate's start set where the law states one (gathering:
  // its initial offset from the slot); empty: the largest of a few
  // fractions of the window bound that closes.
  Eigen::VectorXd start;
  // The stated start set is a shape (formation keeping: the uncertainty
  // file's formation_start): the certificate enters from the largest share
  // of it, in steps of 2^(1/4) down to 1/16, and reports that share.
  bool start_scalable = false;
  // The sector bound the model was built with (with_sector; 1: none).
  double force_sector = 1, torque_sector = 1;
};

// Saturation covered by a sector bound instead of shown inactive: while the
// raw feedback stays within sigma times its level, sat(u) = theta u with
// theta in [1 / sigma, 1], held with the input over a period. theta then
// scales the input gain: its parameter's lower end drops by 1 / sigma (time
// varying, as every parameter of the one-period and uncut lifted forms may
// be), and the level the certificate checks the raw feedback against rises
// to sigma times the saturation. sigma = 1 is the model itself. Throws
// std::invalid_argument for sigma < 1 or a model without the parameter.
SampledModel with_sector(SampledModel model, double force_sigma, double torque_sigma);

// T from the nominal A, three ways: its real modal form (one block per real
// eigenvalue, one per complex pair), one quadratic Lyapunov function per
// subsystem, the error coordinates themselves; then M, c and the absorbing
// set by the monotone fixed point b = (I - M)^-1 c(b). The valid certificate
// with the smallest bounds is kept.
LawCertificate certify(const SampledModel& model);
// Every certificate certify() tries, valid or not, in the order it tries
// them (for a caller that needs another criterion than the smallest bounds).
std::vector<LawCertificate> certificate_candidates(const SampledModel& model);
// The same with a given T and blocks (re-verification of a stored certificate).
LawCertificate certify_with(const SampledModel& model, const Eigen::MatrixXd& T, const std::vector<int>& blocks);

// M = max over the box of the block norms of T A T^-1, and (optionally)
// the measurement-error part of c.
Eigen::MatrixXd comparison_matrix(const SampledModel& model, const Eigen::MatrixXd& T, const std::vector<int>& blocks,
                                  Eigen::VectorXd* c_noise = nullptr);

// A search over T with a given block structure, from T0: first the
// smallest rho(M), then, once rho(M) <= 1 - margin, the smallest certified
// bounds (NLopt's subplex, derivative-free: M is not smooth in T). Returns
// the best certificate met; `evaluations` bounds the work.
LawCertificate search_basis(const SampledModel& model, const Eigen::MatrixXd& T0, const std::vector<int>& blocks,
                            int evaluations, double margin);

// The lifted comparison system in the error coordinates (T = I): over N
// control periods, e_k+N = A_c^N e_k + sum_j A_c^j (D e + E n + w), with A_c
// the center of A over a sub-box and |D| its entry-wise radius, folded into
// the remainder. The exact signed powers keep the cancellations that
// |T A T^-1| loses, so the bounds approach the loop's worst-case l1 gain.
// With subdivisions > 1 the box is cut into subdivisions^np sub-boxes, each
// certified on its own, and the bounds are the largest over them: valid for
// parameters that stay in one sub-box (constant vehicle coefficients, a
// constant nominal speed and curvature along a piece of path); with 1, the
// parameters may vary in time over the whole box.
LawCertificate certify_lifted(const SampledModel& model, int periods, int subdivisions);

// A and E at the center of `box` (a sub-box of the model's parameter box)
// and their entry-wise radius around it over the sub-box.
void enclose(const SampledModel& m, const std::vector<Interval>& box, Eigen::MatrixXd& A_c, Eigen::MatrixXd& A_r,
             Eigen::MatrixXd& E_c, Eigen::MatrixXd& E_r);
// The sub-boxes the lifted certificates cut the parameter box into:
// `subdivisions` times the model's cuts per parameter (written to `pieces`).
std::vector<std::vector<Interval>> sub_boxes(const SampledModel& model, int subdivisions, std::vector<int>* pieces);

// The center's powers over a sub-box, for the lifted and window
// certificates: U[j] = |A_c^j| and G[j] >= |A_c^j E| n, j = 0..N.
struct LiftPowers {
  Eigen::MatrixXd A_c, A_r, E_c, E_r;
  std::vector<Eigen::MatrixXd> U;
  std::vector<Eigen::VectorXd> G;
};
LiftPowers lift_powers(const SampledModel& m, const std::vector<Interval>& box, int N);
// A lifted certificate's frame: the states, T = I in unit blocks, lift N,
// M = |A_c^N| and its rho; zero bounds (not yet valid; with rho >= 1 its
// reason already says so).
LawCertificate lifted_frame(const SampledModel& m, const LiftPowers& p, int N);

// The window certificate (design/window.cpp): with the same lifted
// enclosures, the set "the last N + 1 samples all within x" is invariant
// (x = |A_c^N| x + c(x), the remainder at x itself, so the lifted form's
// transient between lifted steps does not enter x), and from a start set
// |e_0| <= s every sample stays within a transient bound and the window set
// is reached after `periods` samples. Reported: bounds = x, transient, the
// start set (absorbing) and periods; window = true.
LawCertificate certify_window(const SampledModel& model, int periods, int subdivisions);

// Block-wise norms of m: out(b, c) = || m(rows of block b, cols of block c) ||_2.
Eigen::MatrixXd block_norm_map(const Eigen::MatrixXd& m, const std::vector<int>& row_blocks,
                               const std::vector<int>& col_blocks);

// Why a comparison matrix with spectral radius rho >= 1 certifies nothing.
std::string rho_refusal(double rho);

// Spectral radius of a small square matrix.
double spectral_radius(const Eigen::MatrixXd& M);

// Exact zero-order-hold discretization over tau of x' = A0 x + B0 u with A0
// nilpotent (the error chains of every law): Phi = sum A0^m tau^m / m!,
// Gamma = sum A0^m B0 tau^(m+1) / (m+1)!.
void discretize_nilpotent(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& B0, double tau, Eigen::MatrixXd& Phi,
                          Eigen::MatrixXd& Gamma);
// An entry-wise bound on the integral over one period of |Phi(h - tau)|, for
// |A0| an entry-wise bound on A0 over the box: how much a continuous
// remainder bounded by w moves each state in one period.
Eigen::MatrixXd abs_integral(const Eigen::MatrixXd& A0_abs, double h);

}  // namespace shoal::design
