#include "des/checks.h"

#include <fmt/format.h>

#include "des/graph_search.h"
#include "common/input_error.h"

namespace shoal::des {

namespace {
Witness witness(const ProductGraph& g, StateId s, EventId e = kNoEvent) {
  Witness w;
  for (EventId x : shortest_word(g, s)) w.word.push_back(g.alphabet.name(x));
  if (e != kNoEvent) w.event = g.alphabet.name(e);
  return w;
}

bool plant_marked(const ProductGraph& g, StateId s) {
  for (std::size_t c = 0; c < g.num_plants(); ++c) {
    if (!g.components[c]->marked(g.component_state(s, c))) return false;
  }
  return true;
}
}  // namespace

CheckReport check_specification(const ProductInput& in, const ExploreOptions& options) {
  validate_product_input(in, /*require_spec_in_plant=*/true);
  const ProductGraph g = explore_product(in, options);
  if (g.truncated) throw InputError("", 0, fmt::format("product exceeds the state limit of {}", options.max_states));
  CheckReport r;
  r.product_states = g.num_states();
  r.product_transitions = g.num_transitions();
  const ReverseIndex rev(g);
  const auto co = coaccessible_states(g, rev, {});
  r.k_empty = g.num_states() == 0 || !co[0];

  // States are visited in breadth-first order, so the first witness found is
  // one of the shortest.
  for (StateId s = 0; s < g.num_states(); ++s) {
    if (!co[s]) {
      if (r.nonblocking) {
        r.nonblocking = false;
        r.blocking_witness = witness(g, s);
      }
      continue;
    }
    if (r.controllable) {
      EventId escape = g.bad(s) ? g.blocked_event(s) : kNoEvent;
      if (escape == kNoEvent) {
        auto ev = g.out_events(s);
        auto tg = g.out_targets(s);
        for (std::size_t i = 0; i < ev.size(); ++i) {
          if (!g.alphabet.controllable(ev[i]) && !co[tg[i]]) {
            escape = ev[i];
            break;
          }
        }
      }
      if (escape != kNoEvent) {
        r.controllable = false;
        r.controllability_witness = witness(g, s, escape);
      }
    }
    if (r.lm_closed && !g.marked(s) && plant_marked(g, s)) {
      r.lm_closed = false;
      r.closure_witness = witness(g, s);
    }
  }
  return r;
}

}  // namespace shoal::des
