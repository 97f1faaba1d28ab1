// The executive's start-up (supervisors checked, events and modes bound, the fleet) and its loop.
#include "sim/executive.h"
#include "vehicle/sampled_hold.h"

#include <fmt/format.h>

namespace shoal::sim::detail {

Mode mode_of(const std::string& plant_state) {
  static const std::pair<const char*, Mode> table[] = {{"G", Mode::G},     {"PFL", Mode::PFL}, {"PFR", Mode::PFR},
                                                       {"PC", Mode::PC},   {"OA", Mode::OA},   {"W", Mode::W},
                                                       {"S", Mode::S},     {"KLF", Mode::KLF}, {"KRF", Mode::KRF},
                                                       {"OFA", Mode::OFA}};
  for (const auto& [name, m] : table) {
    if (plant_state == name) return m;
  }
  return Mode::Unknown;
}

// An event the executive needs: its id, or an input error naming the model
// and what the executive uses it for.
des::EventId need_event(const mission::Supervisor& sup, const char* event, const des::Automaton& plant,
                        const char* role, const char* use) {
  if (const auto e = sup.events().find(event)) return *e;
  throw InputError(plant.source(), 0,
                   fmt::format("the {} models (plant {} and its specification) have no event '{}', which the mission "
                               "executive {}",
                               role, plant.name(), event, use));
}

BoundEvents bind_leader_events(const mission::Supervisor& sup, const des::Automaton& plant) {
  BoundEvents b;
  const char* r = "leader";
  b.OD = need_event(sup, "OD", plant, r, "fires when the sonar sees an obstacle close to the lane ahead");
  b.FSD = need_event(sup, "FSD", plant, r, "fires when a detour has rejoined the lane");
  b.BR = need_event(sup, "BR", plant, r, "fires at the end of each lane");
  b.LOA = need_event(sup, "LOA", plant, r, "fires to bypass an obstacle on the left");
  b.ROA = need_event(sup, "ROA", plant, r, "fires to bypass an obstacle on the right");
  b.MFL = need_event(sup, "MFL", plant, r, "fires and sends to make the left formation");
  b.MFR = need_event(sup, "MFR", plant, r, "fires and sends to make the right formation");
  b.ML = need_event(sup, "ML", plant, r, "fires and sends to gather for the left formation");
  b.MR = need_event(sup, "MR", plant, r, "fires and sends to gather for the right formation");
  b.message = {b.MFL, b.MFR, b.ML, b.MR};
  return b;
}

BoundEvents bind_follower_events(const mission::Supervisor& sup, const des::Automaton& plant) {
  BoundEvents b;
  const char* r = "follower";
  b.OD = need_event(sup, "OD", plant, r, "fires when a follower's sonar sees an obstacle on its course");
  b.FSD = need_event(sup, "FSD", plant, r, "fires when a follower's detour is done");
  b.BR = need_event(sup, "BR", plant, r, "fires when a follower passes the end of the lane");
  b.LL = need_event(sup, "LL", plant, r, "fires when a follower loses acoustic contact with its leader");
  b.LF = need_event(sup, "LF", plant, r, "fires when a follower regains acoustic contact");
  b.MFL = need_event(sup, "MFL", plant, r, "fires on the message 'make the left formation'");
  b.MFR = need_event(sup, "MFR", plant, r, "fires on the message 'make the right formation'");
  b.ML = need_event(sup, "ML", plant, r, "fires on the message 'gather for the left formation'");
  b.MR = need_event(sup, "MR", plant, r, "fires on the message 'gather for the right formation'");
  b.timeout = need_event(sup, "timeout", plant, r, "fires when a follower has waited too long for its leader");
  b.message = {b.MFL, b.MFR, b.ML, b.MR};
  return b;
}

// The mode of every supervisor state, from its plant state's name; a plant
// state the executive has no law for is an input error.
std::vector<Mode> bind_modes(const mission::Supervisor& sup, const des::Automaton& plant, const char* role) {
  std::vector<Mode> out;
  for (des::StateId x = 0; x < sup.num_states(); ++x) {
    const Mode m = mode_of(sup.plant_state_name(x));
    if (m == Mode::Unknown) {
      throw InputError(plant.source(), 0,
                       fmt::format("the {} plant {} has the state '{}', which is not a mode the mission executive "
                                   "drives (G, PFL, PFR, PC, OA, W, S, KLF, KRF, OFA)",
                                   role, plant.name(), sup.plant_state_name(x)));
    }
    out.push_back(m);
  }
  return out;
}

// The start-up check: K must be controllable and nonblocking, so that the
// supervisor is K itself (supC(K) = K); otherwise the run stops with the
// engine's counterexample, naming the specification.
des::SynthesisResult synthesize_checked(const std::vector<const des::Automaton*>& plants, const des::Automaton& spec,
                                        const char* who) {
  const des::CheckReport c = des::check_specification({plants, {&spec}});
  const auto word = [](const std::optional<des::Witness>& w) {
    return w && !w->word.empty() ? fmt::format("{}", fmt::join(w->word, " ")) : std::string("(empty string)");
  };
  if (!c.controllable) {
    throw InputError(spec.source(), 0,
                     fmt::format("the {} specification is not controllable: after '{}' the uncontrollable '{}' escapes",
                                 who, word(c.controllability_witness), c.controllability_witness->event));
  }
  if (!c.nonblocking) {
    throw InputError(spec.source(), 0,
                     fmt::format("the {} specification blocks: after '{}' no marked state can be reached", who,
                                 word(c.blocking_witness)));
  }
  des::SynthesisResult r = des::synthesize({plants, {&spec}});
  if (r.empty()) throw InputError(spec.source(), 0, fmt::format("the {} supervisor is empty", who));
  return r;
}

// Keeps the least distance seen, and the first time it went below `bound`.
void note_closest(Closest& c, double d, double bound, double t, int a, int b) {
  if (d < c.value) c = {d, t, a, b, c.first_breach};
  if (d < bound && c.first_breach < 0) c.first_breach = t;
}

void Executive::setup() {
  if (s_.fleet.empty()) throw InputError("", 0, "fleet: no vehicle");
  leader_syn_ = std::make_unique<des::SynthesisResult>(synthesize_checked({&s_.leader_plant}, s_.leader_spec, "leader"));
  follower_syn_ =
      std::make_unique<des::SynthesisResult>(synthesize_checked({&s_.follower_plant}, s_.follower_spec, "follower"));
  try {
    plan_ = guidance::plan_lawnmower(s_.survey);
  } catch (const guidance::PlanningError& e) {
    throw InputError("", 0, fmt::format("area: {}", e.what()));
  }
  for (double sp = 0; sp <= plan_.path.length(); sp += 2) r_.planned_path.push_back(plan_.path.position(sp));
  const std::size_t n = s_.fleet.size();
  auv_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Auv& a = auv_[i];
    const MissionVehicle& v = s_.fleet[i];
    a.index = static_cast<int>(i);
    a.leader = v.leader;
    if (i > 0 && (v.leader < 0 || v.leader >= static_cast<int>(n))) {
      throw InputError("", 0, fmt::format("fleet[{}]: a follower needs a leader", i));
    }
    if (v.leader >= 0) {
      auv_[v.leader].followers.push_back(a.index);
      auv_[v.leader].downstream.push_back({a.index, mission::MessageShadow(s_.follower_spec), {}, {}});
    }
    a.sup = std::make_unique<mission::Supervisor>(i == 0 ? *leader_syn_ : *follower_syn_, v.name);
    if (i == 0 && leader_modes_.empty()) {
      leader_ev_ = bind_leader_events(*a.sup, s_.leader_plant);
      leader_modes_ = bind_modes(*a.sup, s_.leader_plant, "leader");
    }
    if (i > 0 && follower_modes_.empty()) {
      follower_ev_ = bind_follower_events(*a.sup, s_.follower_plant);
      follower_modes_ = bind_modes(*a.sup, s_.follower_plant, "follower");
    }
    a.heard.resize(n);
    a.ev = i == 0 ? &leader_ev_ : &follower_ev_;
    a.modes = i == 0 ? &leader_modes_ : &follower_modes_;
    a.x = v.start;
    a.integrator = std::make_unique<vehicle::Integrator>(v.params, s_.current, s_.substep);
    a.passed.assign(s_.obstacles.size(), 0);
    a.keeper = std::make_unique<control::FormationKeeper>(a.integrator->params(), s_.gains, slot_for(false));
    a.gatherer = std::make_unique<control::Gatherer>(a.integrator->params(), s_.gains, slot_for(false));
    r_.names.push_back(v.name);
    std::vector<std::string> modes, states;
    for (des::StateId x = 0; x < a.sup->num_states(); ++x) {
      modes.push_back(a.sup->plant_state_name(x));
      states.push_back(a.sup->state_name(x));
    }
    r_.mode_of_state.push_back(modes);
    r_.sup_state_names.push_back(states);
  }
  // A follower that leads commands its own followers through the supervisor
  // of its relay role, synthesized and checked like the others.
  for (Auv& a : auv_) {
    if (a.index == 0 || a.downstream.empty()) continue;
    if (!relay_syn_) {
      relay_syn_ = std::make_unique<des::SynthesisResult>(
          synthesize_checked({&s_.follower_plant, &s_.relay_plant}, s_.relay_spec, "relay"));
    }
    for (Downstream& d : a.downstream) {
      d.relay.emplace(mission::Supervisor(*relay_syn_, r_.names[a.index] + " relay"), a.sup->events(), s_.relay_plant);
    }
  }
  Auv& l = auv_[0];
  const double s0 = plan_.path.project(Vec2(l.x.x, l.x.y), 0, plan_.path.length()).s;
  l.survey = std::make_unique<control::PathFollower>(l.integrator->params(), s_.gains, &plan_.path, s0);
  r_.mode_switches.assign(n, 0);
  r_.h = s_.gains.h;
}

