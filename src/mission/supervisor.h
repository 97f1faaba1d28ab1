#pragma once
// A DES supervisor running on one AUV: its current state, the control map
// phi(x) of that state, and the only way to move it (fire). Built once at
// start-up from a synthesis result; afterwards every query is a look-up in
// flat arrays, with no allocation, so it can sit in the simulation loop.
#include <cstdint>
#include <string>
#include <vector>

#include "des/automaton.h"
#include "des/synthesis.h"

namespace shoal::mission {

enum class FireResult : std::uint8_t {
  Fired,        // the event occurred; the supervisor moved
  Disabled,     // controllable, possible in the plant, but phi(x) disables it
  NotPossible,  // the plant cannot do it in its current state
  Unknown,      // not an event of this supervisor
};

class Supervisor {
 public:
  // The supervisor of `r` (nonempty); `name` is for logs.
  Supervisor(const des::SynthesisResult& r, std::string name);

  const std::string& name() const { return name_; }
  const des::Alphabet& events() const { return events_; }
  des::StateId state() const { return state_; }
  const std::string& state_name() const { return state_names_[state_]; }
  const std::string& plant_state_name() const { return plant_names_[state_]; }
  const std::string& state_name(des::StateId x) const { return state_names_[x]; }
  const std::string& plant_state_name(des::StateId x) const { return plant_names_[x]; }
  std::size_t num_states() const { return state_names_.size(); }

  // In the current state: possible in the plant, and (if controllable) enabled by phi.
  bool enabled(des::EventId e) const { return target(e) != des::kNoState; }
  bool possible_in_plant(des::EventId e) const { return plant_possible_[index(e)] != 0; }
  // The controllable events phi(x) enables, in alphabet order.
  std::vector<des::EventId> enabled_controllable() const;
  FireResult fire(des::EventId e);
  FireResult fire(const std::string& event);
  void reset() { state_ = 0; }

  // Liveness: whether a state is marked (a task of the mission completed),
  // and the fewest events from it to a marked state (kUnreachable if none;
  // the supervisor is nonblocking, so every reachable state has one).
  static constexpr int kUnreachable = -1;
  bool marked(des::StateId x) const { return marked_[x] != 0; }
  bool marked() const { return marked(state_); }
  int events_to_marked(des::StateId x) const { return to_marked_[x]; }
  int events_to_marked() const { return events_to_marked(state_); }

 private:
  std::size_t index(des::EventId e) const { return std::size_t(state_) * events_.size() + e; }
  des::StateId target(des::EventId e) const { return next_[index(e)]; }

  std::string name_;
  des::Alphabet events_;
  std::vector<std::string> state_names_, plant_names_;
  std::vector<des::StateId> next_;            // states x events: successor or kNoState
  std::vector<std::uint8_t> plant_possible_;  // states x events
  std::vector<std::uint8_t> marked_;          // per state
  std::vector<int> to_marked_;                // per state: shortest distance to a marked state
  des::StateId state_ = 0;
};

const char* to_string(FireResult r);

}  // namespace shoal::mission
