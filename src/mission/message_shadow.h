#pragma once
// What a leader knows of the message state of one of its followers: the
// follower's specification H_f (models/des/follower_spec.yaml) run on the
// messages sent to it and on its LL/LF. With it a leader that is itself a
// follower (AUV1 of the chain) can pick the messages for its own follower
// by its own situation and still send only what the follower's supervisor
// accepts on arrival: the follower's generator takes every message in
// every state and its supervisor prunes nothing of K_f
// (docs/follower-supervisor.md), so H_f alone decides which are enabled.
// The messages are delivered in order, so the shadow is exact while no
// message is lost without an LL.
#include <array>
#include <string_view>

#include "des/automaton.h"

namespace shoal::mission {

class MessageShadow {
 public:
  explicit MessageShadow(const des::Automaton& spec) : spec_(&spec), state_(spec.initial()) {
    for (std::size_t i = 0; i < kNames.size(); ++i) {
      const auto e = spec.events().find(kNames[i]);
      ids_[i] = e ? *e : des::kNoEvent;
    }
  }

  // Messages and the follower's link events, in the order of kNames.
  enum Event { MFL, MFR, ML, MR, LL, LF };
  static constexpr std::array<std::string_view, 6> kNames{"MFL", "MFR", "ML", "MR", "LL", "LF"};

  bool allows(Event e) const { return next(state_, e) != des::kNoState; }
  // A message sent (queued on the link), or the follower's LL or LF.
  void apply(Event e) {
    state_ = next(state_, e);
    // After LL messages may have been lost unseen: what was last commanded is unknown.
    last_ = e == LL ? kUnknown : e == LF ? last_ : e;
  }
  // The last message sent: it is what the follower was commanded. Before
  // the first one the follower gathers for the left formation, as after ML
  // (H_f starts in G1, the state ML leads to).
  int last() const { return last_; }

  // The shortest message sequence (at most two, the first a gathering
  // command) whose last is `target` and in which each message is allowed
  // where it is sent; empty when `target` was already the last one sent,
  // unless `again`, or when none exists. Returns its length.
  int plan(Event target, bool again, std::array<Event, 2>& out) const {
    if (last_ == target && !again) return 0;
    if (allows(target)) {
      out[0] = target;
      return 1;
    }
    // Only a gathering command leads up to another: stepping through a
    // formation command would have the follower keep a formation it has not
    // gathered for, however briefly.
    for (Event first : {ML, MR}) {
      const des::StateId q = next(state_, first);
      if (q != des::kNoState && next(q, target) != des::kNoState) {
        out[0] = first;
        out[1] = target;
        return 2;
      }
    }
    return 0;
  }

 private:
  static constexpr int kUnknown = -1;
  des::StateId next(des::StateId q, Event e) const {
    if (q == des::kNoState) return q;
    // An event outside H_f's alphabet is self-looped, as in the synthesis.
    return ids_[e] == des::kNoEvent ? q : spec_->successor(q, ids_[e]);
  }

  const des::Automaton* spec_;
  std::array<des::EventId, kNames.size()> ids_{};
  des::StateId state_;
  int last_ = ML;
};

}  // namespace shoal::mission
