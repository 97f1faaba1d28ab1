#include "sim/range_sensor.h"

#include <cmath>

#include "control/saturation.h"

namespace shoal::sim {

namespace {
guidance::Vec2 nearest_on_segment(const guidance::Vec2& a, const guidance::Vec2& b, const guidance::Vec2& p) {
  const guidance::Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return a + t * d;
}
}  // namespace

guidance::Vec2 nearest_boundary_point(const guidance::Obstacle& o, const guidance::Vec2& p) {
  if (const auto* c = std::get_if<guidance::Circle>(&o)) {
    const guidance::Vec2 d = p - c->center;
    const double n = d.norm();
    return n > 0 ? guidance::Vec2(c->center + d * (c->radius / n)) : guidance::Vec2(c->center + guidance::Vec2(c->radius, 0));
  }
  const auto& v = std::get<guidance::ConvexPolygon>(o).vertices;
  guidance::Vec2 best = v.front();
  double best_d = INFINITY;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const guidance::Vec2 q = nearest_on_segment(v[i], v[(i + 1) % v.size()], p);
    const double d = (q - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = q;
    }
  }
  return best;
}

std::optional<Detection> sense(const vehicle::State& x, const std::vector<guidance::Obstacle>& obstacles,
                               const RangeSensorParams& params, BoundedNoise& noise) {
  const guidance::Vec2 p(x.x, x.y);
  const double error = noise.uniform(params.range_noise);
  std::optional<Detection> best;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const guidance::Vec2 q = nearest_boundary_point(obstacles[i], p);
    const double r = (q - p).norm();
    if (r > params.range) continue;
    const double bearing = control::wrap_angle(std::atan2(q.y() - p.y(), q.x() - p.x()) - x.psi);
    if (std::abs(bearing) > params.half_fov) continue;
    if (!best || r < (best->point - p).norm()) best = Detection{i, std::max(0.0, r + error), bearing, q};
  }
  return best;
}

}  // namespace shoal::sim
