#include "control/gathering.h"

#include <algorithm>
#include <cmath>

#include "control/saturation.h"

namespace shoal::control {

bool ready_for_handover(const vehicle::State& leader, const vehicle::State& follower, const Slot& slot,
                        const GatheringParams& g) {
  return within_handover(relative_pose(leader, follower), slot, g) &&
         (slot_point(leader, slot) - guidance::Vec2(follower.x, follower.y)).norm() < 2 * g.handover_ds;
}

bool within_handover(const RelativePose& rp, const Slot& slot, const GatheringParams& g, double factor) {
  return std::abs(rp.s - slot.distance) < factor * g.handover_ds &&
         std::abs(modulo_pi(rp.theta - slot.bearing)) < factor * g.handover_dtheta;
}

Gatherer::Gatherer(const vehicle::Params& follower, const Gains& gains, Slot slot)
    : params_(&follower), g_(gains.gathering), sat_(gains.saturation), h_(gains.h),
      slot_(slot) {}

Command Gatherer::update(const vehicle::State& leader, const vehicle::State& f, double leader_speed,
                         const guidance::Vec2* others, int n_others) {
  const double keep_clear = g_.keep_clear;
  const double leader_course = leader.psi + side_slip(leader.u, leader.v);
  const double c = std::cos(leader_course), s = std::sin(leader_course);
  const guidance::Vec2 slot = slot_point(leader, slot_);
  along_ = (f.x - slot.x()) * c + (f.y - slot.y()) * s;
  across_ = -(f.x - slot.x()) * s + (f.y - slot.y()) * c;

  // Which side of the leader's track the slot and the follower are on.
  const double follower_side = -(f.x - leader.x) * s + (f.y - leader.y) * c;
  const double slot_side = -(slot.x() - leader.x) * s + (slot.y() - leader.y) * c;
  const double behind_leader = -((f.x - leader.x) * c + (f.y - leader.y) * s);
  double cross = across_;
  double along_gap = along_;
  if (follower_side * slot_side < 0) {
    // Wrong side: it drops back to 2 s* behind the slot on its own side and
    // crosses behind the leader only from there. The speed target stays the
    // drop-back one until the track is crossed: switched back to the slot's
    // at the same distance as the aim, the follower sped up, moved ahead of
    // that distance and dropped back again, period after period (F +-F_s),
    // and never crossed behind a slow leader.
    along_gap = along_ + 2 * slot_.distance;
    if (behind_leader < 2 * slot_.distance) cross = follower_side - (-slot_side);  // the mirrored approach line
  }
  const double L = g_.lookahead;
  double course_cmd = leader_course + std::atan2(-cross, L);
  // The command's own turn rate, fed forward to the rate feedback: the
  // leader's yaw rate plus the line of sight's. Without it the course loop
  // lags a turning line of sight by its rate times rate_feedback /
  // course_feedback, and its two terms, large and opposed, take the
  // saturation's room (the design model cannot see them cancel). Both
  // approach lines move across as cross' = U sin(course - leader course) +
  // r_l (distance behind the leader): the slot's line is fixed to the
  // leader's course frame, the mirrored one too.
  const double course_f = f.psi + side_slip(f.u, f.v);
  const double cross_rate =
      std::hypot(f.u, f.v) * std::sin(course_f - leader_course) + leader.r * behind_leader;
  double rate_cmd = leader.r - L * cross_rate / (L * L + cross * cross);
  const double extra = std::clamp(-g_.speed_gain * along_gap, -0.5 * leader_speed, g_.max_extra_speed);
  double speed_cmd = std::min(leader_speed + extra, params_->max_speed);
  // Ahead of where it aims, a follower drops back by going slower than the
  // slot moves, and from the wrong side it crosses at the slot's pace; a
  // slot at rest (the group leader waits at the end of its lane) it can
  // neither drop back from nor cross behind that way (it stopped 2 s* behind
  // on its own side). So it turns back towards a point 2 s* behind its aim on
  // the aim's line, or crosses straight to the slot's line 2 s* behind the
  // slot, and comes in from behind.
  const double floor = std::min(kMinSpeed, leader_speed);
  if (leader_speed < kMinSpeed) {
    const bool crossing = follower_side * slot_side < 0 && behind_leader >= 2 * slot_.distance;
    const double back = crossing ? along_ + 2 * slot_.distance : along_gap + 2 * slot_.distance;
    const double off = crossing ? across_ : cross;  // the target's line, across
    if (crossing || along_gap > g_.handover_ds) {
      course_cmd = std::atan2(-back * s - off * c, -back * c + off * s);
      rate_cmd = 0;  // towards a point that hardly moves
      speed_cmd = kMinSpeed;
    }
  }
  // Keep clear of the other vehicles: a repulsion added to the commanded
  // direction, growing linearly inside keep_clear, and a slow-down for one ahead.
  guidance::Vec2 dir(std::cos(course_cmd), std::sin(course_cmd));
  double slow = 1.0;
  for (int j = 0; j < n_others; ++j) {
    const guidance::Vec2 away = guidance::Vec2(f.x, f.y) - others[j];
    const double d = away.norm();
    if (d >= keep_clear || d < 1e-6) continue;
    const double w = (keep_clear - d) / keep_clear;
    dir += 2.0 * w * away / d;
    rate_cmd = 0;  // the command is no longer the line of sight
    if (away.dot(guidance::Vec2(std::cos(f.psi), std::sin(f.psi))) < 0) slow = std::min(slow, 1.0 - 0.7 * w);
  }
  course_cmd = std::atan2(dir.y(), dir.x());
  speed_cmd = std::max(floor, speed_cmd * slow);

  const double fs_raw = g_.speed_feedback * (f.u - speed_cmd);
  const double gs_raw =
      g_.course_feedback * wrap_angle(course_f - course_cmd) + g_.rate_feedback * (f.r - rate_cmd);
  const Command cmd = saturated_command(*params_, f, fs_raw, gs_raw, sat_, h_);

  ready_ = ready_for_handover(leader, f, slot_, g_);
  return cmd;
}

}  // namespace shoal::control
