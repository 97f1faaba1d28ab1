#include "sim/mission.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <limits>
#include <cmath>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "control/avoidance.h"
#include "control/formation.h"
#include "control/gathering.h"
#include "control/measurement.h"
#include "common/random.h"
#include "control/path_following.h"
#include "control/saturation.h"
#include "des/checks.h"
#include "common/input_error.h"
#include "des/synthesis.h"
#include "mission/message_shadow.h"
#include "mission/reliable.h"
#include "mission/supervisor.h"
#include "sim/string_in_language.h"
#include "vehicle/integrator.h"

namespace shoal::sim {

namespace {

using guidance::Vec2;

// Detours are planned this much wider than the configured clearance, so that
// the vehicle's tracking error (up to about 0.3 m on a lane, more in the turns
// of a detour) does not take it inside the clearance it was given. Measured
// over seeds 1-16 of the default scenario: a follower in OFA, pushed by the
// distance term, overshoots a detour's first turn by up to 2.4 m; with 1 m,
// seeds 7, 9, 10 ended 4.2-4.8 m from the rock (5 m configured).
constexpr double kTrackingAllowance = 3.0;  // m

enum class Mode { G, PFL, PFR, PC, OA, W, S, KLF, KRF, OFA, Unknown };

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

// The events the executive fires or reads, bound once at start-up to the
// ids of one role's supervisor (kNoEvent: the role does not use it), so the
// per-period loop compares ids, never strings.
struct BoundEvents {
  des::EventId OD = des::kNoEvent, FSD = des::kNoEvent, BR = des::kNoEvent, LOA = des::kNoEvent,
               ROA = des::kNoEvent, MFL = des::kNoEvent, MFR = des::kNoEvent, ML = des::kNoEvent, MR = des::kNoEvent,
               LL = des::kNoEvent, LF = des::kNoEvent, timeout = des::kNoEvent;
  // The messages of the link (mission::MessageShadow::MFL..MR) as events.
  std::array<des::EventId, 4> message{};
};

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
des::SynthesisResult synthesize_checked(const des::Automaton& plant, const des::Automaton& spec, const char* who) {
  const des::CheckReport c = des::check_specification({{&plant}, {&spec}});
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
  des::SynthesisResult r = des::synthesize({{&plant}, {&spec}});
  if (r.empty()) throw InputError(spec.source(), 0, fmt::format("the {} supervisor is empty", who));
  return r;
}

// A leader's link to one of its followers: what it last commanded and
// which messages the follower will accept (mission/message_shadow.h).
struct Downstream {
  int follower;
  mission::MessageShadow shadow;
  mission::CommandOutbox out;  // commands sent and not yet acknowledged: no new plan until they are
};

// A follower's status report (mission/reliable.h payload): what its leader
// and the group leader read its readiness from, instead of its true state.
enum StatusBit : int { kKeepingLeft = 1, kKeepingRight = 2, kReadyLeft = 4, kReadyRight = 8, kDone = 16 };

struct Auv {
  int index = 0;
  int leader = -1;
  mission::CommandInbox inbox;           // commands from its leader
  mission::StatusOutbox status;          // its status, to its leader [0] and the group leader [1]
  std::vector<mission::StatusView> heard;  // a leader: the latest status of every vehicle
  std::vector<int> followers;
  std::vector<Downstream> downstream;  // one per follower
  std::unique_ptr<mission::Supervisor> sup;
  vehicle::State x;
  vehicle::Input u;
  std::unique_ptr<vehicle::Integrator> integrator;
  // controllers
  std::unique_ptr<control::PathFollower> survey, detour_law;
  std::unique_ptr<control::FormationKeeper> keeper;
  std::unique_ptr<control::Gatherer> gatherer;
  std::unique_ptr<control::FormationAvoider> avoider;
  std::optional<guidance::Detour> detour;
  std::optional<guidance::Path> own_lane;  // a follower's straight lane for its detour
  int obstacle = -1;                       // the obstacle being bypassed
  std::vector<std::uint8_t> passed;        // obstacles already bypassed
  bool right_side = false;                 // a follower's commanded formation side
  bool formation_right = false;            // a follower: side of the last formation made (MFL / MFR received)
  int lane = 0;                            // lane of the lawn-mower (leader), or the border count (follower)
  bool in_contact = true;
  double wait_since = -1;
  bool after_fsd = false;
  bool done = false;
  const BoundEvents* ev = nullptr;         // its role's event ids
  const std::vector<Mode>* modes = nullptr;  // its role's supervisor state -> mode
  // The leader's bypass options planned at OD, left and right (empty: not feasible).
  std::array<std::optional<guidance::Detour>, 2> bypass_options;
  Mode mode() const { return (*modes)[sup->state()]; }
};

// Keeps the least distance seen, and the first time it went below `bound`.
void note_closest(Closest& c, double d, double bound, double t, int a, int b) {
  if (d < c.value) c = {d, t, a, b, c.first_breach};
  if (d < bound && c.first_breach < 0) c.first_breach = t;
}

class Executive {
 public:
  explicit Executive(const MissionSetup& s) : s_(s), noise_(s.seed), sensor_noise_(s.seed ^ 0x5eed5eedULL),
                                               link_(s.link, s.seed ^ 0x11c4ULL, 1024) {}

