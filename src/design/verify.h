#pragma once
// Monte Carlo verification of a certificate (`shoal design verify`): seeded
// nonlinear sampled-data simulations of one law with the existing controllers
// and the RK4 plant, where the controller uses the nominal vehicle
// (box.nominal) and the plant a vehicle drawn from the box. Per error
// variable it reports the largest |e| seen in steady state (t >= settle) next
// to the certificate's bound; a run above a bound is an exceedance, so a
// certificate can fail here.
//
// What a run draws, all from (seed, run index), so run i is the same run
// whatever the number of runs (verify.cpp, draw_run):
//  - the plant: even runs at corners of the box (run 0 all coefficients low,
//    run 2 all high, the others a random mask), odd runs uniform inside it;
//  - the nominal speed u_d: at corner runs an end of box.speed (run 0 the
//    low end, run 2 the high end, then at random), else uniform;
//  - the path curvature (path following; the leader's for formation keeping):
//    at corner runs +c, -c, 0 in turn (c = box.curvature, resp.
//    box.leader_curvature), else uniform in [-c, c];
//  - the measurement errors: each measured quantity gets exactly +-bound at
//    every sample (never more), the sign by one of three adversarial
//    policies: a constant corner of the error box; the sign that hides the
//    true error (n = -b sign(e)); a pattern that excites the law's memory
//    (alternating from period to period for the path-following laws, at each
//    sub-sample the sign of the rate observer's weight for formation
//    keeping). Nine corner runs in a row meet every (curvature, policy)
//    pairing. A leader has its own uniform errors within the same bounds;
//  - the initial error: cert.edge_point(angles) at random angles, on the
//    edge of the absorbing set, mapped to the simulation's initial condition
//    (which states are mapped, and how: the comments in verify.cpp; states
//    that are controller internals start at their natural zero). Gathering
//    starts on the edge of the box's initial set instead.
// A run whose state stops being finite counts as infinitely large errors.
#include <cstdint>
#include <string>
#include <vector>

#include "control/gains.h"
#include "design/certificate.h"
#include "design/uncertainty.h"

namespace shoal::design {

struct VerifyOptions {
  int runs = 200;
  std::uint64_t seed = 1;
  double duration = 300;  // s per run (gathering: at least the certified periods, see below)
  double settle = 150;    // s; steady state is t >= settle
};

struct VariableReport {
  std::string name;
  double observed = 0;    // largest |e| seen in steady state over all runs (gathering: periods)
  double certified = 0;   // the certificate's bound on it
  int runs_exceeding = 0; // runs whose largest |e| is above the bound
  int worst_run = -1;     // the run that gave `observed` (replay with the same seed)
  bool exceeded() const { return observed > certified; }
  double ratio() const { return certified > 0 ? observed / certified : 0.0; }  // conservatism
};

struct VerifyReport {
  Law law = Law::path_following;
  int runs = 0;
  // The duration and settling time used (s). For a window certificate the
  // steady state starts no earlier than the certificate's entry time, and
  // the runs are lengthened to keep the steady window the options asked for.
  double duration = 0, settle = 0;
  std::vector<VariableReport> variables;  // model order of cert.states (a subset)
  double saturated_share = 0;  // share of the law's periods with a saturated feedback term, all runs
  int exceedances = 0;         // (run, variable) pairs above the bound
  int diverged = 0;            // runs whose state stopped being finite (all their errors count as infinite)
  // Gathering: the most periods after which a run stayed inside the keeping
  // law's admissible set, and the runs that were not inside at the end of
  // their horizon (each counted as an exceedance).
  int max_periods = 0;
  int unreached = 0;
  bool passed() const { return exceedances == 0; }
};

// Throws std::invalid_argument when cert.law != law, a state the law needs is
// not in cert.states, or the options are unusable (runs < 0, settle >= duration).
VerifyReport verify(Law law, const control::Gains& gains, const UncertaintyBox& box, const LawCertificate& cert,
                    const VerifyOptions& opt);

}  // namespace shoal::design
