#include "sim/mission_output.h"

#include <fmt/format.h>

namespace shoal::sim {

namespace {
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

nlohmann::ordered_json or_null(std::optional<double> v) { return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(); }

nlohmann::ordered_json stats(const ErrorStats& e) {
  if (e.n == 0) return {{"rms", nullptr}, {"max_abs", nullptr}, {"samples", 0}};
  return {{"rms", e.rms()}, {"max_abs", e.max_abs}, {"samples", e.n}};
}

nlohmann::ordered_json closest_json(const Closest& c, const MissionResult& r, const char* b_key, bool b_is_vehicle) {
  if (!c.measured()) return {{"value_m", nullptr}, {"time_s", nullptr}, {"vehicle", nullptr}, {b_key, nullptr}};
  nlohmann::ordered_json b = b_is_vehicle ? nlohmann::ordered_json(r.names[c.b]) : nlohmann::ordered_json(c.b);
  return {{"value_m", c.value}, {"time_s", c.time}, {"vehicle", r.names[c.a]}, {b_key, b},
          {"first_breach_s", c.first_breach < 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(c.first_breach)}};
}
}  // namespace

std::string trajectories_csv(const MissionResult& r) {
  std::string out = "t,vehicle,x,y,psi,u,v,r,F,G,mode,supervisor_state\n";
  out.reserve(r.samples.size() * 110);
  for (const VehicleSample& s : r.samples) {
    out += fmt::format("{:.1f},{},{:.3f},{:.3f},{:.5f},{:.4f},{:.4f},{:.5f},{:.2f},{:.2f},{},{}\n", s.period * r.h,
                       csv_field(r.names[s.vehicle]), s.x.x, s.x.y, s.x.psi, s.x.u, s.x.v, s.x.r, s.u.F, s.u.G,
                       r.mode_of_state[s.vehicle][s.sup_state], csv_field(r.sup_state_names[s.vehicle][s.sup_state]));
  }
  return out;
}

std::string events_csv(const MissionResult& r) {
  std::string out = "t,vehicle,event,state_before,state_after,enabled,note\n";
  for (const EventRecord& e : r.events) {
    std::string enabled;
    for (const auto& x : e.enabled) enabled += (enabled.empty() ? "" : " ") + x;
    out += fmt::format("{:.1f},{},{},{},{},{},{}\n", e.t, csv_field(r.names[e.vehicle]), csv_field(e.event),
                       csv_field(e.before), csv_field(e.after), csv_field(enabled), csv_field(e.note));
  }
  return out;
}

std::vector<Failure> mission_failures(const MissionResult& r, double min_separation, std::optional<double> covered,
                                      double min_coverage) {
  std::vector<Failure> out;
  if (r.outcome_kind != Outcome::AreaCovered) {
    out.push_back({"goal_not_reached", r.mission_time, {r.names.empty() ? std::string() : r.names[0]}, std::nullopt,
                   fmt::format("the area was not covered: {}", r.outcome)});
  }
  if (covered && *covered < min_coverage) {
    out.push_back({"coverage", r.mission_time, {}, *covered,
                   fmt::format("the tracks covered {:.1f} % of the area outside obstacles, below min_coverage = {:g} %",
                               100 * *covered, 100 * min_coverage)});
  }
  for (std::size_t i = 1; i < r.final_states.size(); ++i) {
    if (!r.final_states[i].surfaced) continue;
    out.push_back({"vehicle_lost", std::nullopt, {r.names[i]}, std::nullopt,
                   fmt::format("{} surfaced and left the mission (state {})", r.names[i], r.final_states[i].state)});
  }
  if (r.commands_dropped > 0) {
    const std::string who = r.first_drop_vehicle >= 0 ? r.names[r.first_drop_vehicle] : std::string();
    out.push_back({"command_not_sent", r.first_drop_time, {who}, double(r.commands_dropped),
                   fmt::format("{} command(s) never sent (a full outbox), first {}'s at t = {:.1f} s",
                               r.commands_dropped, who, r.first_drop_time)});
  }
  if (r.separation.measured() && r.separation.first_breach >= 0) {
    const Closest& c = r.separation;
    out.push_back({"separation", c.first_breach, {r.names[c.a], r.names[c.b]}, c.value,
                   fmt::format("{} and {} came {:.2f} m apart at t = {:.1f} s (minimum separation {:g} m, first broken "
                               "at t = {:.1f} s)",
                               r.names[c.a], r.names[c.b], c.value, c.time, min_separation, c.first_breach)});
  }
  if (r.clearance.measured() && r.clearance.first_breach >= 0) {
    const Closest& c = r.clearance;
    out.push_back({"clearance", c.first_breach, {r.names[c.a]}, c.value,
                   fmt::format("{} entered obstacle {} ({:.2f} m inside at t = {:.1f} s, first at t = {:.1f} s)",
                               r.names[c.a], c.b, -c.value, c.time, c.first_breach)});
  }
  if (r.violations > 0) {
    const std::string who = r.first_violation_vehicle >= 0 ? r.names[r.first_violation_vehicle] : std::string();
    out.push_back({"supervisor_refusal", r.first_violation_time, {who}, double(r.violations),
                   fmt::format("the supervisors refused {} event(s) the executive tried, first {}'s at t = {:.1f} s",
                               r.violations, who, r.first_violation_time)});
  }
  if (!r.leader_string_in_spec) {
    const int i = r.leader_string_leaves_at;
    std::optional<double> t;
    const bool named = i >= 0 && i < static_cast<int>(r.leader_string.size()) &&
                       i < static_cast<int>(r.leader_string_times.size());
    if (named) t = r.leader_string_times[i];
    out.push_back({"outside_specification", t, {r.names.empty() ? std::string() : r.names[0]}, std::nullopt,
                   named ? fmt::format("the leader's event string leaves L(H) at event {} ('{}', t = {:.1f} s)", i + 1,
                                        r.leader_string[i], t.value_or(0))
                          : std::string("the leader's event string is not in L(H)")}); 
  }
  return out;
}

nlohmann::ordered_json failure_json(const Failure& f) {
  return {{"kind", f.kind}, {"time", or_null(f.time)}, {"vehicles", f.vehicles}, {"value", or_null(f.value)},
          {"reason", f.reason}};
}

nlohmann::ordered_json summary_json(const MissionResult& r, const std::vector<Failure>& failures,
                                    const nlohmann::ordered_json& extra) {
  nlohmann::ordered_json j;
  j["outcome"] = r.outcome;
  j["completed"] = r.completed;
  j["goal_met"] = failures.empty();
  nlohmann::ordered_json fj = nlohmann::ordered_json::array();
  for (const Failure& f : failures) fj.push_back(failure_json(f));
  j["failures"] = fj;
  j["mission_time_s"] = r.mission_time;
  j["formation_errors"] = {
      {"KLF", {{"distance", stats(r.keep_left.ds)}, {"bearing", stats(r.keep_left.dtheta)}}},
      {"KRF", {{"distance", stats(r.keep_right.ds)}, {"bearing", stats(r.keep_right.dtheta)}}},
      {"OFA", {{"distance", stats(r.avoid.ds)}}}};
  j["min_vehicle_separation_m"] = r.separation.measured() ? nlohmann::ordered_json(r.separation.value) : nlohmann::ordered_json();
  j["min_obstacle_clearance_m"] = r.clearance.measured() ? nlohmann::ordered_json(r.clearance.value) : nlohmann::ordered_json();
  j["closest_vehicles"] = closest_json(r.separation, r, "other", true);
  j["closest_obstacle"] = closest_json(r.clearance, r, "obstacle", false);
  j["saturation_share"] = r.periods ? nlohmann::ordered_json(r.saturation_share()) : nlohmann::ordered_json();
  nlohmann::ordered_json switches = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < r.names.size(); ++i) switches[r.names[i]] = r.mode_switches[i];
  j["mode_switches"] = switches;
  j["supervisor_violations"] = r.violations;
  j["leader_string_in_spec"] = r.leader_string_in_spec;
  j["leader_string"] = r.leader_string;
  nlohmann::ordered_json live = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < r.final_states.size(); ++i) {
    const auto& f = r.final_states[i];
    live.push_back({{"vehicle", r.names[i]}, {"state", f.state}, {"marked", f.marked},
                    {"events_to_marked", f.events_to_marked < 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(f.events_to_marked)}});
  }
  j["final_supervisor_states"] = live;
  j["simulated_per_wall_second"] = r.simulated_seconds / std::max(r.wall_seconds, 1e-9);
  for (const auto& [k, v] : extra.items()) j[k] = v;
  return j;
}

}  // namespace shoal::sim
