// Automaton, builder, composition, structural operations, languages, minimization.
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "des/builder.h"
#include "common/input_error.h"
#include "des/language.h"
#include "des/minimize.h"
#include "des/operations.h"
#include "des/test_util.h"

namespace shoal::des {
namespace {

using test::yaml;

TEST(Builder, SortsTransitionsByEventOrderOfDeclaration) {
  Automaton a = yaml(R"(
states: [x, y]
initial: x
events: {z: controllable, a: controllable}
transitions: [x a y, x z y]
)");
  ASSERT_EQ(a.out_events(0).size(), 2u);
  EXPECT_EQ(a.events().name(a.out_events(0)[0]), "z");  // declared first
  EXPECT_EQ(a.successor(0, *a.events().find("a")), 1u);
  EXPECT_EQ(a.successor(1, 0), kNoState);
}

TEST(Builder, RejectsNondeterminismNamingBothLines) {
  try {
    yaml("states: [x, y]\ninitial: x\nevents: {a: controllable}\ntransitions:\n  - x a y\n  - x a x\n", "nd.yaml");
    FAIL() << "accepted a nondeterministic generator";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 6);
    EXPECT_NE(std::string(e.what()).find("lines 5 and 6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nd.yaml"), std::string::npos);
  }
}

TEST(Builder, RejectsUnknownEventUndeclaredStateMissingInitial) {
  EXPECT_THROW(yaml("states: [x]\ninitial: x\nevents: {a: controllable}\ntransitions: [x b x]\n"), InputError);
  EXPECT_THROW(yaml("states: [x]\ninitial: x\nevents: {a: controllable}\ntransitions: [x a y]\n"), InputError);
  EXPECT_THROW(yaml("states: [x]\nevents: {a: controllable}\n"), InputError);
  EXPECT_THROW(yaml("states: [x]\ninitial: q\nevents: {a: controllable}\n"), InputError);
  EXPECT_THROW(yaml("states: [x, x]\ninitial: x\nevents: {a: controllable}\n"), InputError);
  EXPECT_THROW(yaml("states: [x]\ninitial: x\nevents: {a: maybe}\n"), InputError);
  EXPECT_THROW(yaml("states: [x]\ninitial: x\nevents: {a: controllable}\nbogus: 1\n"), InputError);
}

TEST(Yaml, RoundTripKeepsEverything) {
  Automaton a = test::machine(1);
  Automaton b = parse_yaml(write_yaml(a), "rt.yaml");
  EXPECT_EQ(a.transitions(), b.transitions());
  ASSERT_EQ(a.num_states(), b.num_states());
  for (StateId s = 0; s < a.num_states(); ++s) {
    EXPECT_EQ(a.state_name(s), b.state_name(s));
    EXPECT_EQ(a.marked(s), b.marked(s));
  }
  for (EventId e = 0; e < a.num_events(); ++e) {
    EXPECT_EQ(a.events().name(e), b.events().name(e));
    EXPECT_EQ(a.events().controllable(e), b.events().controllable(e));
  }
}

TEST(Yaml, AwkwardNamesRoundTrip) {
  AutomatonBuilder bld("odd name: yes", "x");
  EventId e = bld.add_event("get.1", true, 0);
  EventId f = bld.add_event("a b", false, 0);
  StateId s0 = bld.add_state("Buffer(1)[-1]", 0);
  StateId s1 = bld.add_state("true", 0);
  StateId s2 = bld.add_state("#x, [y]", 0);
  bld.set_initial(s0, 0);
  bld.set_marked(s2);
  bld.add_transition(s0, e, s1, 0);
  bld.add_transition(s1, f, s2, 0);
  Automaton a = bld.build();
  Automaton b = parse_yaml(write_yaml(a), "rt.yaml");
  EXPECT_EQ(b.name(), "odd name: yes");
  EXPECT_EQ(b.state_name(2), "#x, [y]");
  EXPECT_EQ(b.state_name(1), "true");
  EXPECT_EQ(a.transitions(), b.transitions());
}

TEST(Parallel, SharedEventsSynchronizePrivateInterleave) {
  Automaton m1 = test::machine(1);
  Automaton buf = yaml(R"(
states: [e, f]
initial: e
marked: [e]
events: {b1: uncontrollable, c: controllable}
transitions: [e b1 f, f c e]
)");
  Composition c = parallel({&m1, &buf});
  // Reachable: (I,e) a (W,e) b (I,f) l (D,e) ... count by hand: I/W/D x e/f minus unreachable.
  EXPECT_EQ(c.automaton.num_events(), 5u);
  const Automaton& p = c.automaton;
  // In (I, f) both 'a' (private to m1) and 'c' (private to buf) are possible.
  StateId i_f = kNoState;
  for (StateId s = 0; s < p.num_states(); ++s) {
    if (p.state_name(s) == "I|f") i_f = s;
  }
  ASSERT_NE(i_f, kNoState);
  EXPECT_NE(p.successor(i_f, *p.events().find("a1")), kNoState);
  EXPECT_NE(p.successor(i_f, *p.events().find("c")), kNoState);
  // In (W, f) the shared 'b1' is blocked by the full buffer.
  for (StateId s = 0; s < p.num_states(); ++s) {
    if (p.state_name(s) == "W|f") {
      EXPECT_EQ(p.successor(s, *p.events().find("b1")), kNoState);
    }
  }
  EXPECT_EQ(p.num_states(), 6u);
  // The map back names the component states.
  for (StateId s = 0; s < p.num_states(); ++s) {
    const std::string expect = m1.state_name(c.component_states[s * 2]) + "|" + buf.state_name(c.component_states[s * 2 + 1]);
    EXPECT_EQ(p.state_name(s), expect);
  }
}

// The composition by its definition, over every tuple of component states:
// an event moves every component that has it in its alphabet (all must be
// able to), and leaves the others where they are. Reachability from the
// initial tuple then gives the expected states, transitions and marking.
struct BruteForceParallel {
  std::set<std::vector<StateId>> states;
  std::set<std::tuple<std::vector<StateId>, std::string, std::vector<StateId>>> transitions;
  std::set<std::vector<StateId>> marked;
};

BruteForceParallel brute_force_parallel(const std::vector<const Automaton*>& comps) {
  std::set<std::string> names;
  for (const Automaton* a : comps) {
    for (EventId e = 0; e < a->num_events(); ++e) names.insert(a->events().name(e));
  }
  BruteForceParallel out;
  std::vector<std::vector<StateId>> todo{{}};
  for (const Automaton* a : comps) todo.back().push_back(a->initial());
  out.states.insert(todo.back());
  while (!todo.empty()) {
    const std::vector<StateId> q = todo.back();
    todo.pop_back();
    bool m = true;
    for (std::size_t c = 0; c < comps.size(); ++c) m = m && comps[c]->marked(q[c]);
    if (m) out.marked.insert(q);
    for (const std::string& name : names) {
      std::vector<StateId> next = q;
      bool ok = true;
      for (std::size_t c = 0; c < comps.size() && ok; ++c) {
        const auto e = comps[c]->events().find(name);
        if (!e) continue;
        // Every transition of the component, searched: no successor() call.
        bool found = false;
        for (const Transition& t : comps[c]->transitions()) {
          if (t.source == q[c] && t.event == *e) next[c] = t.target, found = true;
        }
        ok = found;
      }
      if (!ok) continue;
      out.transitions.insert({q, name, next});
      if (out.states.insert(next).second) todo.push_back(next);
    }
  }
  return out;
}

TEST(Parallel, MatchesBruteForceOnMachinesAndBuffers) {
  Automaton m1 = test::machine(1);
  Automaton m2 = test::machine(2);
  // A one-slot buffer between them: m1 puts (b1), m2 takes (a2).
  Automaton buf = yaml(R"(
states: [E, F]
initial: E
marked: [E]
events: {b1: uncontrollable, a2: controllable}
transitions: [E b1 F, F a2 E]
)");
  const std::vector<std::vector<const Automaton*>> cases = {{&m1, &m2}, {&m1, &buf}, {&m1, &m2, &buf}};
  for (const auto& comps : cases) {
    SCOPED_TRACE(comps.size() == 2 && comps[1] == &m2 ? "m1 || m2" : comps.size() == 2 ? "m1 || buffer" : "m1 || m2 || buffer");
    const Composition c = parallel(comps);
    const BruteForceParallel want = brute_force_parallel(comps);
    const std::size_t k = comps.size();
    const Automaton& p = c.automaton;
    auto tuple = [&](StateId s) {
      return std::vector<StateId>(c.component_states.begin() + std::ptrdiff_t(s * k),
                                  c.component_states.begin() + std::ptrdiff_t((s + 1) * k));
    };
    BruteForceParallel got;
    for (StateId s = 0; s < p.num_states(); ++s) {
      got.states.insert(tuple(s));
      if (p.marked(s)) got.marked.insert(tuple(s));
    }
    for (const Transition& t : p.transitions()) got.transitions.insert({tuple(t.source), p.events().name(t.event), tuple(t.target)});
    EXPECT_EQ(got.states.size(), p.num_states());  // no tuple twice
    EXPECT_EQ(got.states, want.states);
    EXPECT_EQ(got.transitions, want.transitions);
    EXPECT_EQ(got.marked, want.marked);
    std::vector<StateId> initial;
    for (const Automaton* a : comps) initial.push_back(a->initial());
    EXPECT_EQ(tuple(p.initial()), initial);
  }
  // Wonham's small factory plant: the full 3 x 3 grid, 24 transitions.
  EXPECT_EQ(parallel({&m1, &m2}).automaton.num_states(), 9u);
  EXPECT_EQ(parallel({&m1, &m2}).automaton.num_transitions(), 24u);
}

TEST(Product, StrictProductBlocksPrivateEvents) {
  Automaton a = yaml("states: [p, q]\ninitial: p\nmarked: [q]\nevents: {x: controllable, y: controllable}\ntransitions: [p x q, q y p]\n");
  Automaton b = yaml("states: [r]\ninitial: r\nmarked: [r]\nevents: {x: controllable}\ntransitions: [r x r]\n");
  Composition strict = product({&a, &b});
  EXPECT_EQ(strict.automaton.num_states(), 2u);
  EXPECT_EQ(strict.automaton.num_transitions(), 1u);  // y is not common: blocked
  Composition par = parallel({&a, &b});
  EXPECT_EQ(par.automaton.num_transitions(), 2u);
}

TEST(Structure, TrimAccessibleCoaccessible) {
  Automaton a = yaml(R"(
states: [s0, s1, dead, lonely]
initial: s0
marked: [s0]
events: {a: controllable, b: controllable}
transitions: [s0 a s1, s1 b s0, s1 a dead, lonely a s0]
)");
  EXPECT_FALSE(is_trim(a));
  EXPECT_EQ(accessible(a).num_states(), 3u);
  EXPECT_EQ(coaccessible(a).num_states(), 3u);
  Automaton t = trim(a);
  EXPECT_EQ(t.num_states(), 2u);
  EXPECT_TRUE(is_trim(t));
  EXPECT_EQ(t.state_name(1), "s1");
}

TEST(Language, InclusionWithShortestWitness) {
  Automaton a = yaml("states: [0, 1, 2]\ninitial: 0\nmarked: [2]\nevents: {x: controllable, y: controllable}\ntransitions: [0 x 1, 1 y 2, 0 y 2]\n");
  Automaton b = yaml("states: [0, 1]\ninitial: 0\nmarked: [1]\nevents: {x: controllable, y: controllable}\ntransitions: [0 y 1]\n");
  auto r = closed_language_included(a, b);
  EXPECT_FALSE(r.included);
  EXPECT_EQ(*r.witness, std::vector<std::string>{"x"});
  EXPECT_TRUE(closed_language_included(b, a).included);
  auto m = marked_language_included(a, b);
  EXPECT_FALSE(m.included);
  EXPECT_EQ(*m.witness, (std::vector<std::string>{"x", "y"}));
  EXPECT_TRUE(marked_language_included(b, a).included);
  auto eq = language_equivalence(a, a);
  EXPECT_TRUE(eq.closed_equal && eq.marked_equal);
}

TEST(Language, MarkedInclusionSeesPastDivergence) {
  // A: x y (marked). B knows only y: A's marked word diverges at x.
  Automaton a = yaml("states: [0, 1, 2]\ninitial: 0\nmarked: [2]\nevents: {x: controllable, y: controllable}\ntransitions: [0 x 1, 1 y 2]\n");
  Automaton b = yaml("states: [0]\ninitial: 0\nmarked: [0]\nevents: {y: controllable}\ntransitions: [0 y 0]\n");
  auto m = marked_language_included(a, b);
  EXPECT_FALSE(m.included);
  EXPECT_EQ(*m.witness, (std::vector<std::string>{"x", "y"}));
}

TEST(Minimize, MergesEquivalentStatesAndKeepsLanguages) {
  // A 6-state counter mod 2 written out three times: minimal has 2 states.
  Automaton a = yaml(R"(
states: [a0, a1, b0, b1, c0, c1]
initial: a0
marked: [a0, b0, c0]
events: {t: controllable}
transitions: [a0 t a1, a1 t b0, b0 t b1, b1 t c0, c0 t c1, c1 t a0]
)");
  Automaton m = minimize(a);
  EXPECT_EQ(m.num_states(), 2u);
  auto eq = language_equivalence(a, m);
  EXPECT_TRUE(eq.closed_equal);
  EXPECT_TRUE(eq.marked_equal);
}

TEST(Minimize, DefinedEventsDistinguishStates) {
  // Same marking, but only one of them can do 'u': L differs, so no merge.
  Automaton a = yaml("states: [p, q, r]\ninitial: p\nmarked: [p, q, r]\nevents: {t: controllable, u: controllable}\ntransitions: [p t q, q t r, q u q]\n");
  EXPECT_EQ(minimize(a).num_states(), 3u);
}

}  // namespace
}  // namespace shoal::des

