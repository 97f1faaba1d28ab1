#include "des/operations.h"

#include <fmt/format.h>

#include "common/input_error.h"

namespace shoal::des {

std::vector<std::uint8_t> accessible_states(const Automaton& a) {
  std::vector<std::uint8_t> seen(a.num_states(), 0);
  if (a.empty()) return seen;
  std::vector<StateId> stack{a.initial()};
  seen[a.initial()] = 1;
  while (!stack.empty()) {
    const StateId s = stack.back();
    stack.pop_back();
    for (StateId t : a.out_targets(s)) {
      if (!seen[t]) {
        seen[t] = 1;
        stack.push_back(t);
      }
    }
  }
  return seen;
}

std::vector<std::uint8_t> coaccessible_states(const Automaton& a) {
  const std::size_t n = a.num_states();
  std::vector<std::uint64_t> begin(n + 1, 0);
  for (StateId s = 0; s < n; ++s) {
    for (StateId t : a.out_targets(s)) ++begin[t + 1];
  }
  for (std::size_t s = 0; s < n; ++s) begin[s + 1] += begin[s];
  std::vector<StateId> preds(a.num_transitions());
  std::vector<std::uint64_t> fill(begin.begin(), begin.end() - 1);
  for (StateId s = 0; s < n; ++s) {
    for (StateId t : a.out_targets(s)) preds[fill[t]++] = s;
  }
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<StateId> stack;
  for (StateId s = 0; s < n; ++s) {
    if (a.marked(s)) {
      seen[s] = 1;
      stack.push_back(s);
    }
  }
  while (!stack.empty()) {
    const StateId s = stack.back();
    stack.pop_back();
    for (std::uint64_t i = begin[s]; i < begin[s + 1]; ++i) {
      if (!seen[preds[i]]) {
        seen[preds[i]] = 1;
        stack.push_back(preds[i]);
      }
    }
  }
  return seen;
}

Automaton restrict_states(const Automaton& a, const std::vector<std::uint8_t>& keep) {
  const std::size_t n = a.num_states();
  std::vector<StateId> id(n, kNoState);
  std::vector<std::string> names;
  std::vector<std::uint8_t> marked;
  StateId next = 0;
  for (StateId s = 0; s < n; ++s) {
    if (!keep[s]) continue;
    id[s] = next++;
    names.push_back(a.state_name(s));  // unnamed states keep their old number as a name
    marked.push_back(a.marked(s));
  }
  std::vector<std::uint64_t> begin{0};
  std::vector<EventId> events;
  std::vector<StateId> targets;
  for (StateId s = 0; s < n; ++s) {
    if (!keep[s]) continue;
    auto ev = a.out_events(s);
    auto tg = a.out_targets(s);
    for (std::size_t i = 0; i < ev.size(); ++i) {
      if (id[tg[i]] == kNoState) continue;
      events.push_back(ev[i]);
      targets.push_back(id[tg[i]]);
    }
    begin.push_back(events.size());
  }
  const StateId init = a.empty() ? kNoState : id[a.initial()];
  Automaton out = make_automaton(a.name(), a.events(), std::move(names), std::move(marked), init,
                                 std::move(begin), std::move(events), std::move(targets));
  out.set_source(a.source());
  return out;
}

Automaton accessible(const Automaton& a) { return restrict_states(a, accessible_states(a)); }
Automaton coaccessible(const Automaton& a) { return restrict_states(a, coaccessible_states(a)); }

Automaton trim(const Automaton& a) {
  auto acc = accessible_states(a);
  auto co = coaccessible_states(a);
  for (std::size_t s = 0; s < acc.size(); ++s) acc[s] = acc[s] && co[s];
  return restrict_states(a, acc);
}

bool is_trim(const Automaton& a) {
  auto acc = accessible_states(a);
  auto co = coaccessible_states(a);
  for (std::size_t s = 0; s < acc.size(); ++s) {
    if (!acc[s] || !co[s]) return false;
  }
  return true;
}

Composition composition_from_graph(const ProductGraph& g, std::string name) {
  Composition c;
  c.num_components = g.num_components();
  const std::size_t n = g.num_states();
  std::vector<std::string> names;
  names.reserve(n);
  c.component_states.resize(n * c.num_components);
  std::vector<std::uint8_t> marked(n);
  for (StateId s = 0; s < n; ++s) {
    names.push_back(product_state_name(g, s));
    marked[s] = g.marked(s);
    for (std::size_t k = 0; k < c.num_components; ++k) {
      c.component_states[std::size_t(s) * c.num_components + k] = g.component_state(s, k);
    }
  }
  c.automaton = make_automaton(std::move(name), g.alphabet, std::move(names), std::move(marked),
                               n ? 0 : kNoState, g.begin, g.events, g.targets);
  return c;
}

namespace {
std::string joined_name(const std::vector<const Automaton*>& components, const char* op) {
  std::string name;
  for (const Automaton* a : components) name += (name.empty() ? "" : op) + a->name();
  return name;
}
}  // namespace

Composition parallel(const std::vector<const Automaton*>& components, const ExploreOptions& options) {
  ProductInput in{components, {}};
  validate_product_input(in, false);
  ProductGraph g = explore_product(in, options);
  if (g.truncated) throw InputError("", 0, fmt::format("composition exceeds the state limit of {}", options.max_states));
  return composition_from_graph(g, joined_name(components, "||"));
}

Composition product(const std::vector<const Automaton*>& components, const ExploreOptions& options) {
  ProductInput in{components, {}};
  validate_product_input(in, false);
  ExploreOptions strict = options;
  strict.shared_events_only = true;
  ProductGraph g = explore_product(in, strict);
  if (g.truncated) throw InputError("", 0, fmt::format("product exceeds the state limit of {}", options.max_states));
  return composition_from_graph(g, joined_name(components, "x"));
}

}  // namespace shoal::des
