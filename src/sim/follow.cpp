#include "sim/follow.h"

#include <chrono>
#include <cmath>

#include "common/random.h"
#include "vehicle/sampled_hold.h"

namespace shoal::sim {

double ErrorStats::rms() const { return n ? std::sqrt(sum_sq / double(n)) : 0.0; }

FollowResult run_follow(const vehicle::Integrator& integrator, const control::Gains& gains,
                        const guidance::Path& path, const vehicle::State& start, const FollowOptions& o) {
  FollowResult r;
  // The target starts where the vehicle projects onto the path.
  const double s0 = path.project(guidance::Vec2(start.x, start.y), 0.0, path.length()).s;
  control::PathFollower law(integrator.params(), gains, &path, s0);
  BoundedNoise noise(o.seed);
  const double h = gains.h;
  const auto periods = static_cast<std::uint64_t>(std::floor(o.duration / h + 1e-9));
  if (o.record) r.samples.reserve(periods);
  vehicle::State x = start;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < periods; ++k) {
    const double t = double(k) * h;
    const control::PathErrors w = control::draw_path_errors(noise, o.noise);
    const bool at_end = law.target_at_end();
    const double target_s = law.target_s();  // where the errors below are measured
    const control::Command c = law.update(x, w);
    const control::PathErrors& e = law.errors();
    if (o.record) r.samples.push_back({t, x, c.input, e, target_s});
    if (at_end) {
      r.reached_end = true;
    } else if (t >= o.transient) {
      r.s1.add(e.s1);
      if (r.y1.n == 0 || std::abs(e.y1) > r.y1.max_abs) r.y1_max_time = t;
      r.y1.add(e.y1);
      r.psi.add(e.psi);
      r.du.add(e.du);
    }
    ++r.periods;
    r.saturated_periods += c.saturated;
    vehicle::hold_period(h, [&](double dt) { x = integrator.advance(x, c.input, dt); });
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.simulated_seconds = double(periods) * h;
  r.final_state = x;
  r.final_target_s = law.target_s();
  return r;
}

}  // namespace shoal::sim
