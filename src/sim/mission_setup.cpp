#include "sim/mission_setup.h"

namespace shoal::sim {

MissionSetup mission_setup(const scenario::Scenario& s) {
  MissionSetup m;
  m.name = s.name;
  m.seed = s.seed;
  m.duration = s.duration;
  m.substep = s.integrator_substep;
  m.survey.polygon = s.area.polygon;
  m.survey.heading = s.area.lane_heading;
  m.survey.spacing = s.area.lane_spacing;
  m.survey.first_turn = s.area.first_turn;
  m.obstacles = s.obstacles;
  m.current = scenario::make_current(s.current);
  m.gains = s.gains;
  m.slot_distance = s.slot.distance;
  m.slot_bearing = s.slot.bearing;
  m.sensor.range = s.sensors.sonar.range;
  m.sensor.half_fov = s.sensors.sonar.half_fov;
  m.sensor.range_noise = s.sensors.sonar.range_noise;
  m.detection_margin = s.sensors.sonar.detection_margin;
  m.detour_clearance = s.detour_clearance;
  m.noise_scale = s.sensors.navigation_noise_scale;
  m.link = {s.link.range, s.link.delay, s.link.loss_rate, s.link.resend_period};
  m.wait_timeout = s.wait_timeout;
  m.min_separation = s.min_separation;
  m.leader_plant = s.supervisors.leader_plant.model;
  m.leader_spec = s.supervisors.leader_spec.model;
  m.follower_plant = s.supervisors.follower_plant.model;
  m.follower_spec = s.supervisors.follower_spec.model;
  m.relay_plant = s.supervisors.relay_plant.model;
  m.relay_spec = s.supervisors.relay_spec.model;
  // The executive wants the group leader first: order the fleet leader-first
  // along the chains (the scenario guarantees one leader and no cycles).
  std::vector<int> order;
  std::vector<int> new_index(s.fleet.size(), -1);
  for (std::size_t i = 0; i < s.fleet.size(); ++i) {
    if (s.fleet[i].leader_index < 0) order.push_back(static_cast<int>(i));
  }
  for (std::size_t k = 0; k < order.size(); ++k) {
    for (std::size_t i = 0; i < s.fleet.size(); ++i) {
      if (s.fleet[i].leader_index == order[k]) order.push_back(static_cast<int>(i));
    }
  }
  for (std::size_t k = 0; k < order.size(); ++k) new_index[order[k]] = static_cast<int>(k);
  for (int i : order) {
    const auto& v = s.fleet[i];
    m.fleet.push_back({v.name, v.params, v.start, v.leader_index < 0 ? -1 : new_index[v.leader_index]});
  }
  for (const auto& o : s.link_outages) {
    for (std::size_t k = 0; k < m.fleet.size(); ++k) {
      if (m.fleet[k].name == o.vehicle) m.outages.push_back({static_cast<int>(k), o.from, o.to});
    }
  }
  return m;
}

}  // namespace shoal::sim
