#pragma once
// An independent estimate of a covered share, for checking
// report::covered_share on real tracks: the points ((i + 1/2) pitch,
// (j + 1/2) pitch) of a square lattice anchored at the origin (not at the
// area's corner, and off an area's edges on whole metres), each
// counted when inside the area (even-odd) and outside every obstacle, and
// covered when within swath / 2 of a track segment. Every segment stamps the
// lattice points of its box grown by swath / 2 with the exact distance: no
// merging of segments, no row intervals, none of the report module's code.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "report/shapes.h"

namespace shoal::test {

inline bool inside_even_odd(const std::vector<report::Point>& p, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    if ((p[i][1] > y) != (p[j][1] > y) && x < p[i][0] + (y - p[i][1]) * (p[j][0] - p[i][0]) / (p[j][1] - p[i][1])) {
      in = !in;
    }
  }
  return in;
}

inline double sampled_covered_share(const std::vector<report::Point>& area, const std::vector<report::Circle>& circles,
                                    const std::vector<std::vector<report::Point>>& polygons,
                                    const std::vector<report::Polyline>& tracks, double swath, double pitch) {
  double xmin = area[0][0], xmax = xmin, ymin = area[0][1], ymax = ymin;
  for (const auto& p : area) {
    xmin = std::min(xmin, p[0]), xmax = std::max(xmax, p[0]);
    ymin = std::min(ymin, p[1]), ymax = std::max(ymax, p[1]);
  }
  // Lattice points (k + 1/2) pitch inside the bounding box.
  const auto at = [pitch](std::int64_t k) { return (double(k) + 0.5) * pitch; };
  const auto i0 = static_cast<std::int64_t>(std::ceil(xmin / pitch - 0.5)), i1 = static_cast<std::int64_t>(std::floor(xmax / pitch - 0.5));
  const auto j0 = static_cast<std::int64_t>(std::ceil(ymin / pitch - 0.5)), j1 = static_cast<std::int64_t>(std::floor(ymax / pitch - 0.5));
  const std::int64_t nx = i1 - i0 + 1, ny = j1 - j0 + 1;
  std::vector<std::uint8_t> covered(static_cast<std::size_t>(nx * ny), 0);
  const double r = swath / 2, r2 = r * r;
  for (const report::Polyline& t : tracks) {
    for (std::size_t k = 0; k < t.points.size(); ++k) {
      const report::Point& a = t.points[k];
      const report::Point& b = t.points[k + 1 < t.points.size() ? k + 1 : k];
      const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
      const auto lo_i = std::max(i0, static_cast<std::int64_t>(std::ceil((std::min(a[0], b[0]) - r) / pitch - 0.5)));
      const auto hi_i = std::min(i1, static_cast<std::int64_t>(std::floor((std::max(a[0], b[0]) + r) / pitch - 0.5)));
      const auto lo_j = std::max(j0, static_cast<std::int64_t>(std::ceil((std::min(a[1], b[1]) - r) / pitch - 0.5)));
      const auto hi_j = std::min(j1, static_cast<std::int64_t>(std::floor((std::max(a[1], b[1]) + r) / pitch - 0.5)));
      for (std::int64_t j = lo_j; j <= hi_j; ++j) {
        for (std::int64_t i = lo_i; i <= hi_i; ++i) {
          const double x = at(i), y = at(j);
          const double u = l2 > 0 ? std::clamp(((x - a[0]) * dx + (y - a[1]) * dy) / l2, 0.0, 1.0) : 0.0;
          const double ex = a[0] + u * dx - x, ey = a[1] + u * dy - y;
          if (ex * ex + ey * ey <= r2) covered[static_cast<std::size_t>((j - j0) * nx + (i - i0))] = 1;
        }
      }
    }
  }
  std::int64_t countable = 0, hit = 0;
  for (std::int64_t j = j0; j <= j1; ++j) {
    for (std::int64_t i = i0; i <= i1; ++i) {
      const double x = at(i), y = at(j);
      if (!inside_even_odd(area, x, y)) continue;
      bool blocked = false;
      for (const auto& c : circles) blocked = blocked || (x - c.x) * (x - c.x) + (y - c.y) * (y - c.y) <= c.r * c.r;
      for (const auto& p : polygons) blocked = blocked || inside_even_odd(p, x, y);
      if (blocked) continue;
      ++countable;
      hit += covered[static_cast<std::size_t>((j - j0) * nx + (i - i0))];
    }
  }
  return countable > 0 ? double(hit) / double(countable) : 0.0;
}

}  // namespace shoal::test
