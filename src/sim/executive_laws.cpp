// Mode -> sampled-data law -> command, held over the period.
#include "sim/executive.h"

#include <fmt/format.h>

namespace shoal::sim::detail {

control::Command Executive::command(Auv& a) {
  control::Command c;
  const Mode m = a.mode();
  const control::PathErrors w = control::draw_path_errors(noise_, measurement_);
  if (m == Mode::S || a.done) {
    a.done = m == Mode::S;
    return c;  // surfaced: no thrust
  }
  if (a.index == 0) {
    if (m == Mode::OA && a.detour_law) return a.detour_law->update(a.x, w);
    // Waiting stops; gathering goes on along the path, slower, so the
    // followers can catch up with their new slots. Near the end of the lane
    // while still gathering it creeps, and at the end it stops: BR (and with
    // it the lane count) exists only in a formation mode, so a leader that
    // ran on in G would survey the next lane unseen by its supervisor and
    // fire BR for the old one after MFL/MFR.
    const bool on_a_lane = a.lane < static_cast<int>(plan_.lanes.size());
    const double to_end = on_a_lane ? plan_.lanes[a.lane].s_end - a.survey->target_s() : 1e300;
    const double speed = m == Mode::W ? 0.0
                         : m == Mode::G ? (to_end <= 0 ? 0.0 : to_end <= 5.0 ? 0.3 : 0.7) * s_.gains.nominal_speed
                                        : s_.gains.nominal_speed;
    a.survey->set_nominal_speed(speed);
    return a.survey->update(a.x, w);
  }
  const Auv& l = auv_[a.leader];
  const double leader_speed = std::hypot(l.x.u, l.x.v);
  switch (m) {
    case Mode::KLF:
    case Mode::KRF:
      return a.keeper->update(a.x);
    case Mode::OFA:
      if (a.avoider) return a.avoider->update(l.x, a.x, leader_speed);
      break;
    case Mode::OA:
      if (a.detour_law) return a.detour_law->update(a.x, w);
      break;
    case Mode::W:
      return c;  // hold: drift to a stop
    default:
      break;
  }
  // Gather towards where the slot will be once the group has formed: the
  // leader's ideal pose down the chain from the group leader, not the leader's
  // actual pose (which may itself still be gathering and swinging about).
  a.gatherer->set_slot(slot_for(a.right_side));
  Vec2 others[8];
  int n_others = 0;
  // Its own leader among them: the slot is taken from the ideal pose, not
  // from where that leader is (it may be on its own detour). At the slot the
  // leader is s* = 11.66 m away, beyond keep_clear (gathering.keep_clear:
  // 8 m in mission.yaml).
  for (const Auv& b : auv_) {
    if (b.index == a.index || n_others == 8) continue;
    others[n_others++] = Vec2(b.x.x, b.x.y);
  }
  // Obstacles too: their nearest boundary point is kept clear the same way,
  // so a follower gathering across an obstacle swings round it.
  for (const auto& o : s_.obstacles) {
    if (n_others == 8) break;
    const Vec2 q = nearest_boundary_point(o, Vec2(a.x.x, a.x.y));
    if ((q - Vec2(a.x.x, a.x.y)).norm() < 15.0) others[n_others++] = q;
  }
  // The slot moves with the group leader, whatever its own leader does.
  const vehicle::State ideal = ideal_pose(a.leader, a.right_side);
  return a.gatherer->update(ideal, a.x, std::hypot(ideal.u, ideal.v), others, n_others);
}

}  // namespace shoal::sim::detail
