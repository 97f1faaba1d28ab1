// The stepping loops of design::verify make no heap allocation: a run's
// allocations (its set-up: path, integrators, controllers, the initial
// point) do not grow with the number of periods it simulates.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "control/gains.h"
#include "design/verify.h"
#include "support/counting_new.h"
#include "vehicle/params_io.h"

namespace shoal::design {
namespace {

LawCertificate identity_certificate(Law law, const std::vector<std::string>& states, double start, int periods) {
  LawCertificate c;
  c.law = law;
  c.states = states;
  const auto n = static_cast<Eigen::Index>(states.size());
  c.blocks.assign(states.size(), 1);
  c.T = Eigen::MatrixXd::Identity(n, n);
  c.M = 0.5 * Eigen::MatrixXd::Identity(n, n);
  c.absorbing = Eigen::VectorXd::Constant(n, start);
  c.c = 0.5 * c.absorbing;
  c.rho = 0.5;
  c.bounds = Eigen::VectorXd::Constant(n, 10.0);
  c.periods = periods;
  c.valid = true;
  return c;
}

TEST(VerifyAllocation, AllocationsDoNotGrowWithTheDuration) {
  const vehicle::Params nominal =
      vehicle::load_params(std::string(SHOAL_SOURCE_DIR) + "/models/vehicles/paper_auv.yaml");
  const control::Gains gains = control::load_gains(std::string(SHOAL_SOURCE_DIR) + "/models/gains/hand_tuned.yaml");
  // Both durations get the same paths (verify rounds path lengths up to whole
  // kilometres), so the set-up is the same and only the stepping differs.
  const UncertaintyBox box =
      load_uncertainty(std::string(SHOAL_SOURCE_DIR) + "/models/uncertainty/paper_auv.yaml", nominal).scaled(0.25);
  const std::vector<LawCertificate> certs = {
      identity_certificate(Law::path_following, {"s1", "du", "y1", "psi", "dr", "v", "beta_step"}, 0.1, 0),
      identity_certificate(Law::formation, {"ds", "dV", "dtheta", "dpsi", "r", "v", "F", "G", "z_s", "z_theta"}, 0.01,
                           0),
      identity_certificate(Law::avoidance, {"s1", "du", "y1", "psi", "dr", "v", "beta_step", "ds"}, 0.1, 0),
      // Gathering runs for its whole horizon, max(duration / h, periods + 1),
      // arrived or not; a start far outside reach keeps its law approaching.
      identity_certificate(Law::gathering, {"a", "c", "dV", "dpsi", "r", "v"}, 0.01, 0),
  };
  for (const LawCertificate& cert : certs) {
    SCOPED_TRACE(law_name(cert.law));
    UncertaintyBox b = box;
    if (cert.law == Law::gathering) b.gathering_along = 2000;  // never arrives within the horizon
    long counts[2];
    int i = 0;
    for (double duration : {100.0, 200.0}) {
      VerifyOptions o;
      o.runs = 3;
      o.duration = duration;
      o.settle = 50;
      const long before = test::allocation_count();
      const VerifyReport r = verify(cert.law, gains, b, cert, o);
      counts[i++] = test::allocation_count() - before;
      EXPECT_EQ(r.runs, 3);
    }
    EXPECT_GT(counts[0], 0);  // the counter sees the set-up
    EXPECT_EQ(counts[0], counts[1]);
  }
}

}  // namespace
}  // namespace shoal::design
