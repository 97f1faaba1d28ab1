#include "mission/supervisor.h"

#include <algorithm>

#include "common/input_error.h"
#include "des/product.h"

namespace shoal::mission {

Supervisor::Supervisor(const des::SynthesisResult& r, std::string name) : name_(std::move(name)) {
  if (r.empty()) throw InputError("", 0, "supervisor '" + name_ + "' is empty: the specification admits nothing");
  const des::ProductGraph& g = r.graph;
  events_ = g.alphabet;
  const std::size_t n = r.product_of.size(), E = events_.size();
  next_.assign(n * E, des::kNoState);
  plant_possible_.assign(n * E, 0);
  marked_.assign(n, 0);
  for (std::size_t x = 0; x < n; ++x) {
    const des::StateId p = r.product_of[x];
    marked_[x] = g.marked(p) ? 1 : 0;
    state_names_.push_back(des::product_state_name(g, p));
    plant_names_.push_back(des::product_state_name(g, p, g.num_plants()));
    for (des::EventId e : des::plant_enabled_events(g, p)) plant_possible_[x * E + e] = 1;
    auto ev = g.out_events(p);
    auto tg = g.out_targets(p);
    for (std::size_t i = 0; i < ev.size(); ++i) {
      const des::StateId t = r.supervisor_of[tg[i]];
      if (t != des::kNoState) next_[x * E + ev[i]] = t;
    }
  }
  // Backward breadth-first search from the marked states.
  std::vector<std::vector<des::StateId>> pred(n);
  for (std::size_t x = 0; x < n; ++x) {
    for (std::size_t e = 0; e < E; ++e) {
      const des::StateId t = next_[x * E + e];
      if (t != des::kNoState) pred[t].push_back(static_cast<des::StateId>(x));
    }
  }
  to_marked_.assign(n, kUnreachable);
  std::vector<des::StateId> queue;
  for (std::size_t x = 0; x < n; ++x) {
    if (marked_[x]) {
      to_marked_[x] = 0;
      queue.push_back(static_cast<des::StateId>(x));
    }
  }
  for (std::size_t i = 0; i < queue.size(); ++i) {
    for (des::StateId p : pred[queue[i]]) {
      if (to_marked_[p] != kUnreachable) continue;
      to_marked_[p] = to_marked_[queue[i]] + 1;
      queue.push_back(p);
    }
  }
}

std::vector<des::EventId> Supervisor::enabled_controllable() const {
  std::vector<des::EventId> out;
  for (des::EventId e = 0; e < events_.size(); ++e) {
    if (events_.controllable(e) && enabled(e)) out.push_back(e);
  }
  return out;
}

FireResult Supervisor::fire(des::EventId e) {
  if (e >= events_.size()) return FireResult::Unknown;
  const des::StateId t = target(e);
  if (t != des::kNoState) {
    state_ = t;
    return FireResult::Fired;
  }
  // Not in the supervisor: either the plant cannot do it, or phi disables it.
  // An uncontrollable event the plant can do is never disabled (controllability).
  return possible_in_plant(e) ? FireResult::Disabled : FireResult::NotPossible;
}

FireResult Supervisor::fire(const std::string& event) {
  const auto e = events_.find(event);
  return e ? fire(*e) : FireResult::Unknown;
}

const char* to_string(FireResult r) {
  switch (r) {
    case FireResult::Fired: return "fired";
    case FireResult::Disabled: return "disabled by the supervisor";
    case FireResult::NotPossible: return "not possible in the plant state";
    case FireResult::Unknown: return "not an event of this supervisor";
  }
  return "?";
}

}  // namespace shoal::mission