namespace shoal::des {
namespace {

TEST(Yaml, NonAsciiNamesAndEmptyAlphabetRoundTrip) {
  // Found by fuzz_supremica: a name with C1 control characters (legal UTF-8,
  // not legal raw YAML), and a generator without events.
  AutomatonBuilder b("g\xc2\x85\xc3\xbf", "x");
  const EventId e = b.add_event("\xf0\x9f\x90\x9f fish", true, 0);
  const StateId s0 = b.add_state("goal\xc3\xbf\xc2\x80?", 0);
  const StateId s1 = b.add_state("\xe2\x80\xa8line sep", 0);
  b.set_initial(s0, 0);
  b.add_transition(s0, e, s1, 0);
  const Automaton a = b.build();
  const Automaton c = parse_yaml(write_yaml(a), "rt.yaml");
  EXPECT_EQ(c.name(), a.name());
  EXPECT_EQ(c.state_name(0), a.state_name(0));
  EXPECT_EQ(c.state_name(1), a.state_name(1));
  EXPECT_EQ(c.events().name(0), a.events().name(0));
  EXPECT_EQ(c.transitions(), a.transitions());
  const Automaton empty = parse_yaml("name: TU\nstates: []\nmarked: []\nevents: {}\n", "e.yaml");
  EXPECT_TRUE(parse_yaml(write_yaml(empty), "rt.yaml").empty());
}

TEST(Builder, RefusesNamesThatAreNotPrintableUtf8) {
  AutomatonBuilder b("x", "bad.gen");
  EXPECT_THROW(b.add_state("a\xff", 3), InputError);
  EXPECT_THROW(b.add_state("tab\there", 3), InputError);
  EXPECT_THROW(b.add_event("\xc3", true, 3), InputError);
}

}  // namespace
}  // namespace shoal::des
