#pragma once
#include <algorithm>
#include <cmath>

#include "common/angles.h"

namespace shoal::control {

// sat(a, b) = sign(a) min(|a|, b), the paper's saturation of feedback terms.
inline double sat(double a, double b) { return std::clamp(a, -b, b); }

// The angle helpers live in common/ (every module uses them).
using shoal::modulo_pi;
using shoal::wrap_angle;

}  // namespace shoal::control
