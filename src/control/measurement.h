#pragma once
// The measurement model every law sees, defined once: additive errors,
// uniform in [-b, b], on path following's variables (eq. 4) and on each
// sample of a follower's measured distance s and bearing theta to its leader
// (eq. 5). The defaults are the simulation's (a DVL/INS-class navigation
// solution and an acoustic range-bearing fix); the paper gives no numbers, so
// they are assumptions (docs/control.md). `shoal run`, `follow`, `formation`
// and `design verify` draw from it; an uncertainty box states its own.
#include "common/random.h"
#include "control/path_following.h"

namespace shoal::control {

struct MeasurementModel {
  double s1 = 0.05, y1 = 0.05;  // m
  double psi = 0.005;           // rad
  double du = 0.01;             // m/s
  double dr = 0.002;            // rad/s
  double distance = 0.02;       // m, per sample of s
  double bearing = 0.003;       // rad, per sample of theta
  MeasurementModel scaled(double f) const {
    return {s1 * f, y1 * f, psi * f, du * f, dr * f, distance * f, bearing * f};
  }
};

// One draw of path following's errors, in the order s1, y1, psi, du, dr (the
// order fixes what a seed replays).
inline PathErrors draw_path_errors(BoundedNoise& noise, const MeasurementModel& m) {
  PathErrors w;
  w.s1 = noise.uniform(m.s1);
  w.y1 = noise.uniform(m.y1);
  w.psi = noise.uniform(m.psi);
  w.du = noise.uniform(m.du);
  w.dr = noise.uniform(m.dr);
  return w;
}

}  // namespace shoal::control
