#pragma once
// A robustness certificate for one sampled-data control law (paper Sec. II.E).
//
// The law's error dynamics over one control period, linearized at the nominal
// motion and discretized exactly (zero-order hold), read
//     e_k+1 = A(p) e_k + E(p) n_k + w_k,
// with p the uncertain parameters (vertices of their box), n_k the measurement
// errors and w_k everything the linear part leaves out (model mismatch under
// the feedforward, nonlinear remainder, the leader's motion), bounded over
// the region considered. With V(e) = |T e| taken block-wise (blocks of one
// real mode, one complex pair, or one subsystem's quadratic Lyapunov
// function; Euclidean norm inside a block),
//     V_k+1 <= M V_k + c,  M = max over the box of |T A T^-1| >= 0,
// and rho(M) < 1 gives the absorbing set V <= (I - M)^-1 c: a guaranteed
// bound on every error variable (docs/design.md).
#include <algorithm>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace shoal::design {

enum class Law { path_following, formation, avoidance, gathering };
const char* law_name(Law law);
bool parse_law(const std::string& name, Law* law);

struct LawCertificate {
  Law law = Law::path_following;
  std::vector<std::string> states;  // coordinates of e (model order)
  std::vector<int> blocks;          // sizes of the blocks of V, summing to states.size()
  Eigen::MatrixXd T;                // V = |T e| block-wise
  // One step of the comparison system spans `lift` control periods
  // (V_k+lift <= M V_k + c); the parameter box was cut into `subdivisions`
  // pieces per parameter to enclose the lifted maps (design/lifted.cpp).
  int lift = 1, subdivisions = 1;
  // Lifted: pieces per parameter (times subdivisions). Any piece count above
  // one makes the certificate a union: it holds while the parameters stay in
  // one piece (a constant curvature along an arc), not across a switch.
  std::vector<int> cuts;
  Eigen::MatrixXd M;                // comparison matrix, blocks x blocks, >= 0
  Eigen::VectorXd c;                // comparison offset, one per block
  double rho = 0;                   // spectral radius of M
  Eigen::VectorXd absorbing;        // V bound, (I - M)^-1 c (one per block), at the lifted steps
  Eigen::VectorXd bounds;           // |e_i| <= bounds(i) at every sample, one per state
  // The largest feedback magnitude on the absorbing set, measurement errors
  // included, as a share of the level it is checked against: the
  // saturation level times the sector factor below (with a factor of 1,
  // share < 1 means saturation inactive).
  double force_share = 0, torque_share = 0;
  // Saturation covered by a sector bound (with_sector in comparison.h): the
  // raw feedback stays within this factor of its level, so the applied one
  // is theta times it, theta in [1 / factor, 1]. 1: no sector bound.
  double force_sector = 1, torque_sector = 1;
  // Window certificates: periods until the window set is reached.
  int periods = 0;
  // Gathering: periods after which every sample is inside the keeping law's
  // admissible set, from the uncertainty file's initial set (-1: none).
  int admissible_periods = -1;
  // Formation keeping with a stated start shape: the share of it the
  // certificate enters from (absorbing = start_share x the shape); 0: no shape.
  double start_share = 0;
  // A window certificate (certify_window), for parameters that stay in one
  // of its pieces (`cuts`): from the start set |e_0| <= absorbing (with the
  // law's held force at the start its feedforward, as a resumed law has it),
  // every sample is within `transient`, and after `periods` samples within
  // `bounds`. (Each piece's own window set, the last lift + 1 samples within
  // its bound, is invariant; `bounds` is the largest over the pieces, so a
  // window merely within `bounds` is not a start the certificate covers.)
  bool window = false;
  Eigen::VectorXd transient;
  bool valid = false;
  std::string reason;  // why not valid
  // The bounds the measurement errors and held disturbances alone give
  // (no remainder): where a search for gains steers while still invalid.
  Eigen::VectorXd first_pass;

  // The certified bound on the state named `name` (throws if not a state).
  double bound(const std::string& name) const;
  // The largest feedback the plant receives, as a share of the saturation
  // level (under a sector bound the raw feedback may exceed it, the applied
  // one not).
  double applied_force_share() const { return std::min(1.0, force_share * force_sector); }
  double applied_torque_share() const { return std::min(1.0, torque_share * torque_sector); }
  // The bound that holds at every sample from the start set on: for a
  // window certificate the larger of its window and transient bounds (a
  // leader's errors, as the followers' certificates take them).
  double bound_from_start(const std::string& name) const;
  // A point on the edge of the absorbing set (every block at its bound, the
  // direction inside each 2-block given by `angles`, one per block), in e.
  Eigen::VectorXd edge_point(const std::vector<double>& angles) const;
};

}  // namespace shoal::design
