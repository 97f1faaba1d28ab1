#pragma once
// The uncertainty a certificate holds for (models/uncertainty/*.yaml): an
// interval for every vehicle coefficient, bounds on every measurement error,
// the nominal speed range and the path curvature bound. Read at the boundary:
// every problem is one shoal::InputError naming the file, line and key.
//
//   coefficients:            # relative half-widths around the nominal vehicle
//     m: 0.05                #   (all 13 coefficients of the vehicle file, each once)
//     ...
//   speed: [1.0, 2.0]        # nominal speed range u_d, m/s
//   curvature: 0.12          # |c| of the followed path, 1/m
//   leader_curvature: 0      # |c| of the leader's path while the follower keeps formation
//   measurement:             # bounds on the additive errors, |n| <= b
//     s1: 0.05  y1: 0.05  psi: 0.005  du: 0.01  dr: 0.002  distance: 0.02  bearing: 0.003
//   gathering:               # initial error set the gathering certificate starts from
//     along: 60  across: 40  # m, follower's offset from its slot along / across the leader's course
//   avoidance_geometry: [0.3, 0.8]  # d(s)/d(speed difference) on paths parallel to the leader's
//   formation_start:         # optional: the start set formation keeping's certificate enters from
//     ds: 0.1  dtheta: 0.01  dV: 0.003  dpsi: 0.003  r: 0.001  v: 0.001
//                            # (m, rad, m/s, rad, rad/s, m/s); without it, fractions of its window bound
#include <cstdint>
#include <string>

#include "control/measurement.h"
#include <vector>

#include "vehicle/vehicle.h"

namespace shoal::design {

struct Interval {
  double lo = 0, hi = 0;
  double mid() const { return 0.5 * (lo + hi); }
  bool contains(double x) const { return lo <= x && x <= hi; }
};

// The measurement errors the box covers (control/measurement.h: the one model).
using MeasurementBounds = control::MeasurementModel;

// Formation keeping's start set, where the box states one: the follower's
// errors when the keeper takes over (its feedback and rate observers start
// at zero, as the law's first period has them).
struct FormationStart {
  bool stated = false;
  double ds = 0, dV = 0, dtheta = 0, dpsi = 0, r = 0, v = 0;
};

struct UncertaintyBox {
  std::string source;
  std::vector<std::string> names;     // coefficient names, file order
  std::vector<double> relative;       // their relative half-widths
  vehicle::Params nominal, lo, hi;    // field-wise intervals around the nominal
  Interval speed{1.0, 2.0};
  double curvature = 0.12;
  double leader_curvature = 0;
  MeasurementBounds measurement;
  double gathering_along = 60, gathering_across = 40;
  Interval avoidance_geometry{0.3, 0.8};
  FormationStart formation_start;

  // The box with every half-width multiplied by `factor` (and the measurement
  // bounds too): shrinking it must never make a certified bound larger.
  UncertaintyBox scaled(double factor) const;
  // Corner `mask` (bit i: coefficient i at its upper end), and a uniform draw.
  vehicle::Params corner(std::uint64_t mask) const;
  template <class Rng>
  vehicle::Params sample(Rng& unit01) const;  // unit01(): a double in [0, 1)
  int dimension() const { return static_cast<int>(names.size()); }
};

UncertaintyBox load_uncertainty(const std::string& path, const vehicle::Params& nominal);
UncertaintyBox parse_uncertainty(const std::string& text, const std::string& source, const vehicle::Params& nominal);

// Access to a coefficient of Params by its file name (m, Iz, X_udot, ...).
double& coefficient(vehicle::Params& p, const std::string& name);
double coefficient(const vehicle::Params& p, const std::string& name);
const std::vector<std::string>& coefficient_names();

template <class Rng>
vehicle::Params UncertaintyBox::sample(Rng& unit01) const {
  vehicle::Params p = nominal;
  for (const std::string& n : names) {
    const double a = coefficient(lo, n), b = coefficient(hi, n);
    coefficient(p, n) = a + (b - a) * unit01();
  }
  return p;
}

}  // namespace shoal::design
