// The decision layer: every choice among the controllable events phi(x) enables, with the world's preferences as a ranking.
#include "sim/executive.h"

#include <fmt/format.h>

namespace shoal::sim::detail {

// The run ends at once: the supervisor enables nothing that makes progress.
void Executive::stop_no_way(const Auv& a, double t, const std::string& what) {
  std::string enabled;
  for (des::EventId e : a.sup->enabled_controllable()) enabled += (enabled.empty() ? "" : ", ") + a.sup->events().name(e);
  finished_ = true;
  r_.outcome = fmt::format("the supervisor allows no way to {}: {} in state {} at t = {:.1f} s (phi enables: {})", what,
                           r_.names[a.index], a.sup->state_name(), t, enabled.empty() ? "nothing" : enabled);
  r_.outcome_kind = Outcome::SupervisorAllowsNoWay;
}

void Executive::decide(Auv& a, double t) {
  using Ev = mission::MessageShadow::Event;
  const Mode m = a.mode();
  const BoundEvents& ev = *a.ev;
  auto enabled = [&](des::EventId e) { return a.sup->enabled(e); };
  if (a.index == 0) {
    if (m == Mode::PC && !a.after_fsd) {
      // The planner ranks the feasible sides (the shorter detour first); the
      // supervisor decides which of them may be taken.
      std::array<int, 2> order{0, 1};
      const auto length = [&](int i) { return a.bypass_options[i] ? a.bypass_options[i]->path.length() : INFINITY; };
      if (length(1) < length(0)) order = {1, 0};
      if (!a.bypass_options[0] && !a.bypass_options[1]) {
        finished_ = true;
        r_.outcome = fmt::format("no feasible detour around obstacle {} at t = {:.1f} s: the leader stops", a.obstacle, t);
        r_.outcome_kind = Outcome::NoFeasibleDetour;
        return;
      }
      for (int i : order) {
        if (!a.bypass_options[i]) continue;
        const des::EventId e = i == 1 ? ev.ROA : ev.LOA;
        if (!enabled(e)) continue;
        a.detour = a.bypass_options[i];
        const std::string other = a.bypass_options[1 - i] ? fmt::format("{:.0f} m", length(1 - i)) : "infeasible";
        if (fire(a, e, t, fmt::format("bypass on the {}: {:.0f} m detour (the other side: {})", i == 1 ? "right" : "left",
                                      length(i), other))) {
          a.detour_law = std::make_unique<control::PathFollower>(a.integrator->params(), s_.gains, &a.detour->path, 0.0);
          a.detour_law->set_forward_only(true);
        }
        return;
      }
      stop_no_way(a, t, fmt::format("bypass obstacle {} (feasible: {})", a.obstacle,
                                    a.bypass_options[0] && a.bypass_options[1] ? "both sides"
                                    : a.bypass_options[0]                      ? "the left side only"
                                                                               : "the right side only"));
      return;
    }
    // After the detour, and in G, the supervisor says how the group goes on:
    // a formation at once (MFL, MFR) or gathering first (ML, MR), in that
    // order of preference among what phi enables.
    const std::array<std::pair<des::EventId, Ev>, 4> goes_on{
        {{ev.MFL, Ev::MFL}, {ev.MFR, Ev::MFR}, {ev.ML, Ev::ML}, {ev.MR, Ev::MR}}};
    if (m == Mode::PC && a.after_fsd) {
      for (const auto& [e, msg] : goes_on) {
        if (!enabled(e)) continue;
        fire(a, e, t, "after the detour, as the supervisor enables");
        send_all(a, msg, t);
        a.after_fsd = false;
        return;
      }
      stop_no_way(a, t, "go on after the detour");
      return;
    }
    if (m == Mode::G) {
      const bool can_left = enabled(ev.MFL), can_right = enabled(ev.MFR);
      if (!can_left && !can_right) {
        for (const auto& [e, msg] : goes_on) {
          if (!enabled(e)) continue;
          fire(a, e, t, "gathering first, as the supervisor enables");
          send_all(a, msg, t);
          return;
        }
        stop_no_way(a, t, fmt::format("make a formation for lane {}", a.lane + 1));
        return;
      }
      // The next formation is the one phi enables; where it enables both,
      // the one the followers are ready for, else the one they were told.
      bool right = can_right;
      if (can_left && can_right) {
        const int told = a.downstream.empty() ? Ev::ML : a.downstream.front().shadow.last();
        right = followers_ready(a, true) || (!followers_ready(a, false) && (told == Ev::MR || told == Ev::MFR));
      }
      tell_followers_side(a, right, t);
      const bool on_lane = a.lane < static_cast<int>(plan_.lanes.size()) &&
                           a.survey->target_s() >= plan_.lanes[a.lane].s_start;
      if (!on_lane || !followers_ready(a, right)) return;
      fire(a, right ? ev.MFR : ev.MFL, t, "followers gathered");
      send_all(a, right ? Ev::MFR : Ev::MFL, t);
    }
    return;
  }
  if (m == Mode::W) {
    if (a.wait_since < 0) a.wait_since = t;
    if (t - a.wait_since >= s_.wait_timeout && enabled(ev.timeout)) fire(a, ev.timeout, t, "leader not found in time");
  } else {
    a.wait_since = -1;
  }
  drive_followers(a, t);
}

}  // namespace shoal::sim::detail
