// World sensing: the uncontrollable events each AUV's supervisor receives (OD, FSD, BR, LL, LF), obstacles and detours, the group's reference poses.
#include "sim/executive.h"

#include <fmt/format.h>

namespace shoal::sim::detail {

bool Executive::outage(int v, double t) const {
  for (const auto& o : s_.outages) {
    if (o.vehicle == v && t >= o.from && t < o.to) return true;
  }
  return false;
}

// The obstacle (not yet bypassed) the range sensor sees closer than the
// detection margin to the vehicle's path ahead.
std::optional<int> Executive::obstacle_ahead(Auv& a) {
  // An obstacle bypassed stays "passed" only while the sonar still sees it:
  // once out of range or behind, meeting it again (the next lane) is a new
  // encounter.
  for (std::size_t i = 0; i < s_.obstacles.size(); ++i) {
    if (!a.passed[i]) continue;
    const Vec2 p(a.x.x, a.x.y);
    const Vec2 q = nearest_boundary_point(s_.obstacles[i], p);
    const double bearing = control::wrap_angle(std::atan2(q.y() - p.y(), q.x() - p.x()) - a.x.psi);
    if ((q - p).norm() > s_.sensor.range || std::abs(bearing) > s_.sensor.half_fov) a.passed[i] = 0;
  }
  const auto d = sense(a.x, s_.obstacles, s_.sensor, sensor_noise_);
  if (!d || a.passed[d->obstacle]) return std::nullopt;
  const guidance::Obstacle& o = s_.obstacles[d->obstacle];
  double closest = 1e300;
  if (a.index == 0) {
    const double s0 = a.survey->target_s();
    for (double sp = s0; sp <= std::min(s0 + s_.sensor.range, plan_.path.length()); sp += 2) {
      closest = std::min(closest, guidance::obstacle_distance(o, plan_.path.position(sp)));
    }
  } else {
    const control::CourseLine ln = own_course(a);
    for (double k = 0; k <= s_.sensor.range; k += 2) {
      closest = std::min(closest, guidance::obstacle_distance(o, ln.start + ln.direction * k));
    }
  }
  // The same test the detour planner applies: an obstacle the path keeps
  // clear of by the clearance needs no bypass.
  if (closest >= s_.detour_clearance) return std::nullopt;
  return static_cast<int>(d->obstacle);
}

Vec2 obstacle_centre(const guidance::Obstacle& o) {
  if (const auto* c = std::get_if<guidance::Circle>(&o)) return c->center;
  Vec2 centre = Vec2::Zero();
  const auto& v = std::get<guidance::ConvexPolygon>(o).vertices;
  for (const auto& p : v) centre += p;
  return centre / static_cast<double>(v.size());
}

// A detour around obstacle o from lane arc s_from: first on the side away
// from the obstacle's centre, then on the other; each refusal is logged.
Executive::DetourPlan Executive::plan_detour_for(Auv& a, const guidance::Path& lane, double s_from, int o,
                                                 double max_offset, double t) {
  const double y1 = lane.frame_at(obstacle_centre(s_.obstacles[o]), s_from).y1;
  const guidance::Side first = y1 > 0 ? guidance::Side::Right : guidance::Side::Left;
  for (const guidance::Side side : {first, first == guidance::Side::Left ? guidance::Side::Right : guidance::Side::Left}) {
    guidance::DetourSpec spec;
    spec.obstacle = s_.obstacles[o];
    spec.side = side;
    spec.clearance = s_.detour_clearance + kTrackingAllowance;
    spec.max_offset = max_offset;
    try {
      a.detour = guidance::plan_detour(lane, s_from, spec);
      return side == guidance::Side::Left ? DetourPlan::Left : DetourPlan::Right;
    } catch (const guidance::PlanningError& e) {
      if (e.kind() == guidance::PlanningError::Kind::NotNeeded) return DetourPlan::NotNeeded;
      r_.events.push_back({t, a.index, "-", a.sup->state_name(), a.sup->state_name(), {},
                           fmt::format("no detour on the {}: {}", side == guidance::Side::Left ? "left" : "right",
                                       e.what())});
    }
  }
  return DetourPlan::Infeasible;
}

// Both sides are planned: the supervisor decides which one is taken (in PC),
// the planner only says which are feasible and how long each is.
bool Executive::plan_leader_detour(Auv& a, double t) {
  a.bypass_options = {};
  for (const guidance::Side side : {guidance::Side::Left, guidance::Side::Right}) {
    guidance::DetourSpec spec;
    spec.obstacle = s_.obstacles[a.obstacle];
    spec.side = side;
    spec.clearance = s_.detour_clearance + kTrackingAllowance;
    spec.max_offset = s_.survey.spacing;
    try {
      a.bypass_options[side == guidance::Side::Right] = guidance::plan_detour(plan_.path, a.survey->target_s(), spec);
    } catch (const guidance::PlanningError& e) {
      if (e.kind() == guidance::PlanningError::Kind::NotNeeded) return false;  // clear of the lane after all
      r_.events.push_back({t, a.index, "-", a.sup->state_name(), a.sup->state_name(), {},
                           fmt::format("no detour on the {}: {}", side == guidance::Side::Left ? "left" : "right",
                                       e.what())});
    }
  }
  return true;
}

// A follower bypasses on a straight lane along the course it can hold.
bool Executive::plan_own_detour(Auv& a, int o, double t) {
  const control::CourseLine ln = own_course(a);
  const Vec2 p = ln.start, dir = ln.direction;
  a.own_lane = guidance::Path::through({p, p + dir * 150.0, p + dir * 300.0});
  const DetourPlan plan = plan_detour_for(a, *a.own_lane, 0.0, o, std::numeric_limits<double>::infinity(), t);
  if (plan == DetourPlan::NotNeeded) a.passed[o] = 1;
  return plan == DetourPlan::Left || plan == DetourPlan::Right;
}

// The pose the group's formation hangs from: the group leader's. While it
// is on its detour the group re-forms on the lane, so it is the leader's
// point on the lane, with the lane's heading: hung from the detouring leader
// itself, the slots swung with each of its turns and a gathering follower
// chased them across the lane and into the leader's way.
vehicle::State Executive::group_reference() const {
  const Auv& l = auv_[0];
  if (l.mode() != Mode::OA || !l.detour) return l.x;
  const double mid = 0.5 * (l.detour->s_from + l.detour->s_rejoin);
  const double s = plan_.path.project(Vec2(l.x.x, l.x.y), mid, mid - l.detour->s_from + 5.0).s;
  vehicle::State x;
  const Vec2 p = plan_.path.position(s);
  x.x = p.x();
  x.y = p.y();
  x.psi = plan_.path.heading(s);
  x.u = std::hypot(l.x.u, l.x.v);
  return x;
}

// Where vehicle v should be once the group has formed on `right`'s side:
// down the chain of slots from the group's reference pose (of this period).
vehicle::State Executive::ideal_pose(int v, bool right) const {
  if (auv_[v].leader < 0) return reference_;
  const vehicle::State up = ideal_pose(auv_[v].leader, right);
  const Vec2 p = control::slot_point(up, slot_for(right));
  vehicle::State x = up;  // same course and speed as the group leader
  x.x = p.x();
  x.y = p.y();
  return x;
}

// Every follower still in the mission is gathered for the formation on
// `right`'s side or already keeping it, as `by` last heard from their status
// reports (not from their true states).
bool Executive::followers_ready(const Auv& by, bool right) const {
  for (std::size_t i = 1; i < auv_.size(); ++i) {
    if (!ready_as_heard(by, static_cast<int>(i), right)) return false;
  }
  return true;
}

// In G for `right`'s side and inside the keeping law's admissible set twice
// over: against the slot it gathers for (the ideal pose down the chain, the
// gatherer's own test) and against its actual leader, the pose the keeper
// will regulate against. The first alone let AUV2 start keeping on an AUV1
// still settling into its own slot: 1.69 m and 0.31 rad from the slot
// (handover at 1.5 m, 0.15 rad), and with stiffer bearing gains it diverged.
bool Executive::gathered(const Auv& f, bool right) const {
  if (f.mode() != Mode::G || f.right_side != right || !f.gatherer->ready()) return false;
  return control::within_handover(control::relative_pose(auv_[f.leader].x, f.x), slot_for(right), s_.gains.gathering);
}

void Executive::world_events(Auv& a, double t) {
  const Mode m = a.mode();
  if (a.index == 0) {
    if (m == Mode::PFL || m == Mode::PFR || m == Mode::G) {
      if (auto o = obstacle_ahead(a)) {
        a.obstacle = *o;
        // Plan at once: the planner may find the lane clear after all (no OD),
        // or no feasible bypass on either side (OD, then the run ends in PC).
        if (!plan_leader_detour(a, t)) {
          a.passed[*o] = 1;
          return;
        }
        // A refused OD (a plant without it in this mode) is one refusal per
        // encounter, not one per period.
        if (!fire(a, a.ev->OD, t, fmt::format("obstacle {} within {:.0f} m of the path ahead", *o, s_.detour_clearance))) {
          a.passed[*o] = 1;
        }
        return;
      }
    }
    if ((m == Mode::PFL || m == Mode::PFR) && a.lane < static_cast<int>(plan_.lanes.size()) &&
        a.survey->target_s() >= plan_.lanes[a.lane].s_end) {
      ++a.lane;
      if (a.lane >= static_cast<int>(plan_.lanes.size())) {
        finished_ = true;
        r_.completed = true;
        r_.outcome = "area covered";
        r_.outcome_kind = Outcome::AreaCovered;
        return;
      }
      fire(a, a.ev->BR, t, fmt::format("end of lane {}", a.lane));
      return;
    }
    if (m == Mode::OA && a.detour_law && a.detour_law->target_at_end() && a.detour_law->errors().s1 > -3.0) {
      a.passed[a.obstacle] = 1;
      a.survey->set_path(&plan_.path, a.detour->s_rejoin);
      a.detour_law.reset();
      a.after_fsd = true;
      fire(a, a.ev->FSD, t, "back on the lane");
    }
    return;
  }
  // Followers: link contact with the leader.
  const Auv& l = auv_[a.leader];
  const bool contact = !outage(a.index, t) && !outage(l.index, t) &&
                       link_.in_contact(std::hypot(l.x.x - a.x.x, l.x.y - a.x.y));
  // The leader's shadow of this follower's specification follows its LL and
  // LF (a stand-in for the link monitor on the leader's side).
  Downstream* up = nullptr;
  for (Downstream& d : auv_[a.leader].downstream) up = d.follower == a.index ? &d : up;
  if (a.in_contact && !contact) {
    a.in_contact = false;
    if (a.sup->possible_in_plant(a.ev->LL) && fire(a, a.ev->LL, t, "acoustic contact with the leader lost")) {
      up->shadow.apply(mission::MessageShadow::LL);
    }
  } else if (!a.in_contact && contact) {
    a.in_contact = true;
    if (a.sup->possible_in_plant(a.ev->LF) && fire(a, a.ev->LF, t, "acoustic contact regained")) {
      up->shadow.apply(mission::MessageShadow::LF);
    }
  }
  const Mode fm = a.mode();
  if (fm == Mode::G || fm == Mode::KLF || fm == Mode::KRF || fm == Mode::W) {
    if (auto o = obstacle_ahead(a)) {
      if (plan_own_detour(a, *o, t)) {
        a.obstacle = *o;
        a.avoider = std::make_unique<control::FormationAvoider>(a.integrator->params(), s_.gains, &a.detour->path, 0.0,
                                                                s_.slot_distance);
        a.detour_law = std::make_unique<control::PathFollower>(a.integrator->params(), s_.gains, &a.detour->path, 0.0);
        a.detour_law->set_forward_only(true);
        if (!fire(a, a.ev->OD, t,
                  fmt::format("obstacle {} ahead; own detour {:.0f} m, clearance {:.1f} m", *o, a.detour->path.length(),
                              a.detour->min_clearance))) {
          a.passed[*o] = 1;  // refused: one refusal per encounter
        }
        return;
      }
    }
  }
  if ((fm == Mode::OFA || fm == Mode::OA) && a.detour) {
    const control::PathFollower& law = fm == Mode::OFA ? a.avoider->law() : *a.detour_law;
    if (law.target_at_end() && law.errors().s1 > -3.0) {
      a.passed[a.obstacle] = 1;
      a.detour.reset();
      fire(a, a.ev->FSD, t, "detour done");
      return;
    }
  }
  // Own border: past the end of the group leader's current lane, or already
  // turned back along it (a follower inside the turn, told to gather for the
  // next lane, may turn before it reaches that line: its count then lagged
  // and fired BR on a later lane at the wrong place).
  if ((fm == Mode::KLF || fm == Mode::KRF || fm == Mode::G) && a.lane < auv_[0].lane &&
      a.lane < static_cast<int>(plan_.lanes.size())) {
    const guidance::Lane& ln = plan_.lanes[a.lane];
    const Vec2 dir = (ln.end - ln.start).normalized();
    const bool turned_back = Vec2(std::cos(a.x.psi), std::sin(a.x.psi)).dot(dir) < 0;
    if ((Vec2(a.x.x, a.x.y) - ln.end).dot(dir) >= 0 || turned_back) {
      ++a.lane;
      // The side of the next lane's formation is not decided here: the group
      // leader's supervisor decides it, and the follower is told (ML / MR).
      fire(a, a.ev->BR, t, "past the end of the lane");
    }
  }
}

}  // namespace shoal::sim::detail
