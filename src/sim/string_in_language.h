#pragma once
// Is an event string in the closed language L(H) of a specification? Events
// outside H's alphabet are self-looped (they leave H where it is), as in the
// synthesis. The marked language is not asked for: a mission that ends
// mid-lane leaves the leader's H in an unmarked state (PFL / PFR).
#include <string>
#include <vector>

#include "des/automaton.h"

namespace shoal::sim {

inline bool string_in_language(const des::Automaton& H, const std::vector<std::string>& word) {
  des::StateId q = H.initial();
  for (const std::string& e : word) {
    if (q == des::kNoState) break;
    const auto id = H.events().find(e);
    if (!id) continue;
    q = H.successor(q, *id);
  }
  return q != des::kNoState;
}

}  // namespace shoal::sim