  MissionResult run();

 private:
  void setup();
  bool fire(Auv& a, des::EventId event, double t, const std::string& note);
  void stop_no_way(const Auv& a, double t, const std::string& what);
  void send(Auv& from, Downstream& to, mission::MessageShadow::Event event, double t);
  void transmit(const Auv& from, int to, mission::MessageKind kind, int event, std::uint32_t seq, double t,
                const char* what);
  void exchange(Auv& a, double t);
  void take_command(Auv& a, const mission::Message& msg, double t);
  int status_payload(const Auv& f) const;
  bool ready_as_heard(const Auv& by, int f, bool right) const;
  void send_all(Auv& from, mission::MessageShadow::Event event, double t);
  void tell_followers_side(Auv& a, bool right, double t);
  void drive_followers(Auv& a, double t);
  void world_events(Auv& a, double t);
  void decide(Auv& a, double t);
  control::Command command(Auv& a);
  bool outage(int v, double t) const;
  std::optional<int> obstacle_ahead(Auv& a);
  control::CourseLine own_course(const Auv& a) const {
    return control::settled_course(*a.integrator, a.x, s_.gains.saturation.torque, s_.gains.h);
  }
  bool plan_own_detour(Auv& a, int obstacle, double t);
  enum class DetourPlan { Left, Right, NotNeeded, Infeasible };
  DetourPlan plan_detour_for(Auv& a, const guidance::Path& lane, double s_from, int o, double max_offset, double t);
  bool plan_leader_detour(Auv& a, double t);
  bool followers_ready(const Auv& by, bool right) const;
  bool gathered(const Auv& f, bool right) const;
  vehicle::State group_reference() const;
  vehicle::State ideal_pose(int v, bool right) const;
  control::Slot slot_for(bool right) const {
    return {s_.slot_distance, right ? s_.slot_bearing : -s_.slot_bearing};
  }

