// Messages between AUVs: commands and status reports, acknowledged and resent (mission/reliable.h), sent only where the follower's specification accepts them.
#include "sim/executive.h"

#include <fmt/format.h>

namespace shoal::sim::detail {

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
  // The relay supervisors of a follower that leads follow its own events.
  for (Downstream& d : a.downstream) {
    if (!d.relay) continue;
    const mission::FireResult rf = d.relay->own(event);
    if (rf == mission::FireResult::Fired) continue;
    rec.note += fmt::format("; REFUSED by the relay supervisor for {} ({}): it commands that follower no more",
                            r_.names[d.follower], mission::to_string(rf));
    d.relay.reset();  // out of step with the vehicle: its later choices would rest on a stale state
    if (r_.violations++ == 0) {
      r_.first_violation_time = t;
      r_.first_violation_vehicle = a.index;
    }
  }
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
    if (r_.commands_dropped++ == 0) {
      r_.first_drop_time = t;
      r_.first_drop_vehicle = from.index;
    }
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

// A follower that leads (AUV1 of the chain) commands its own followers
// through the supervisor of its relay role (docs/relay-supervisor.md): it
// reads the follower's latest status report, and phi(x) of the relay
// supervisor says which command goes now (ranked formation first). Its
// rules are the ones found by measurement before they were a model: a
// follower keeps a formation on it only while it keeps that formation
// itself, and otherwise gathers for the side it gathers for (relayed as
// they came, the group leader's messages had AUV2 keep formation on an AUV1
// on its own detour, 1.6 m apart).
void Executive::drive_followers(Auv& a, double t) {
  using Report = mission::RelayRole::Report;
  for (Downstream& d : a.downstream) {
    if (!d.relay || !d.out.empty()) continue;  // the last command is not acknowledged yet
    const mission::StatusView& heard = a.heard[d.follower];
    const int p = heard.payload;
    const Report report = !heard.known()            ? Report::Neither
                          : (p & kDone)              ? Report::Done
                          : (p & kKeepingLeft)       ? Report::KeepingLeft
                          : (p & kKeepingRight)      ? Report::KeepingRight
                          : (p & kReadyLeft)         ? Report::ReadyLeft
                          : (p & kReadyRight)        ? Report::ReadyRight
                                                     : Report::Neither;
    auto c = d.relay->decide(report);
    for (int i = 0; i < 2 && c; ++i) {
      if (!d.shadow.allows(*c)) {
        r_.events.push_back({t, a.index, "-", a.sup->state_name(), a.sup->state_name(), {},
                             fmt::format("the relay supervisor enables {} to {}, which its specification's shadow "
                                         "refuses: not sent",
                                         mission::MessageShadow::kNames[*c], r_.names[d.follower])});
        if (r_.violations++ == 0) {
          r_.first_violation_time = t;
          r_.first_violation_vehicle = a.index;
        }
        break;
      }
      send(a, d, *c, t);
      d.relay->sent(*c);
      c = d.relay->next();
    }
  }
}

}  // namespace shoal::sim::detail
