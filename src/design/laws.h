#pragma once
// The one-period error models of the four laws (docs/design.md), built from
// the gains, the nominal vehicle and the uncertainty box, and their
// certificates. Formation keeping and avoidance in formation take the
// leader's path-following certificate: the leader's errors are disturbances
// of the follower's loop, bounded by the leader's own certificate.
#include "control/gains.h"
#include "design/comparison.h"

namespace shoal::design {

SampledModel path_following_model(const control::Gains& g, const UncertaintyBox& box);
SampledModel avoidance_model(const control::Gains& g, const UncertaintyBox& box, const LawCertificate& leader);
SampledModel formation_model(const control::Gains& g, const UncertaintyBox& box, const LawCertificate& leader);

// Gathering is certified for practical stability: the speed and course loops
// (certified like the others) track their commands, and a comparison system
// for the along- and across-track offsets from the slot counts the periods
// until the keeping law's admissible set is reached.
LawCertificate certify_gathering(const control::Gains& g, const UncertaintyBox& box);

// All four, leader first.
std::vector<LawCertificate> certify_all(const control::Gains& g, const UncertaintyBox& box);

}  // namespace shoal::design
