#include "des/phi.h"

#include <algorithm>

#include <fmt/format.h>

#include "common/input_error.h"

namespace shoal::des {

namespace {

std::vector<EventId> resolve_columns(const ProductGraph& g, const std::vector<std::string>& columns) {
  std::vector<EventId> out;
  if (columns.empty()) {
    std::vector<std::uint8_t> in_plant(g.alphabet.size(), 0);
    for (std::size_t c = 0; c < g.num_plants(); ++c) {
      for (EventId e : g.to_global[c]) in_plant[e] = 1;
    }
    for (EventId e = 0; e < g.alphabet.size(); ++e) {
      if (g.alphabet.controllable(e) && in_plant[e]) out.push_back(e);
    }
    return out;
  }
  for (const std::string& name : columns) {
    auto e = g.alphabet.find(name);
    if (!e) throw InputError("", 0, fmt::format("--events: '{}' is not an event of the plant", name));
    if (!g.alphabet.controllable(*e)) {
      throw InputError("", 0, fmt::format("--events: '{}' is uncontrollable; phi only covers controllable events", name));
    }
    out.push_back(*e);
  }
  return out;
}

// `keep(t)` says whether the product target t is a state of the supervisor.
template <class Keep>
void add_row(PhiTable& t, const ProductGraph& g, StateId s, const std::vector<EventId>& cols, Keep keep) {
  const auto possible = plant_enabled_events(g, s);
  auto ev = g.out_events(s);
  auto tg = g.out_targets(s);
  for (EventId e : cols) {
    Control c = Control::NotPossible;
    if (std::binary_search(possible.begin(), possible.end(), e)) {
      c = Control::Disabled;
      for (std::size_t i = 0; i < ev.size(); ++i) {
        if (ev[i] == e && keep(tg[i])) c = Control::Enabled;
      }
    }
    t.cells.push_back(c);
  }
  t.plant_states.push_back(product_state_name(g, s, g.num_plants()));
}

}  // namespace

char control_symbol(Control c) {
  switch (c) {
    case Control::Enabled: return '1';
    case Control::Disabled: return '0';
    case Control::NotPossible: return '-';
  }
  return '?';
}

PhiTable phi_from_synthesis(const SynthesisResult& r, const std::vector<std::string>& columns) {
  const ProductGraph& g = r.graph;
  const auto cols = resolve_columns(g, columns);
  PhiTable t;
  for (EventId e : cols) t.events.push_back(g.alphabet.name(e));
  for (StateId s : r.product_of) {
    t.states.push_back(product_state_name(g, s));
    add_row(t, g, s, cols, [&](StateId x) { return r.supervisor_of[x] != kNoState; });
  }
  return t;
}

PhiTable phi_from_supervisor(const Automaton& supervisor, const std::vector<const Automaton*>& plants,
                             const std::vector<std::string>& columns) {
  ProductInput in{plants, {&supervisor}};
  validate_product_input(in, /*require_spec_in_plant=*/true);
  const ProductGraph g = explore_product(in);
  const auto cols = resolve_columns(g, columns);
  PhiTable t;
  for (EventId e : cols) t.events.push_back(g.alphabet.name(e));
  const std::size_t sup = g.num_components() - 1;
  for (StateId s = 0; s < g.num_states(); ++s) {
    t.states.push_back(supervisor.state_name(g.component_state(s, sup)));
    add_row(t, g, s, cols, [](StateId) { return true; });
  }
  return t;
}

}  // namespace shoal::des
