#pragma once
// Is an event string in the closed language L(H) of a specification? Events
// outside H's alphabet are self-looped (they leave H where it is), as in the
// synthesis. The marked language is not asked for: a mission that ends
// mid-lane leaves the leader's H in an unmarked state (PFL / PFR).
#include <string>
#include <vector>

#include "des/automaton.h"

namespace shoal::sim {

// The index of the first event of `word` after which the string has left
// L(H); -1 if it never leaves. An H with no initial state has an empty
// language: 0 (even for the empty word).
inline int first_event_outside_language(const des::Automaton& H, const std::vector<std::string>& word) {
  des::StateId q = H.initial();
  if (q == des::kNoState) return 0;
  for (std::size_t i = 0; i < word.size(); ++i) {
    const auto id = H.events().find(word[i]);
    if (!id) continue;
    q = H.successor(q, *id);
    if (q == des::kNoState) return static_cast<int>(i);
  }
  return -1;
}

inline bool string_in_language(const des::Automaton& H, const std::vector<std::string>& word) {
  return first_event_outside_language(H, word) == -1;
}

}  // namespace shoal::sim
