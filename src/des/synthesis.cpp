#include "des/synthesis.h"

#include <chrono>

#include <fmt/format.h>

#include "des/graph_search.h"
#include "common/input_error.h"

namespace shoal::des {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
constexpr std::size_t kMaxExamples = 5;
}  // namespace

SynthesisResult synthesize(const ProductInput& in, const ExploreOptions& options) {
  validate_product_input(in, /*require_spec_in_plant=*/true);
  SynthesisResult r;
  auto t0 = std::chrono::steady_clock::now();
  r.graph = explore_product(in, options);
  const ProductGraph& g = r.graph;
  if (g.truncated) {
    throw InputError("", 0, fmt::format("product exceeds the state limit of {}", options.max_states));
  }
  r.stats.explore_seconds = seconds_since(t0);
  const std::size_t n = g.num_states();
  r.stats.product_states = n;
  r.stats.product_transitions = g.num_transitions();
  r.stats.bad_states = g.bad_states.size();

  t0 = std::chrono::steady_clock::now();
  ReverseIndex rev(g);
  r.stats.graph_bytes = g.memory_bytes() + rev.memory_bytes();
  std::vector<std::uint8_t> removed(n, 0);
  std::vector<StateId> work;
  for (auto [s, e] : g.bad_states) {
    removed[s] = 1;
    work.push_back(s);
    if (r.examples.size() < kMaxExamples) r.examples.push_back({s, e});
  }
  r.stats.removed_uncontrollable = work.size();
  for (;;) {
    while (!work.empty()) {
      const StateId s = work.back();
      work.pop_back();
      for (const StateId* p = rev.begin(s); p != rev.end(s); ++p) {
        if (!(*p & ReverseIndex::kUncontrollableBit)) continue;
        const StateId q = *p & ~ReverseIndex::kUncontrollableBit;
        if (removed[q]) continue;
        removed[q] = 1;
        ++r.stats.removed_uncontrollable;
        work.push_back(q);
      }
    }
    ++r.stats.iterations;
    const auto co = coaccessible_states(g, rev, removed);
    for (StateId s = 0; s < n; ++s) {
      if (!removed[s] && !co[s]) {
        removed[s] = 1;
        ++r.stats.removed_blocking;
        work.push_back(s);
        if (r.examples.size() < kMaxExamples) r.examples.push_back({s, kNoEvent});
      }
    }
    if (work.empty()) break;
  }

  // Breadth-first renumbering of what is left and reachable.
  r.supervisor_of.assign(n, kNoState);
  if (n > 0 && !removed[0]) {
    r.supervisor_of[0] = 0;
    r.product_of.push_back(0);
    for (std::size_t i = 0; i < r.product_of.size(); ++i) {
      const StateId s = r.product_of[i];
      for (std::uint64_t k = g.begin[s]; k < g.begin[s + 1]; ++k) {
        const StateId t = g.targets[k];
        if (removed[t]) continue;
        ++r.stats.supervisor_transitions;
        if (r.supervisor_of[t] == kNoState) {
          r.supervisor_of[t] = static_cast<StateId>(r.product_of.size());
          r.product_of.push_back(t);
        }
      }
    }
  }
  r.stats.supervisor_states = r.product_of.size();
  std::uint64_t kept = 0;
  for (StateId s = 0; s < n; ++s) kept += !removed[s];
  r.stats.unreachable = kept - r.product_of.size();
  r.stats.fixpoint_seconds = seconds_since(t0);
  return r;
}

Automaton supervisor_automaton(const SynthesisResult& r, std::string name, bool named_states) {
  const ProductGraph& g = r.graph;
  const std::size_t m = r.product_of.size();
  std::vector<std::string> names;
  if (named_states) {
    names.reserve(m);
    for (StateId s : r.product_of) names.push_back(product_state_name(g, s));
  }
  std::vector<std::uint8_t> marked(m);
  std::vector<std::uint64_t> begin(m + 1, 0);
  std::vector<EventId> events;
  std::vector<StateId> targets;
  events.reserve(r.stats.supervisor_transitions);
  targets.reserve(r.stats.supervisor_transitions);
  for (std::size_t i = 0; i < m; ++i) {
    const StateId s = r.product_of[i];
    marked[i] = g.marked(s);
    for (std::uint64_t k = g.begin[s]; k < g.begin[s + 1]; ++k) {
      const StateId t = r.supervisor_of[g.targets[k]];
      if (t == kNoState) continue;
      events.push_back(g.events[k]);
      targets.push_back(t);
    }
    begin[i + 1] = events.size();
  }
  return make_automaton(std::move(name), g.alphabet, std::move(names), std::move(marked),
                        m ? 0 : kNoState, std::move(begin), std::move(events), std::move(targets));
}

}  // namespace shoal::des
