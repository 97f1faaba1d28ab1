#pragma once
// The gain search of `shoal design synth`: for each law, the gains that
// minimize its certified error bounds (each relative to a stated scale),
// subject to a valid certificate (rho(M) < 1 - margin, saturation inactive
// on the absorbing set, the remainders closed). NLopt's subplex: the
// certified bounds are not smooth in the gains.
//
// Path following is searched through its closed-loop poles (surge: two,
// yaw: three, real, from the nominal linearization), which keeps the search
// on stabilizing gains; formation keeping through k1..k4 and the observer
// memories b_s, b_theta; avoidance through k6. Gathering's loop gains are
// kept from the start file (not searched) and certified as they are.
#include <vector>

#include "control/gains.h"
#include "design/certificate.h"
#include "design/uncertainty.h"

namespace shoal::design {

struct SynthesisOptions {
  int evaluations = 400;  // per law
  double margin = 0.02;   // rho(M) <= 1 - margin
  // Search only the path-following gains; formation keeping's and k6 are
  // kept from the start file (and certified, or not, as they are).
  bool path_following_only = false;
};

struct SynthesisResult {
  control::Gains gains;
  std::vector<LawCertificate> certificates;  // path following, formation, avoidance, gathering
  std::vector<double> path_poles;            // surge (2), yaw (3), 1/s
  bool valid = false;
};

SynthesisResult synthesize(const control::Gains& start, const UncertaintyBox& box, const SynthesisOptions& opt);

// The path-following gains placing the nominal closed loop's poles
// (continuous time, 1/s, negative) at `surge` (2) and `yaw` (3).
void place_path_poles(const vehicle::Params& nominal, double speed, const std::vector<double>& surge,
                      const std::vector<double>& yaw, control::PathFollowingGains& k);

}  // namespace shoal::design