MissionResult Executive::run() {
  setup();
  const double h = s_.gains.h;
  const int mu = s_.gains.formation.mu;
  const auto periods = static_cast<std::uint64_t>(std::floor(s_.duration / h + 1e-9));
  const std::size_t n = auv_.size();
  r_.samples.reserve(std::min<std::uint64_t>(periods, 200000) * n);
  std::vector<control::Command> cmd(n);
  std::vector<double> keep_since(n, -1);
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t k = 0;
  for (; k < periods && !finished_; ++k) {
    const double t = double(k) * h;
    if (s_.progress && k % 500 == 0) s_.progress(double(k) / double(periods));
    for (auto& a : auv_) world_events(a, t);
    if (finished_) break;
    for (auto& a : auv_) exchange(a, t);
    for (auto& a : auv_) decide(a, t);
    if (finished_) break;
    reference_ = group_reference();
    for (std::size_t i = 0; i < n; ++i) {
      cmd[i] = command(auv_[i]);
      auv_[i].u = cmd[i].input;
      r_.saturated += cmd[i].saturated;
      ++r_.periods;
      r_.samples.push_back({static_cast<std::uint32_t>(k), static_cast<std::uint16_t>(i), auv_[i].sup->state(),
                            auv_[i].x, auv_[i].u});
    }
    // Formation errors per keeping mode, against each follower's own leader.
    for (std::size_t i = 1; i < n; ++i) {
      const Auv& a = auv_[i];
      const Mode m = a.mode();
      const control::RelativePose rp = control::relative_pose(auv_[a.leader].x, a.x);
      if (m == Mode::KLF || m == Mode::KRF) {
        const double bearing = m == Mode::KRF ? s_.slot_bearing : -s_.slot_bearing;
        ErrorWindow& wdw = m == Mode::KLF ? r_.keep_left : r_.keep_right;
        wdw.ds.add(rp.s - s_.slot_distance);
        wdw.dtheta.add(control::modulo_pi(rp.theta - bearing));
      } else if (m == Mode::OFA) {
        r_.avoid.ds.add(rp.s - s_.slot_distance);
      }
    }
    const auto advance = [&](int i, double dt) { auv_[i].x = auv_[i].integrator->advance(auv_[i].x, auv_[i].u, dt); };
    vehicle::hold_period(static_cast<int>(n), h, mu, advance, [&](int nu) {
      for (std::size_t i = 1; i < n; ++i) {
        Auv& a = auv_[i];
        const control::RelativePose rp = control::relative_pose(auv_[a.leader].x, a.x);
        const double ws = noise_.uniform(measurement_.distance);
        const double wt = noise_.uniform(measurement_.bearing);
        a.keeper->observe(rp.s + ws, rp.theta + wt);
      }
      const double t_sub = (double(k) + double(nu + 1) / mu) * h;
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = i + 1; j < n; ++j) {
          const double d = std::hypot(auv_[i].x.x - auv_[j].x.x, auv_[i].x.y - auv_[j].x.y);
          note_closest(r_.separation, d, s_.min_separation, t_sub, int(i), int(j));
        }
        for (std::size_t o = 0; o < s_.obstacles.size(); ++o) {
          const double d = guidance::obstacle_distance(s_.obstacles[o], Vec2(auv_[i].x.x, auv_[i].x.y));
          note_closest(r_.clearance, d, 0.0, t_sub, int(i), int(o));
        }
      }
    });
  }
  r_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r_.simulated_seconds = double(k) * h;
  r_.min_separation = r_.separation.value;
  r_.min_clearance = r_.clearance.value;
  r_.mission_time = r_.simulated_seconds;
  if (r_.outcome.empty()) r_.outcome = "duration reached before the area was covered";
  // The leader's event string against its specification H.
  r_.leader_string_leaves_at = first_event_outside_language(s_.leader_spec, r_.leader_string);
  r_.leader_string_in_spec = r_.leader_string_leaves_at == -1;
  for (const Auv& a : auv_) {
    r_.final_states.push_back(
        {a.sup->state_name(), a.sup->marked(), a.sup->events_to_marked(), a.mode() == Mode::S || a.done});
  }
  return r_;
}

}  // namespace shoal::sim::detail

namespace shoal::sim {

MissionResult run_mission(const MissionSetup& setup) { return detail::Executive(setup).run(); }

}  // namespace shoal::sim
