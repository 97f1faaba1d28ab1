#pragma once
// Angle helpers every module uses (control laws, sensors, geometry).
#include <cmath>

namespace shoal {

// Angle wrapped to (-pi, pi].
inline double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

// arctan(tan(a)): an angle known only modulo pi (the paper's bearing, defined
// with the single-argument arctan), in (-pi/2, pi/2].
inline double modulo_pi(double a) {
  a = wrap_angle(a);
  if (a > M_PI / 2) a -= M_PI;
  if (a <= -M_PI / 2) a += M_PI;
  return a;
}

}  // namespace shoal
