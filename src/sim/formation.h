#pragma once
// A leader on a path and N followers in a chain (AUV0 leads AUV1, AUV1 leads
// AUV2, ...), each follower in the left or right slot of its own leader:
// the runner behind `shoal formation` and its tests. Followers may start far
// away and gather first; they switch to formation keeping inside the
// admissible set.
#include <cstdint>
#include <vector>

#include "control/formation.h"
#include "control/gathering.h"
#include "sim/follow.h"

namespace shoal::sim {

struct FormationOptions {
  int followers = 2;
  bool right = false;            // right slots (theta* = +1.03) instead of left
  double duration = 300;         // s
  double transient = 100;        // s; keeping statistics start this long after handover
  std::uint64_t seed = 1;
  control::MeasurementModel noise;  // the leader's path errors; each follower's s and theta
  // Follower start states; empty: each starts exactly in its slot.
  std::vector<vehicle::State> starts;
  bool record = false;
};

struct FollowerReport {
  ErrorStats ds, dtheta;          // s - s*, theta - theta* while keeping, after the transient
  double handover_time = -1;      // s; 0 if it started in the keeping mode, -1 never
  double min_distance = 1e300;    // to its leader, m, over the whole run
  // Crossed its own leader's track (the line along the leader's course) less
  // than s* behind the leader, i.e. close to or ahead of it.
  bool crossed_track = false;
  int regathers = 0;              // fell out of the keeping region and gathered again
};

struct FormationResult {
  FollowResult leader;            // errors of the leader on its path (after the transient)
  std::vector<FollowerReport> followers;
  std::uint64_t periods = 0, saturated_periods = 0;  // all vehicles, all periods
  double simulated_seconds = 0, wall_seconds = 0;
  double min_separation = 1e300;  // between any two vehicles
  // When and between which vehicles (0 the leader) min_separation was seen;
  // -1: never measured (no period run), and min_separation means nothing.
  double min_separation_time = -1;
  int min_separation_a = -1, min_separation_b = -1;
  std::vector<std::vector<vehicle::State>> tracks;  // with record: per vehicle, one per period
  double saturation_share() const { return periods ? double(saturated_periods) / double(periods) : 0.0; }
};

FormationResult run_formation(const vehicle::Integrator& integrator, const control::Gains& gains,
                              const guidance::Path& path, const vehicle::State& leader_start,
                              const FormationOptions& options);

}  // namespace shoal::sim
