// The forward range sensor: range, field of view, nearest point, bounded error.
#include <cmath>

#include <gtest/gtest.h>

#include "sim/range_sensor.h"

namespace shoal::sim {
namespace {

TEST(RangeSensor, SeesTheNearestObstacleAheadWithinRangeAndFieldOfView) {
  const std::vector<guidance::Obstacle> obstacles{guidance::Circle{guidance::Vec2(40, 0), 5},
                                                  guidance::Circle{guidance::Vec2(20, 30), 5},
                                                  guidance::ConvexPolygon{{{-30, -5}, {-20, -5}, {-20, 5}, {-30, 5}}}};
  RangeSensorParams p;
  p.range_noise = 0;
  BoundedNoise noise(1);
  vehicle::State x;  // at the origin, heading east
  // The first circle is 35 m dead ahead; the second's nearest point is at
  // bearing atan2(30, 20) = 56 deg (inside the 60 deg half field of view) and
  // 36.06 - 5 = 31.06 m away: the sensor reports the second.
  auto d = sense(x, obstacles, p, noise);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->obstacle, 1u);
  EXPECT_NEAR(d->range, std::hypot(20, 30) - 5, 1e-9);
  EXPECT_NEAR(d->bearing, std::atan2(30, 20), 1e-9);
  p.half_fov = 50 * M_PI / 180;  // now the second circle (56 deg) is outside the field of view
  d = sense(x, obstacles, p, noise);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->obstacle, 0u);
  EXPECT_NEAR(d->range, 35, 1e-9);
  x.psi = M_PI;  // facing west: the polygon 20 m astern is now ahead
  d = sense(x, obstacles, p, noise);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->obstacle, 2u);
  EXPECT_NEAR(d->range, 20, 1e-9);
  p.range = 15;
  EXPECT_FALSE(sense(x, obstacles, p, noise));
}

TEST(RangeSensor, RangeErrorIsBoundedAndSeeded) {
  const std::vector<guidance::Obstacle> obstacles{guidance::Circle{guidance::Vec2(30, 0), 5}};
  RangeSensorParams p;
  p.range_noise = 0.5;
  BoundedNoise a(7), b(7);
  vehicle::State x;
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 5000; ++i) {
    const auto da = sense(x, obstacles, p, a), db = sense(x, obstacles, p, b);
    ASSERT_TRUE(da && db);
    EXPECT_EQ(da->range, db->range);
    lo = std::min(lo, da->range);
    hi = std::max(hi, da->range);
  }
  EXPECT_GE(lo, 25 - 0.5);
  EXPECT_LE(hi, 25 + 0.5);
  EXPECT_LT(lo, 25 - 0.45);  // the whole error interval is used
  EXPECT_GT(hi, 25 + 0.45);
}

}  // namespace
}  // namespace shoal::sim
