#pragma once
// The relay role of an AUV that is both a follower and a leader (AUV1 of the
// chain AUV0 -> AUV1 -> AUV2): what it commands its own follower is decided
// by a supervisor of that role (docs/relay-supervisor.md), synthesized from
//   plant  models/des/follower_plant.yaml || models/des/relay_plant.yaml
//   spec   models/des/relay_spec.yaml
// and run beside the vehicle's follower supervisor. This class holds one such
// supervisor, for the link to one follower, and does the bookkeeping around
// it:
//  * own(e): every event fired on the vehicle's follower supervisor, by that
//    supervisor's id. The relay supervisor follows all of them. It never
//    refuses one: tests/des/test_relay_spec.cpp checks this.
//  * decide(report): reads the follower's latest status report (a reading
//    event), then returns the command to send now, or none (next()).
//  * sent(c): the command was sent (queued on the link). It fires the
//    command event. After it, next() gives a second command when one is
//    due in the same period (dMR before dMFR from G1, dML before dMFL
//    from G2), and none after that.
// Ranking, where phi enables several commands: MFL, MFR, ML, MR, i.e. a
// formation command before a gathering one. The relay specification enables
// both only where the relay keeps a formation and its follower reads
// gathered for it (KLF_ready / KRF_ready), and the follower's specification
// accepts both (G_link in KF). There the rules call for the formation
// command. The gathering command is enabled there only because the
// specification cannot see G_link: it is the step a follower in G2 (G1)
// needs before MFL (MFR). Two formation commands, or two gathering commands,
// are never enabled together.
// Every id is bound once, in the constructor. A missing event is an
// InputError naming it and the relay model file. Afterwards no call looks a
// string up or allocates.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "des/automaton.h"
#include "mission/message_shadow.h"
#include "mission/supervisor.h"

namespace shoal::mission {

class RelayRole {
 public:
  // The commands are the link's messages, in MessageShadow's numbering.
  using Command = MessageShadow::Event;  // MFL, MFR, ML or MR
  static constexpr std::array<Command, 4> kRanking{MessageShadow::MFL, MessageShadow::MFR, MessageShadow::ML,
                                                   MessageShadow::MR};
  static constexpr std::array<const char*, 4> kCommandEvents{"dMFL", "dMFR", "dML", "dMR"};

  // The follower's status report, one value per report (the executive's
  // status payload). Neither: gathering but not at its slot, on a detour,
  // waiting, or not heard from yet. Done: out of the mission, for good.
  enum class Report : std::uint8_t { KeepingLeft, KeepingRight, ReadyLeft, ReadyRight, Neither, Done };
  static constexpr std::array<const char*, 6> kReadingEvents{"fKeepL", "fKeepR", "fReadyL",
                                                             "fReadyR", "fBusy",  "fDone"};

  // `relay`: a supervisor synthesized from the relay models. `own`: the
  // alphabet of the vehicle's follower supervisor (own() takes its ids);
  // each of its events must be an event of `relay`. `relay_plant`: the
  // relay link's model (models/des/relay_plant.yaml), named in errors.
  RelayRole(Supervisor relay, const des::Alphabet& own, const des::Automaton& relay_plant);

  // An event that fired on the vehicle's follower supervisor (its id there).
  // Fired on the relay supervisor. Any other result means the models
  // disagree (Unknown: not an event of the follower supervisor).
  FireResult own(des::EventId follower_event);
  // The follower's latest status, read now (a reading event).
  void read(Report latest);
  // The command phi enables now, ranked (kRanking), or none.
  std::optional<Command> next() const;
  // read(latest), then next(): once per period, before anything is sent.
  std::optional<Command> decide(Report latest) {
    read(latest);
    return next();
  }
  // The command was sent: fires its event (Fired if it was enabled).
  FireResult sent(Command c) { return relay_.fire(command_[c]); }
  // Whether phi enables the command now.
  bool allowed(Command c) const { return relay_.enabled(command_[c]); }

  const Supervisor& supervisor() const { return relay_; }

 private:
  Supervisor relay_;
  std::array<des::EventId, 4> command_{};
  std::array<des::EventId, 6> reading_{};
  std::vector<des::EventId> own_;  // follower supervisor's id -> relay supervisor's id
};

}  // namespace shoal::mission
