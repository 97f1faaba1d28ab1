#pragma once
// Small helpers for the DES tests: automata from inline YAML, paths to data.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "des/builder.h"
#include "des/formats.h"

namespace shoal::des::test {

inline Automaton yaml(const std::string& text, const std::string& name = "inline.yaml") {
  return parse_yaml(text, name);
}

// Wonham's machine i: idle -a_i-> working -b_i-> idle (done), working -l_i->
// down -m_i-> idle (repaired); a and m controllable, b and l not.
inline Automaton machine(int i) {
  const std::string n = std::to_string(i);
  return yaml("name: MACH" + n + "\nstates: [I, W, D]\ninitial: I\nmarked: [I]\nevents: {a" + n +
                  ": controllable, b" + n + ": uncontrollable, l" + n + ": uncontrollable, m" + n +
                  ": controllable}\ntransitions: [I a" + n + " W, W b" + n + " I, W l" + n + " D, D m" + n + " I]\n",
              "machine" + n + ".yaml");
}

// A copy of `a` with events renamed (names not in the map kept) and the
// events in `drop` removed with their transitions.
inline Automaton relabel(const Automaton& a, const std::map<std::string, std::string>& rename,
                  const std::set<std::string>& drop = {}) {
  AutomatonBuilder b(a.name(), "relabel(" + a.name() + ")");
  std::vector<EventId> to(a.num_events(), kNoEvent);
  for (EventId e = 0; e < a.num_events(); ++e) {
    const std::string& n = a.events().name(e);
    if (drop.count(n)) continue;
    auto it = rename.find(n);
    to[e] = b.add_event(it == rename.end() ? n : it->second, a.events().controllable(e), 0);
  }
  for (StateId s = 0; s < a.num_states(); ++s) {
    b.add_state(a.state_name(s), 0);
    if (a.marked(s)) b.set_marked(s);
  }
  b.set_initial(a.initial(), 0);
  for (const Transition& t : a.transitions()) {
    if (to[t.event] != kNoEvent) b.add_transition(t.source, to[t.event], t.target, 0);
  }
  return b.build();
}

inline std::string shared_dir() { return SHOAL_SHARED_DIR; }
inline std::string source_dir() { return SHOAL_SOURCE_DIR; }

}  // namespace shoal::des::test
