#pragma once
// A forward-looking range sensor (sonar): it reports the nearest point of an
// obstacle's boundary that lies within its range and field of view, with a
// bounded, seeded range error. The mission turns a report into OD when the
// obstacle comes close enough to the path ahead (the decision layer's test).
#include <optional>
#include <vector>

#include "common/random.h"
#include "guidance/detour.h"
#include "vehicle/vehicle.h"

namespace shoal::sim {

struct RangeSensorParams {
  double range = 60;          // m
  double half_fov = 1.047;    // rad (60 degrees each side of the bow)
  double range_noise = 0.5;   // m, bound of the additive range error
};

struct Detection {
  std::size_t obstacle = 0;   // index into the obstacle list
  double range = 0;           // measured (true + error), m
  double bearing = 0;         // relative to the bow, rad
  guidance::Vec2 point;       // the true nearest boundary point
};

// The nearest boundary point of one obstacle to p.
guidance::Vec2 nearest_boundary_point(const guidance::Obstacle& o, const guidance::Vec2& p);

// The closest obstacle seen, if any. Draws one range error per call.
std::optional<Detection> sense(const vehicle::State& x, const std::vector<guidance::Obstacle>& obstacles,
                               const RangeSensorParams& params, BoundedNoise& noise);

}  // namespace shoal::sim
