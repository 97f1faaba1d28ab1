#pragma once
// The sampled-data hold, the one stepping loop of every simulation (`shoal
// run`, `follow`, `formation`, `design verify`): the inputs computed at t_k
// are held over [t_k, t_k + h) in mu equal sub-intervals; in each, every
// vehicle is advanced (in index order), then `after_substep(nu)` samples
// what the laws and the records measure at t_k + (nu + 1) h / mu (a
// follower's distance and bearing, separations). advance(i, dt) moves
// vehicle i by dt under its held input. Header-only: the callers' lambdas
// inline, and nothing allocates.
namespace shoal::vehicle {

template <class Advance, class AfterSubstep>
void hold_period(int vehicles, double h, int mu, Advance&& advance, AfterSubstep&& after_substep) {
  const double dt = h / mu;
  for (int nu = 0; nu < mu; ++nu) {
    for (int i = 0; i < vehicles; ++i) advance(i, dt);
    after_substep(nu);
  }
}

// One vehicle, one sub-interval (no sampling inside the period).
template <class Advance>
void hold_period(double h, Advance&& advance) {
  hold_period(1, h, 1, [&](int, double dt) { advance(dt); }, [](int) {});
}

}  // namespace shoal::vehicle
