#pragma once
// One vehicle on one path under the path-following law: the runner behind
// `shoal follow`, its tests and its benchmark. The stepping loop makes no heap
// allocation once set up (a test counts them).
#include <cstdint>
#include <vector>

#include "control/gains.h"
#include "control/path_following.h"
#include "control/measurement.h"
#include "guidance/path.h"
#include "vehicle/integrator.h"

namespace shoal::sim {


struct FollowOptions {
  double duration = 300;    // s
  double transient = 100;   // s; statistics start after this
  std::uint64_t seed = 1;
  control::MeasurementModel noise;  // path following's variables only
  bool record = false;      // keep one sample per period
};

struct ErrorStats {
  double max_abs = 0, sum_sq = 0;
  std::uint64_t n = 0;
  void add(double e) {
    const double a = e < 0 ? -e : e;
    max_abs = a > max_abs ? a : max_abs;
    sum_sq += e * e;
    ++n;
  }
  double rms() const;
};

struct Sample {
  double t;
  vehicle::State x;
  vehicle::Input input;
  control::PathErrors errors;
  double target_s;
};

struct FollowResult {
  ErrorStats s1, y1, psi, du;     // after the transient
  std::uint64_t periods = 0, saturated_periods = 0;
  double simulated_seconds = 0, wall_seconds = 0;
  bool reached_end = false;       // the target ran out of path before the end
  double final_target_s = 0;      // m: the target's arc length when the run stopped
  double y1_max_time = -1;        // s: when the largest |y1| after the transient was seen; -1 no sample
  vehicle::State final_state;
  std::vector<Sample> samples;    // with record
  double saturation_share() const { return periods ? double(saturated_periods) / double(periods) : 0.0; }
};

FollowResult run_follow(const vehicle::Integrator& integrator, const control::Gains& gains,
                        const guidance::Path& path, const vehicle::State& start, const FollowOptions& options);

}  // namespace shoal::sim
