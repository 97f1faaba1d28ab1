// Monte Carlo verification (design/verify.h) against hand-made certificates:
// it replays bit for bit from its seed, it can fail, and on the nominal box
// without measurement errors the errors it sees in steady state vanish.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "control/gains.h"
#include "design/verify.h"
#include "vehicle/params_io.h"

namespace shoal::design {
namespace {

const vehicle::Params& nominal_vehicle() {
  static const vehicle::Params p = vehicle::load_params(std::string(SHOAL_SOURCE_DIR) + "/models/vehicles/paper_auv.yaml");
  return p;
}
const control::Gains& hand_tuned() {
  static const control::Gains g = control::load_gains(std::string(SHOAL_SOURCE_DIR) + "/models/gains/hand_tuned.yaml");
  return g;
}
UncertaintyBox shipped_box() {
  return load_uncertainty(std::string(SHOAL_SOURCE_DIR) + "/models/uncertainty/paper_auv.yaml", nominal_vehicle());
}

// A certificate made by hand: V = |e| state by state (T = I, blocks of 1),
// the absorbing set `start` (where the runs begin), the bounds `bounds`.
LawCertificate hand_made(Law law, const std::vector<std::string>& states, const std::vector<double>& start,
                         const std::vector<double>& bounds, int periods = 0) {
  LawCertificate c;
  c.law = law;
  c.states = states;
  const auto n = static_cast<Eigen::Index>(states.size());
  c.blocks.assign(states.size(), 1);
  c.T = Eigen::MatrixXd::Identity(n, n);
  c.M = 0.5 * Eigen::MatrixXd::Identity(n, n);
  c.absorbing = Eigen::Map<const Eigen::VectorXd>(start.data(), n);
  c.c = 0.5 * c.absorbing;
  c.rho = 0.5;
  c.bounds = Eigen::Map<const Eigen::VectorXd>(bounds.data(), n);
  c.periods = periods;
  c.admissible_periods = periods;
  c.valid = true;
  return c;
}

const std::vector<std::string> kPathStates = {"s1", "du", "y1", "psi", "dr", "v", "beta_step"};
const std::vector<std::string> kFormationStates = {"ds", "dV", "dtheta", "dpsi", "r", "v", "F", "G", "z_s", "z_theta"};
const std::vector<std::string> kAvoidanceStates = {"s1", "du", "y1", "psi", "dr", "v", "beta_step", "ds"};
const std::vector<std::string> kGatheringStates = {"a", "c", "dV", "dpsi", "r", "v"};

// Initial errors on the edge of the hand-made absorbing sets (the formation's
// F, G, z_s, z_theta are controller internals: verify starts them at zero).
const std::vector<double> kPathStart = {2, 0.2, 2, 0.1, 0.01, 0.05, 0.002};
const std::vector<double> kFormationStart = {1, 0.1, 0.05, 0.05, 0.01, 0.005, 10, 10, 0.1, 0.1};
const std::vector<double> kAvoidanceStart = {1, 0.1, 1, 0.05, 0.01, 0.05, 0.002, 1};
const std::vector<double> kGatheringStart = {60, 40, 0, 0, 0, 0};  // (its runs start on the box's edge)

// The four laws with the bounds `scale` times the generous ones below (large
// for the hand-tuned gains on the box scaled by 0.25: 2 to 10 times what the
// verification observes there, printed by GenerousBoundsPass).
std::vector<LawCertificate> certificates(double scale, int periods) {
  auto times = [scale](std::vector<double> b) {
    for (double& x : b) x *= scale;
    return b;
  };
  return {
      hand_made(Law::path_following, kPathStates, kPathStart, times({1, 0.1, 1.5, 0.05, 0.01, 0.1, 0.05})),
      hand_made(Law::formation, kFormationStates, kFormationStart,
                times({1.5, 1, 0.15, 1, 1, 1, 1e3, 1e3, 1, 1})),
      hand_made(Law::avoidance, kAvoidanceStates, kAvoidanceStart, times({1, 0.1, 0.5, 0.02, 0.01, 0.1, 0.05, 1})),
      hand_made(Law::gathering, kGatheringStates, kGatheringStart, times({5, 5, 1, 1, 1, 1}), periods),
  };
}

void print(const VerifyReport& r) {
  std::printf("%s: %d runs, saturated %.2f %%, exceedances %d, diverged %d", law_name(r.law), r.runs,
              100 * r.saturated_share, r.exceedances, r.diverged);
  if (r.law == Law::gathering) std::printf(", max periods %d, unreached %d", r.max_periods, r.unreached);
  std::printf("\n");
  for (const VariableReport& v : r.variables)
    std::printf("  %-7s observed %-12.4g certified %-10.4g (%d runs above, worst run %d)\n", v.name.c_str(),
                v.observed, v.certified, v.runs_exceeding, v.worst_run);
}

void expect_identical(const std::vector<VariableReport>& a, const std::vector<VariableReport>& b);

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_identical(const std::vector<VariableReport>& a, const std::vector<VariableReport>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_TRUE(same_bits(a[i].observed, b[i].observed)) << a[i].name;
    EXPECT_TRUE(same_bits(a[i].certified, b[i].certified)) << a[i].name;
    EXPECT_EQ(a[i].runs_exceeding, b[i].runs_exceeding) << a[i].name;
    EXPECT_EQ(a[i].worst_run, b[i].worst_run) << a[i].name;
  }
}

void expect_identical(const VerifyReport& a, const VerifyReport& b) {
  EXPECT_EQ(a.law, b.law);
  EXPECT_EQ(a.runs, b.runs);
  EXPECT_TRUE(same_bits(a.saturated_share, b.saturated_share));
  EXPECT_EQ(a.exceedances, b.exceedances);
  EXPECT_EQ(a.diverged, b.diverged);
  EXPECT_EQ(a.max_periods, b.max_periods);
  EXPECT_EQ(a.unreached, b.unreached);
  expect_identical(a.variables, b.variables);
}

VerifyOptions short_runs(int runs, std::uint64_t seed = 1) {
  VerifyOptions o;
  o.runs = runs;
  o.seed = seed;
  o.duration = 80;
  o.settle = 40;
  return o;
}

TEST(Verify, TheSameSeedGivesTheSameReportBitForBit) {
  const UncertaintyBox box = shipped_box();
  for (const LawCertificate& cert : certificates(1.0, 2000)) {
    const VerifyReport a = verify(cert.law, hand_tuned(), box, cert, short_runs(9));
    const VerifyReport b = verify(cert.law, hand_tuned(), box, cert, short_runs(9));
    SCOPED_TRACE(law_name(cert.law));
    expect_identical(a, b);
    // Another seed is another verification.
    const VerifyReport c = verify(cert.law, hand_tuned(), box, cert, short_runs(9, 2));
    bool differs = !same_bits(a.saturated_share, c.saturated_share);
    for (std::size_t i = 0; i < a.variables.size(); ++i)
      differs = differs || !same_bits(a.variables[i].observed, c.variables[i].observed);
    EXPECT_TRUE(differs);
  }
}

TEST(Verify, RunIDoesNotDependOnTheNumberOfRuns) {
  const UncertaintyBox box = shipped_box().scaled(0.25);
  for (const LawCertificate& cert : certificates(1.0, 2000)) {
    SCOPED_TRACE(law_name(cert.law));
    const VerifyReport few = verify(cert.law, hand_tuned(), box, cert, short_runs(4));
    const VerifyReport more = verify(cert.law, hand_tuned(), box, cert, short_runs(10));
    ASSERT_EQ(few.variables.size(), more.variables.size());
    for (std::size_t i = 0; i < few.variables.size(); ++i) {
      EXPECT_GE(more.variables[i].observed, few.variables[i].observed);
      if (more.variables[i].worst_run < 4) {
        EXPECT_TRUE(same_bits(more.variables[i].observed, few.variables[i].observed)) << few.variables[i].name;
      }
    }
  }
}

TEST(Verify, AbsurdlySmallBoundsAreReportedAsExceeded) {
  // Verification can fail: bounds of 1e-9 (and one period for gathering)
  // are exceeded by every variable, with the measurement errors on.
  const UncertaintyBox box = shipped_box().scaled(0.25);
  for (const LawCertificate& cert : certificates(1e-9, 1)) {
    const VerifyReport r = verify(cert.law, hand_tuned(), box, cert, short_runs(6));
    print(r);
    SCOPED_TRACE(law_name(cert.law));
    EXPECT_GT(r.exceedances, 0);
    EXPECT_FALSE(r.passed());
    for (const VariableReport& v : r.variables) {
      EXPECT_TRUE(v.exceeded()) << v.name;
      EXPECT_GT(v.runs_exceeding, 0) << v.name;
      EXPECT_GE(v.worst_run, 0) << v.name;
    }
  }
}

TEST(Verify, GenerousBoundsPass) {
  // The same gains and box with the generous hand-made bounds: no run above
  // them (the bounds are not certified, only large; the numbers are printed).
  const UncertaintyBox box = shipped_box().scaled(0.25);
  VerifyOptions o;
  o.runs = 24;
  for (const LawCertificate& cert : certificates(1.0, 2000)) {
    const VerifyReport r = verify(cert.law, hand_tuned(), box, cert, o);
    print(r);
    SCOPED_TRACE(law_name(cert.law));
    EXPECT_EQ(r.exceedances, 0);
    EXPECT_EQ(r.diverged, 0);
    EXPECT_TRUE(r.passed());
    EXPECT_EQ(r.runs, o.runs);
    for (const VariableReport& v : r.variables) EXPECT_GT(v.observed, 0) << v.name;
    if (cert.law == Law::gathering) {
      // Its states in steady state, then the periods to the admissible set.
      EXPECT_EQ(r.unreached, 0);
      EXPECT_GT(r.max_periods, 0);
      ASSERT_EQ(r.variables.size(), kGatheringStates.size() + 1);
      EXPECT_EQ(r.variables[0].name, "a");
      EXPECT_EQ(r.variables.back().name, "periods");
      EXPECT_EQ(r.variables.back().observed, r.max_periods);
    }
  }
}

TEST(Verify, NominalBoxWithoutMeasurementErrorsSettlesToZero) {
  // Zero-width intervals, no measurement errors, straight paths (curvature
  // scaled to 0): from the edge of the hand-made absorbing set the errors
  // decay, and in steady state the verification sees (nearly) nothing.
  const UncertaintyBox box = shipped_box().scaled(0.0);
  ASSERT_EQ(box.curvature, 0.0);
  ASSERT_EQ(box.measurement.y1, 0.0);
  ASSERT_EQ(box.speed.lo, box.speed.hi);
  const std::vector<LawCertificate> certs = certificates(1.0, 2000);
  VerifyOptions o;
  o.runs = 12;
  for (int i : {0, 1}) {  // path following, formation keeping
    const VerifyReport r = verify(certs[i].law, hand_tuned(), box, certs[i], o);
    print(r);
    SCOPED_TRACE(law_name(certs[i].law));
    EXPECT_EQ(r.exceedances, 0);
    for (const VariableReport& v : r.variables) EXPECT_LT(v.observed, 1e-6) << v.name;
  }
  // Avoidance in formation has a slow mode (the target paced by the
  // distance error, gamma = 0.05 1/s): it needs longer to settle.
  VerifyOptions slow = o;
  slow.duration = 900;
  slow.settle = 600;
  const VerifyReport r = verify(Law::avoidance, hand_tuned(), box, certs[2], slow);
  print(r);
  for (const VariableReport& v : r.variables) EXPECT_LT(v.observed, 1e-3) << v.name;
}

TEST(Verify, RefusesAMismatchedCertificate) {
  const UncertaintyBox box = shipped_box();
  const std::vector<LawCertificate> certs = certificates(1.0, 2000);
  VerifyOptions o;
  o.runs = 1;
  // A certificate for another law.
  EXPECT_THROW(verify(Law::formation, hand_tuned(), box, certs[0], o), std::invalid_argument);
  // A state the law reports is missing.
  const LawCertificate no_y1 = hand_made(Law::path_following, {"s1", "du", "q", "psi", "dr", "v", "beta_step"},
                                         kPathStart, {1, 1, 1, 1, 1, 1, 1});
  EXPECT_THROW(verify(Law::path_following, hand_tuned(), box, no_y1, o), std::invalid_argument);
  // No steady state to look at.
  VerifyOptions late = o;
  late.settle = late.duration;
  EXPECT_THROW(verify(Law::path_following, hand_tuned(), box, certs[0], late), std::invalid_argument);
  VerifyOptions none = o;
  none.runs = -1;
  EXPECT_THROW(verify(Law::path_following, hand_tuned(), box, certs[0], none), std::invalid_argument);
  // Zero runs: an empty, passing report.
  VerifyOptions zero = o;
  zero.runs = 0;
  const VerifyReport r = verify(Law::path_following, hand_tuned(), box, certs[0], zero);
  EXPECT_EQ(r.runs, 0);
  EXPECT_EQ(r.exceedances, 0);
  EXPECT_EQ(r.variables.size(), kPathStates.size() - 1);  // beta_step is the law's internal: not reported
}

}  // namespace
}  // namespace shoal::design
