#include "des/graph_search.h"

#include <algorithm>

#include "common/input_error.h"

namespace shoal::des {

ReverseIndex::ReverseIndex(const ProductGraph& g) {
  const std::size_t n = g.num_states();
  if (n >= kUncontrollableBit) throw InputError("", 0, "product has more than 2^31 states");
  begin_.assign(n + 1, 0);
  for (StateId t : g.targets) ++begin_[t + 1];
  for (std::size_t s = 0; s < n; ++s) begin_[s + 1] += begin_[s];
  sources_.resize(g.targets.size());
  std::vector<std::uint64_t> fill(begin_.begin(), begin_.end() - 1);
  std::vector<std::uint8_t> uncontrollable(g.alphabet.size());
  for (EventId e = 0; e < g.alphabet.size(); ++e) uncontrollable[e] = !g.alphabet.controllable(e);
  for (StateId s = 0; s < n; ++s) {
    for (std::uint64_t i = g.begin[s]; i < g.begin[s + 1]; ++i) {
      sources_[fill[g.targets[i]]++] = s | (uncontrollable[g.events[i]] ? kUncontrollableBit : 0);
    }
  }
}

std::vector<std::uint8_t> coaccessible_states(const ProductGraph& g, const ReverseIndex& rev,
                                              const std::vector<std::uint8_t>& removed) {
  const std::size_t n = g.num_states();
  std::vector<std::uint8_t> co(n, 0);
  std::vector<StateId> stack;
  auto alive = [&](StateId s) { return removed.empty() || !removed[s]; };
  for (StateId s = 0; s < n; ++s) {
    if (g.marked(s) && alive(s)) {
      co[s] = 1;
      stack.push_back(s);
    }
  }
  while (!stack.empty()) {
    const StateId s = stack.back();
    stack.pop_back();
    for (const StateId* p = rev.begin(s); p != rev.end(s); ++p) {
      const StateId q = *p & ~ReverseIndex::kUncontrollableBit;
      if (!co[q] && alive(q)) {
        co[q] = 1;
        stack.push_back(q);
      }
    }
  }
  return co;
}

std::vector<EventId> shortest_word(const ProductGraph& g, StateId target) {
  // Ids are breadth-first discovery order: the parent of t is the smallest
  // state with a transition to t, so one scan in id order recovers the tree.
  std::vector<StateId> parent(target + 1, kNoState);
  std::vector<EventId> via(target + 1, kNoEvent);
  for (StateId s = 0; s < target && s < g.num_states(); ++s) {
    for (std::uint64_t i = g.begin[s]; i < g.begin[s + 1]; ++i) {
      const StateId t = g.targets[i];
      if (t <= target && t != 0 && parent[t] == kNoState) {
        parent[t] = s;
        via[t] = g.events[i];
      }
    }
  }
  std::vector<EventId> word;
  for (StateId s = target; s != 0; s = parent[s]) word.push_back(via[s]);
  std::reverse(word.begin(), word.end());
  return word;
}

}  // namespace shoal::des
