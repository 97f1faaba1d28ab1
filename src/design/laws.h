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

// Gathering near its slot, where its law is linear (gathering_model.cpp);
// certified for practical stability by a window certificate from the
// stated initial offset (the uncertainty file's gathering.along / across).
SampledModel gathering_model(const control::Gains& g, const UncertaintyBox& box, const LawCertificate& leader);
// The certificate invalid unless its window set lies inside the keeping
// law's admissible set (the gathering law's handover thresholds, as the
// law reads its state with the errors `mb`), and the follower stays beyond
// keep_clear of its leader over the transient.
LawCertificate gathering_admission(LawCertificate cert, const control::Gains& g, const MeasurementBounds& mb);
LawCertificate certify_gathering(const control::Gains& g, const UncertaintyBox& box, const LawCertificate& leader);

// All four, leader first.
std::vector<LawCertificate> certify_all(const control::Gains& g, const UncertaintyBox& box);

}  // namespace shoal::design
