#pragma once
// The share of a scenario's area outside its obstacles that a mission's
// tracks covered (report/coverage.h): every vehicle's track, every sample,
// rasterized with the scenario's swath on 1 m cells. The one definition
// `shoal run`'s verdict (min_coverage) and the tests use. Header-only glue
// between sim's results and the report module (a caller links both).
#include <variant>
#include <vector>

#include "report/coverage.h"
#include "scenario/scenario.h"
#include "sim/mission.h"
#include "sim/mission_output.h"

namespace shoal::sim {

inline double mission_coverage(const scenario::Scenario& s, const MissionResult& r) {
  std::vector<report::Point> area;
  std::vector<report::Circle> circles;
  std::vector<std::vector<report::Point>> polygons;
  for (const auto& p : s.area.polygon) area.push_back({p.x(), p.y()});
  for (const auto& o : s.obstacles) {
    if (const auto* c = std::get_if<guidance::Circle>(&o)) {
      circles.push_back({c->center.x(), c->center.y(), c->radius});
    } else {
      polygons.emplace_back();
      for (const auto& p : std::get<guidance::ConvexPolygon>(o).vertices) polygons.back().push_back({p.x(), p.y()});
    }
  }
  std::vector<report::Polyline> tracks(r.names.size());
  for (const auto& smp : r.samples) tracks[smp.vehicle].points.push_back({smp.x.x, smp.x.y});
  return report::covered_share(area, circles, polygons, tracks, s.sensors.swath_width, 1.0);
}

// The mission's verdict against its scenario, the one `shoal run`, the
// family bench and the tests use: every failure of mission_failures,
// coverage against the scenario's min_coverage included.
inline std::vector<Failure> mission_verdict(const scenario::Scenario& s, const MissionResult& r) {
  return mission_failures(r, s.min_separation, mission_coverage(s, r), s.min_coverage);
}

}  // namespace shoal::sim