  const MissionSetup& s_;
  BoundedNoise noise_, sensor_noise_;
  mission::AcousticLink link_;
  guidance::Lawnmower plan_;
  std::vector<Auv> auv_;
  MissionResult r_;
  std::unique_ptr<des::SynthesisResult> leader_syn_, follower_syn_;
  BoundEvents leader_ev_, follower_ev_;
  std::vector<Mode> leader_modes_, follower_modes_;
  bool finished_ = false;
  vehicle::State reference_;  // group_reference() of the current period
  const control::MeasurementModel measurement_ = control::MeasurementModel{}.scaled(s_.noise_scale);
};

bool Executive::outage(int v, double t) const {
  for (const auto& o : s_.outages) {
    if (o.vehicle == v && t >= o.from && t < o.to) return true;
  }
  return false;
}

void Executive::setup() {
  if (s_.fleet.empty()) throw InputError("", 0, "fleet: no vehicle");
  leader_syn_ = std::make_unique<des::SynthesisResult>(synthesize_checked(s_.leader_plant, s_.leader_spec, "leader"));
  follower_syn_ =
      std::make_unique<des::SynthesisResult>(synthesize_checked(s_.follower_plant, s_.follower_spec, "follower"));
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
      auv_[v.leader].downstream.push_back({a.index, mission::MessageShadow(s_.follower_spec), {}});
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
  Auv& l = auv_[0];
  const double s0 = plan_.path.project(Vec2(l.x.x, l.x.y), 0, plan_.path.length()).s;
  l.survey = std::make_unique<control::PathFollower>(l.integrator->params(), s_.gains, &plan_.path, s0);
  r_.mode_switches.assign(n, 0);
  r_.h = s_.gains.h;
}

bool Executive::fire(Auv& a, des::EventId event, double t, const std::string& note) {
  EventRecord rec{t, a.index, a.sup->events().name(event), a.sup->state_name(), "", {}, note};
  for (des::EventId e : a.sup->enabled_controllable()) rec.enabled.push_back(a.sup->events().name(e));
  const std::string mode_before = a.sup->plant_state_name();
  const mission::FireResult fr = a.sup->fire(event);
  if (fr != mission::FireResult::Fired) {
    rec.after = rec.before;
    rec.note = fmt::format("REFUSED ({}){}", mission::to_string(fr), note.empty() ? "" : ": " + note);
    if (r_.violations++ == 0) {
      r_.first_violation_time = t;
      r_.first_violation_vehicle = a.index;
    }
    r_.events.push_back(std::move(rec));
    return false;
  }
  rec.after = a.sup->state_name();
  if (a.sup->plant_state_name() != mode_before) ++r_.mode_switches[a.index];
  if (a.index == 0) {
    r_.leader_string.push_back(rec.event);
    r_.leader_string_times.push_back(t);
  }
  r_.events.push_back(std::move(rec));
  return true;
}

// A command: queued until acknowledged (resent by exchange()), and sent now.
// The shadow follows what was commanded, not what arrived: the resends make
// the two agree.
void Executive::send(Auv& from, Downstream& to, mission::MessageShadow::Event event, double t) {
  const std::uint32_t seq = to.out.push(event);
  if (seq == 0) {
    r_.events.push_back({t, from.index, "-", from.sup->state_name(), from.sup->state_name(), {},
                         fmt::format("outbox to {} full: {} not sent", r_.names[to.follower],
                                     mission::MessageShadow::kNames[event])});
    return;
  }
  to.shadow.apply(event);
  transmit(from, to.follower, mission::MessageKind::Command, event, seq, t, "send");
  to.out.transmitted(t);
}

// One message on the link, logged (events.csv) with what became of it.
void Executive::transmit(const Auv& from, int to, mission::MessageKind kind, int event, std::uint32_t seq, double t,
                         const char* what) {
  const Auv& b = auv_[to];
  const bool down = outage(from.index, t) || outage(b.index, t);  // the modem of one side is down: lost
  const bool sent = !down && link_.send(t, from.index, b.index, event, std::hypot(b.x.x - from.x.x, b.x.y - from.x.y),
                                        kind, seq);
  std::string label;
  switch (kind) {
    case mission::MessageKind::Command:
      label = fmt::format("{} {}#{}", what, mission::MessageShadow::kNames[event], seq);
      break;
    case mission::MessageKind::CommandAck: label = fmt::format("ack #{}", seq); break;
    case mission::MessageKind::Status: label = fmt::format("{} status #{} ({})", what, seq, event); break;
    case mission::MessageKind::StatusAck: label = fmt::format("ack status #{}", seq); break;
  }
  r_.events.push_back({t, from.index, label, from.sup->state_name(), from.sup->state_name(), {},
                       fmt::format("to {}{}", r_.names[to], down ? "; lost (modem down)" : sent ? "" : "; lost on the link")});
}

// Receives everything due for `a`, acknowledges it, and resends what is
// owed: its unacknowledged commands to each follower, its status report.
void Executive::exchange(Auv& a, double t) {
  using mission::MessageKind;
  while (auto msg = link_.receive(t, a.index)) {
    switch (msg->kind) {
      case MessageKind::Command: take_command(a, *msg, t); break;
      case MessageKind::CommandAck:
        for (Downstream& d : a.downstream) {
          if (d.follower == msg->from) d.out.acknowledge(msg->seq);
        }
        break;
      case MessageKind::Status:
        a.heard[msg->from].receive(msg->event, msg->seq);
        transmit(a, msg->from, MessageKind::StatusAck, 0, msg->seq, t, "ack");
        break;
      case MessageKind::StatusAck:
        a.status.acknowledge(msg->from == a.leader ? 0 : 1, msg->seq);
        break;
    }
  }
  const double period = s_.link.resend_period;
  for (Downstream& d : a.downstream) {
    if (!d.out.due(t, period)) continue;
    for (int i = 0; i < d.out.size(); ++i) {
      transmit(a, d.follower, MessageKind::Command, d.out[i].event, d.out[i].seq, t, "resend");
    }
    d.out.transmitted(t);
  }
  if (a.index == 0) return;
  // A changed status goes out at once; an unacknowledged one every period.
  const bool changed = a.status.update(status_payload(a));
  if (changed || a.status.due(t, period)) {
    bool any = false;
    for (int k = 0; k < mission::StatusOutbox::kRecipients; ++k) {
      const int to = k == 0 ? a.leader : 0;
      if ((k == 1 && a.leader == 0) || !a.status.owed(k)) continue;
      transmit(a, to, MessageKind::Status, a.status.payload(), a.status.seq(), t, changed ? "send" : "resend");
      any = true;
    }
    if (any) a.status.transmitted(t);
  }
}

// A command from its leader: taken once, in order, and acknowledged.
void Executive::take_command(Auv& a, const mission::Message& msg, double t) {
  const BoundEvents& ev = *a.ev;
  const auto take = a.inbox.receive(msg.seq);
  transmit(a, msg.from, mission::MessageKind::CommandAck, 0, a.inbox.taken(), t, "ack");
  if (take != mission::CommandInbox::Take::New) {
    r_.events.push_back({t, a.index, "-", a.sup->state_name(), a.sup->state_name(), {},
                         fmt::format("{} {}#{} from {}: {}", take == mission::CommandInbox::Take::Duplicate ? "duplicate" : "out of order",
                                     mission::MessageShadow::kNames[msg.event], msg.seq, r_.names[msg.from],
                                     take == mission::CommandInbox::Take::Duplicate ? "acknowledged, not taken again"
                                                                                    : "dropped, its predecessor comes first")});
    return;
  }
  const des::EventId e = ev.message[msg.event];
  const Mode before = a.mode();
  if (fire(a, e, t, fmt::format("message #{} from {}", msg.seq, r_.names[msg.from]))) {
    a.right_side = e == ev.MFR || e == ev.MR;
    if (e == ev.MFL || e == ev.MFR) a.formation_right = e == ev.MFR;
    if (a.mode() == Mode::KLF || a.mode() == Mode::KRF) {
      if (before != a.mode()) a.keeper->reset();
      a.keeper->set_slot(slot_for(a.mode() == Mode::KRF));
    }
  }
}

int Executive::status_payload(const Auv& f) const {
  const Mode m = f.mode();
  if (m == Mode::S || f.done) return kDone;
  if (m == Mode::KLF) return kKeepingLeft;
  if (m == Mode::KRF) return kKeepingRight;
  if (gathered(f, false)) return kReadyLeft;
  if (gathered(f, true)) return kReadyRight;
  return 0;
}

// Follower f ready for `right`'s formation (gathered for it, or keeping it),
// as `by` last heard from it.
bool Executive::ready_as_heard(const Auv& by, int f, bool right) const {
  const mission::StatusView& v = by.heard[f];
  if (!v.known()) return false;
  if (v.payload & kDone) return true;
  return (v.payload & (right ? (kKeepingRight | kReadyRight) : (kKeepingLeft | kReadyLeft))) != 0;
}

// A command to every direct follower, through what its specification
// accepts (MessageShadow): a gathering command is not repeated when it was
// the last one sent (the follower's supervisor would refuse the duplicate),
// and one comes first where the specification needs it before the command.
void Executive::send_all(Auv& from, mission::MessageShadow::Event event, double t) {
  for (Downstream& d : from.downstream) {
    // A formation command goes again (H_f accepts it in KF: a follower back
    // in G from its own detour needs it); a gathering command does not.
    const bool again = event == mission::MessageShadow::MFL || event == mission::MessageShadow::MFR;
    std::array<mission::MessageShadow::Event, 2> seq;
    const int n = d.shadow.plan(event, again, seq);
    if (n == 0 && d.shadow.last() != event) {
      r_.events.push_back({t, from.index, "-", from.sup->state_name(), from.sup->state_name(), {},
                           fmt::format("not sent to {}: its specification accepts no way to {}", r_.names[d.follower],
                                       mission::MessageShadow::kNames[event])});
    }
    for (int i = 0; i < n; ++i) send(from, d, seq[i], t);
  }
}

// The group leader tells its followers which formation to gather for: the
// one its supervisor enables next. Only what each follower's specification
// accepts is sent (MessageShadow), and nothing when that was the last command.
void Executive::tell_followers_side(Auv& a, bool right, double t) {
  using Ev = mission::MessageShadow::Event;
  for (Downstream& d : a.downstream) {
    if (!d.out.empty()) continue;  // the last command is not acknowledged yet
    const int last = d.shadow.last();
    if (last == (right ? Ev::MFR : Ev::MFL)) continue;  // already keeping that side
    std::array<Ev, 2> seq;
    const int n = d.shadow.plan(right ? Ev::MR : Ev::ML, false, seq);
    for (int i = 0; i < n; ++i) send(a, d, seq[i], t);
  }
}

// The run ends at once: the supervisor enables nothing that makes progress.
void Executive::stop_no_way(const Auv& a, double t, const std::string& what) {
  std::string enabled;
  for (des::EventId e : a.sup->enabled_controllable()) enabled += (enabled.empty() ? "" : ", ") + a.sup->events().name(e);
  finished_ = true;
  r_.outcome = fmt::format("the supervisor allows no way to {}: {} in state {} at t = {:.1f} s (phi enables: {})", what,
                           r_.names[a.index], a.sup->state_name(), t, enabled.empty() ? "nothing" : enabled);
  r_.outcome_kind = Outcome::SupervisorAllowsNoWay;
}

// A follower that leads (AUV1 of the chain) passes formation commands on by
// its own situation: its followers keep a formation on it only while it
// keeps that formation itself, and otherwise gather for the side it gathers
// for (towards their ideal poses, which move neither with its detour nor
// with its braking). Relayed as they came, the group leader's messages had
// AUV2 keep formation on an AUV1 that was on its own detour and then
// braking to gather: AUV2's distance error grew to 9 m and it closed to
// 1.6 m. The messages are the follower's shared events: each one is sent
// only where the follower's specification accepts it (MessageShadow).
void Executive::drive_followers(Auv& a, double t) {
  using Ev = mission::MessageShadow::Event;
  const Mode m = a.mode();
  if (m == Mode::S || a.done) return;
  const bool keeping = m == Mode::KLF || m == Mode::KRF;
  const bool right = keeping ? m == Mode::KRF : a.right_side;
  for (Downstream& d : a.downstream) {
    if (!d.out.empty()) continue;  // the last command is not acknowledged yet
    const mission::StatusView& heard = a.heard[d.follower];
    if (heard.payload & kDone) continue;
    Ev target = right ? Ev::MR : Ev::ML;  // gather for that side
    bool again = false;
    if (keeping) {
      if (heard.payload & (right ? kKeepingRight : kKeepingLeft)) continue;
      // Gathered for the side its leader keeps (its status says so): make
      // the formation. Again if need be: a follower whose own detour ended
      // after the formation was made is in G although MFL/MFR was its last
      // message.
      if (heard.payload & (right ? kReadyRight : kReadyLeft)) {
        target = right ? Ev::MFR : Ev::MFL;
        again = true;
      }
    }
    std::array<Ev, 2> seq;
    const int n = d.shadow.plan(target, again, seq);
    for (int i = 0; i < n; ++i) send(a, d, seq[i], t);
  }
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
        fire(a, a.ev->OD, t, fmt::format("obstacle {} within {:.0f} m of the path ahead", *o, s_.detour_clearance));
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
        fire(a, a.ev->OD, t, fmt::format("obstacle {} ahead; own detour {:.0f} m, clearance {:.1f} m", *o, a.detour->path.length(), a.detour->min_clearance));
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
    for (int nu = 0; nu < mu; ++nu) {
      for (auto& a : auv_) a.x = a.integrator->advance(a.x, a.u, h / mu);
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
    }
  }
  r_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r_.simulated_seconds = double(k) * h;
  r_.min_separation = r_.separation.value;
  r_.min_clearance = r_.clearance.value;
  r_.mission_time = r_.simulated_seconds;
  if (r_.outcome.empty()) r_.outcome = "duration reached before the area was covered";
  // The leader's event string against its specification H.
  r_.leader_string_leaves_at = first_event_outside_language(s_.leader_spec, r_.leader_string);
  r_.leader_string_in_spec = string_in_language(s_.leader_spec, r_.leader_string);
  for (const Auv& a : auv_) r_.final_states.push_back({a.sup->state_name(), a.sup->marked(), a.sup->events_to_marked()});
  return r_;
}

}  // namespace

MissionResult run_mission(const MissionSetup& setup) { return Executive(setup).run(); }

}  // namespace shoal::sim
