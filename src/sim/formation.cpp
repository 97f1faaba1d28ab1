#include "sim/formation.h"

#include "vehicle/sampled_hold.h"

#include <chrono>
#include <cmath>

#include "common/random.h"
#include "control/saturation.h"

namespace shoal::sim {


FormationResult run_formation(const vehicle::Integrator& integrator, const control::Gains& gains,
                              const guidance::Path& path, const vehicle::State& leader_start,
                              const FormationOptions& o) {
  const int n = o.followers + 1;
  const control::Slot slot = o.right ? control::Slot::right() : control::Slot::left();
  const double h = gains.h;
  const int mu = gains.formation.mu;
  const double dt = h / mu;
  const auto& params = integrator.params();

  FormationResult r;
  r.followers.resize(o.followers);
  std::vector<vehicle::State> x(n);
  std::vector<vehicle::Input> u(n);
  x[0] = leader_start;
  for (int i = 1; i < n; ++i) {
    if (static_cast<std::size_t>(i - 1) < o.starts.size()) {
      x[i] = o.starts[i - 1];
    } else {
      const guidance::Vec2 p = control::slot_point(x[i - 1], slot);
      x[i] = x[i - 1];
      x[i].x = p.x();
      x[i].y = p.y();
    }
  }
  const double s0 = path.project(guidance::Vec2(leader_start.x, leader_start.y), 0.0, path.length()).s;
  control::PathFollower leader(params, gains, &path, s0);
  std::vector<control::FormationKeeper> keepers;
  std::vector<control::Gatherer> gatherers;
  std::vector<bool> keeping(n, false);
  std::vector<double> start_side(n, 0);
  keepers.reserve(n);
  gatherers.reserve(n);
  for (int i = 0; i < n; ++i) {
    keepers.emplace_back(params, gains, slot);
    gatherers.emplace_back(params, gains, slot);
  }
  for (int i = 1; i < n; ++i) {
    keeping[i] = control::ready_for_handover(x[i - 1], x[i], slot, gains.gathering);
    if (keeping[i]) r.followers[i - 1].handover_time = 0;
  }
  BoundedNoise noise(o.seed);
  const auto periods = static_cast<std::uint64_t>(std::floor(o.duration / h + 1e-9));
  if (o.record) {
    r.tracks.assign(n, {});
    for (auto& t : r.tracks) t.reserve(periods);
  }
  std::vector<double> leader_s(n, 0);  // arc length of each vehicle's leader on the path, for sides

  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < periods; ++k) {
    const double t = double(k) * h;
    // Commands at t_k.
    const control::PathErrors w = control::draw_path_errors(noise, o.noise);
    const bool at_end = leader.target_at_end();
    const control::Command lc = leader.update(x[0], w);
    u[0] = lc.input;
    r.saturated_periods += lc.saturated;
    if (!at_end && t >= o.transient) {
      r.leader.s1.add(leader.errors().s1);
      r.leader.y1.add(leader.errors().y1);
      r.leader.psi.add(leader.errors().psi);
      r.leader.du.add(leader.errors().du);
    }
    for (int i = 1; i < n; ++i) {
      FollowerReport& rep = r.followers[i - 1];
      control::Command c;
      if (!keeping[i]) {
        c = gatherers[i].update(x[i - 1], x[i], std::hypot(x[i - 1].u, x[i - 1].v));
        const vehicle::State& l = x[i - 1];
        const double lc = std::cos(l.psi), ls = std::sin(l.psi);
        const double side = -(x[i].x - l.x) * ls + (x[i].y - l.y) * lc;
        const double behind = -((x[i].x - l.x) * lc + (x[i].y - l.y) * ls);
        if (start_side[i] != 0 && side * start_side[i] < 0 && behind < slot.distance) rep.crossed_track = true;
        start_side[i] = side;
        if (gatherers[i].ready()) {
          keeping[i] = true;
          rep.handover_time = t;
          keepers[i].reset();
        }
      } else {
        const control::RelativePose now = control::relative_pose(x[i - 1], x[i]);
        if (!control::within_handover(now, slot, gains.gathering, 4)) {
          keeping[i] = false;  // far outside the keeping law's region: gather again
          ++rep.regathers;
        }
        c = keepers[i].update(x[i]);
        if (!at_end && rep.handover_time >= 0 && t >= rep.handover_time + o.transient) {
          const control::RelativePose rp = control::relative_pose(x[i - 1], x[i]);
          rep.ds.add(rp.s - slot.distance);
          rep.dtheta.add(control::modulo_pi(rp.theta - slot.bearing));
        }
      }
      u[i] = c.input;
      r.saturated_periods += c.saturated;
    }
    r.periods += n;
    if (o.record) {
      for (int i = 0; i < n; ++i) r.tracks[i].push_back(x[i]);
    }
    // Hold over [t_k, t_k + h), sampling distance and bearing mu times.
    const auto advance = [&](int i, double step) { x[i] = integrator.advance(x[i], u[i], step); };
    vehicle::hold_period(n, h, mu, advance, [&](int nu) {
      for (int i = 1; i < n; ++i) {
        const control::RelativePose rp = control::relative_pose(x[i - 1], x[i]);
        // Named draws: the order of two calls inside one argument list is unspecified.
        const double ws = noise.uniform(o.noise.distance);
        const double wt = noise.uniform(o.noise.bearing);
        keepers[i].observe(rp.s + ws, rp.theta + wt);
        r.followers[i - 1].min_distance = std::min(r.followers[i - 1].min_distance, rp.s);
      }
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
          const double d = std::hypot(x[i].x - x[j].x, x[i].y - x[j].y);
          if (r.min_separation_time < 0 || d < r.min_separation) {
            r.min_separation = d;
            r.min_separation_time = t + (nu + 1) * dt;
            r.min_separation_a = i;
            r.min_separation_b = j;
          }
        }
      }
    });
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.simulated_seconds = double(periods) * h;
  r.leader.final_state = x[0];
  r.leader.final_target_s = leader.target_s();
  r.leader.reached_end = leader.target_at_end();
  return r;
}

}  // namespace shoal::sim
