// The follower's supervisor (models/des/follower_plant.yaml and
// follower_spec.yaml, docs/follower-supervisor.md): checks, size, phi, the
// default scenario's strings, forbidden strings, and the consistency of the
// shared events MFL, MFR, ML, MR with the paper's leader supervisor.
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "des/builder.h"
#include "des/checks.h"
#include "des/language.h"
#include "des/model_io.h"
#include "des/operations.h"
#include "des/phi.h"
#include "des/synthesis.h"
#include "des/test_util.h"

namespace shoal::des {
namespace {

using test::relabel;

using Word = std::vector<std::string>;

const std::set<std::string> kShared = {"MFL", "MFR", "ML", "MR"};

std::string model(const std::string& name) { return test::source_dir() + "/models/des/" + name; }

struct Models {
  Automaton plant = read_automaton(model("follower_plant.yaml"));
  Automaton spec = read_automaton(model("follower_spec.yaml"));
};

Automaton follower_supervisor() {
  Models m;
  return supervisor_automaton(synthesize({{&m.plant}, {&m.spec}}), "S_f");
}

Automaton leader_supervisor() {
  Automaton plant = read_automaton(model("leader_plant.yaml"));
  Automaton spec = read_automaton(model("leader_spec.yaml"));
  return supervisor_automaton(synthesize({{&plant}, {&spec}}), "S_l");
}

// The state reached by `w` from the initial state, or kNoState.
StateId run(const Automaton& a, const Word& w) {
  StateId s = a.initial();
  for (const auto& name : w) {
    if (s == kNoState) return kNoState;
    auto e = a.events().find(name);
    if (!e) return kNoState;
    s = a.successor(s, *e);
  }
  return s;
}
bool generates(const Automaton& a, const Word& w) { return run(a, w) != kNoState; }
bool marks(const Automaton& a, const Word& w) {
  StateId s = run(a, w);
  return s != kNoState && a.marked(s);
}
// "plant|spec" state names of a supervisor: the plant part.
std::string plant_part(const Automaton& s, StateId x) {
  const std::string n = s.state_name(x);
  return n.substr(0, n.find('|'));
}
std::string spec_part(const Automaton& s, StateId x) {
  const std::string n = s.state_name(x);
  return n.substr(n.find('|') + 1);
}


// The follower's own events carry the same names as the leader's (OD, FSD,
// BR, timeout) but are different events of a different vehicle: rename them
// before composing, so that only MFL, MFR, ML, MR synchronize.
const std::map<std::string, std::string> kFollowerPrivate = {
    {"OD", "f.OD"}, {"FSD", "f.FSD"}, {"BR", "f.BR"}, {"timeout", "f.timeout"}};

// Natural projection on `keep` (subset construction); a state is marked if
// one of its members is.
Automaton project(const Automaton& a, const std::set<std::string>& keep) {
  auto closure = [&](std::set<StateId> set) {
    std::vector<StateId> stack(set.begin(), set.end());
    while (!stack.empty()) {
      StateId s = stack.back();
      stack.pop_back();
      auto ev = a.out_events(s);
      auto tg = a.out_targets(s);
      for (std::size_t i = 0; i < ev.size(); ++i) {
        if (!keep.count(a.events().name(ev[i])) && set.insert(tg[i]).second) stack.push_back(tg[i]);
      }
    }
    return set;
  };
  std::vector<std::string> kept;
  for (EventId e = 0; e < a.num_events(); ++e) {
    if (keep.count(a.events().name(e))) kept.push_back(a.events().name(e));
  }
  std::map<std::set<StateId>, StateId> index;
  std::vector<std::set<StateId>> sets;
  std::vector<std::tuple<StateId, std::string, StateId>> edges;
  auto intern = [&](const std::set<StateId>& s) {
    auto [it, added] = index.emplace(s, static_cast<StateId>(sets.size()));
    if (added) sets.push_back(s);
    return it->second;
  };
  intern(closure({a.initial()}));
  for (StateId i = 0; i < sets.size(); ++i) {
    for (const auto& name : kept) {
      const EventId e = *a.events().find(name);
      std::set<StateId> next;
      for (StateId s : sets[i]) {
        if (StateId t = a.successor(s, e); t != kNoState) next.insert(t);
      }
      if (!next.empty()) edges.emplace_back(i, name, intern(closure(next)));
    }
  }
  AutomatonBuilder b("P(" + a.name() + ")", "project");
  for (const auto& name : kept) b.add_event(name, a.events().controllable(*a.events().find(name)), 0);
  for (StateId i = 0; i < sets.size(); ++i) {
    b.add_state("q" + std::to_string(i), 0);
    if (std::any_of(sets[i].begin(), sets[i].end(), [&](StateId s) { return a.marked(s); })) b.set_marked(i);
  }
  b.set_initial(0, 0);
  for (const auto& [s, name, t] : edges) b.add_transition(s, b.event(name, 0), t, 0);
  return b.build();
}

// Consistency (docs/follower-supervisor.md): in every state of leader ||
// follower reachable together, every shared event the leader's supervisor
// can fire is also possible in the follower's supervisor. Returns the
// offending (joint state, event) pairs with a word reaching them.
struct Violation {
  Word word;
  std::string event;
};
std::vector<Violation> shared_event_violations(const Automaton& leader, const Automaton& follower) {
  const Composition c = parallel({&leader, &follower});
  const Automaton& j = c.automaton;
  // Breadth-first words to every joint state, for the witnesses.
  std::vector<Word> word(j.num_states());
  std::vector<std::uint8_t> seen(j.num_states(), 0);
  std::vector<StateId> queue{j.initial()};
  seen[j.initial()] = 1;
  for (std::size_t k = 0; k < queue.size(); ++k) {
    StateId s = queue[k];
    auto ev = j.out_events(s);
    auto tg = j.out_targets(s);
    for (std::size_t i = 0; i < ev.size(); ++i) {
      if (!seen[tg[i]]) {
        seen[tg[i]] = 1;
        word[tg[i]] = word[s];
        word[tg[i]].push_back(j.events().name(ev[i]));
        queue.push_back(tg[i]);
      }
    }
  }
  std::vector<Violation> out;
  for (StateId s : queue) {
    const StateId xl = c.component_states[s * c.num_components + 0];
    const StateId xf = c.component_states[s * c.num_components + 1];
    for (EventId e : leader.out_events(xl)) {
      const std::string& name = leader.events().name(e);
      if (!kShared.count(name)) continue;
      auto fe = follower.events().find(name);
      if (!fe || follower.successor(xf, *fe) == kNoState) out.push_back({word[s], name});
    }
  }
  return out;
}

// --- the generator -------------------------------------------------------

TEST(FollowerPlantRevised, PapersNamesPlusBorderEventAndReceptiveToMessages) {
  Models m;
  const Automaton& g = m.plant;
  EXPECT_EQ(g.num_states(), 7u);
  EXPECT_EQ(g.num_events(), 10u);  // the paper's nine and BR
  EXPECT_EQ(g.num_transitions(), 44u);
  std::set<std::string> uncontrollable;
  for (EventId e = 0; e < g.num_events(); ++e) {
    if (!g.events().controllable(e)) uncontrollable.insert(g.events().name(e));
  }
  EXPECT_EQ(uncontrollable, (std::set<std::string>{"OD", "FSD", "BR", "LL", "LF"}));
  // A follower cannot refuse a leader's message: the four shared events are
  // possible in every state of G_f.
  for (StateId s = 0; s < g.num_states(); ++s) {
    for (const auto& name : kShared) {
      EXPECT_NE(g.successor(s, *g.events().find(name)), kNoState) << g.state_name(s) << " " << name;
    }
  }
  EXPECT_TRUE(is_trim(g));
  EXPECT_TRUE(g.marked(*g.find_state("G")));
  EXPECT_TRUE(g.marked(*g.find_state("S")));
}

// --- the specification against the generator ------------------------------

TEST(FollowerSpec, ControllableLmClosedNonblocking) {
  Models m;
  CheckReport c = check_specification({{&m.plant}, {&m.spec}});
  EXPECT_TRUE(c.controllable) << (c.controllability_witness ? c.controllability_witness->event : "");
  EXPECT_TRUE(c.lm_closed);
  EXPECT_TRUE(c.nonblocking);
  EXPECT_FALSE(c.k_empty);
  EXPECT_EQ(c.product_states, 11u);
  EXPECT_EQ(c.product_transitions, 62u);
}

TEST(FollowerSupervisor, ElevenStatesNothingPruned) {
  Models m;
  SynthesisResult r = synthesize({{&m.plant}, {&m.spec}});
  EXPECT_EQ(r.stats.product_states, 11u);
  EXPECT_EQ(r.stats.supervisor_states, 11u);
  EXPECT_EQ(r.stats.supervisor_transitions, 62u);
  EXPECT_EQ(r.stats.iterations, 1u);
  EXPECT_EQ(r.stats.bad_states, 0u);
  EXPECT_EQ(r.stats.removed_uncontrollable + r.stats.removed_blocking + r.stats.unreachable, 0u);
  Automaton s = supervisor_automaton(r, "S_f");
  EXPECT_TRUE(is_trim(s));
  // supC(K) = K: the supervisor's languages are those of G_f || H_f.
  EquivalenceResult eq = language_equivalence(s, parallel({&m.plant, &m.spec}).automaton);
  EXPECT_TRUE(eq.closed_equal);
  EXPECT_TRUE(eq.marked_equal);
}

TEST(FollowerSupervisor, PhiTable) {
  Models m;
  SynthesisResult r = synthesize({{&m.plant}, {&m.spec}});
  const PhiTable phi = phi_from_synthesis(r, {"MFL", "MFR", "ML", "MR", "timeout"});
  // Supervisor states in breadth-first order (events in G_f's order).
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"G|G1", "1 0 0 1 -"},    {"KLF|KF", "1 1 1 1 -"},  {"OFA|G1", "1 0 0 1 -"},
      {"W|LOST", "1 1 1 1 1"},  {"G|G2", "0 1 1 0 -"},    {"KRF|KF", "1 1 1 1 -"},
      {"OFA|KF", "1 1 1 1 -"},  {"G|KF", "1 1 1 1 -"},    {"OA|LOST", "1 1 1 1 -"},
      {"OFA|G2", "0 1 1 0 -"},  {"S|LOST", "1 1 1 1 -"},
  };
  ASSERT_EQ(phi.states.size(), expected.size());
  for (std::size_t row = 0; row < expected.size(); ++row) {
    std::string cells;
    for (std::size_t col = 0; col < phi.events.size(); ++col) {
      cells += (col ? " " : "") + std::string(1, control_symbol(phi.at(row, col)));
    }
    EXPECT_EQ(phi.states[row], expected[row].first) << "row " << row + 1;
    EXPECT_EQ(cells, expected[row].second) << "row " << row + 1 << " " << phi.states[row];
  }
}

// --- the default scenario (paper Sec. IV), seen by one follower -------------

TEST(FollowerSupervisor, DefaultScenarioStringsAreInItsLanguage) {
  const Automaton s = follower_supervisor();
  struct Case {
    Word word;
    const char* plant_state;  // where the follower ends
  };
  const std::vector<Case> cases = {
      // lane 1 in the left formation; own detour ends before the leader's MR
      {{"MFL", "OD", "FSD", "MR", "MFR"}, "KRF"},
      // ... the leader's MR arrives during the follower's own detour
      {{"MFL", "OD", "MR", "FSD", "MFR"}, "KRF"},
      // ... the leader's MR arrives before the follower sees the obstacle
      {{"MFL", "MR", "OD", "FSD", "MFR"}, "KRF"},
      // ... the follower never sees the obstacle
      {{"MFL", "MR", "MFR"}, "KRF"},
      // U-turn at the border: own BR (gathering), then the leader's MFL
      {{"MFL", "OD", "FSD", "MR", "MFR", "BR", "MFL"}, "KLF"},
      // the leader's MFL after its U-turn comes before the follower's own BR
      {{"MFL", "OD", "FSD", "MR", "MFR", "MFL", "BR"}, "G"},
      // the leader's MFR made while the follower still avoids: it gathers
      // after FSD until the leader's next formation command (here the U-turn)
      {{"MFL", "OD", "MR", "MFR", "FSD", "BR", "MFL"}, "KLF"},
      // second lane: bypass on the left in the left formation (MFL again)
      {{"MFL", "OD", "FSD", "MR", "MFR", "BR", "MFL", "OD", "FSD", "MFL"}, "KLF"},
      // bypass on the left in the right formation: ML, gather, MFL
      {{"MFL", "MR", "MFR", "OD", "ML", "FSD", "MFL"}, "KLF"},
      // an obstacle met by the leader while gathering at the start: MR first
      {{"MR", "MFR"}, "KRF"},
      // the leader gathering after the U-turn meets an obstacle: ML after MFL
      {{"MFL", "BR", "ML", "MFL"}, "KLF"},
      // three lanes, no obstacles
      {{"MFL", "BR", "MFR", "BR", "MFL", "BR"}, "G"},
  };
  for (const Case& c : cases) {
    const StateId x = run(s, c.word);
    ASSERT_NE(x, kNoState) << ::testing::PrintToString(c.word);
    EXPECT_EQ(plant_part(s, x), c.plant_state) << ::testing::PrintToString(c.word);
  }
  // Completed tasks end in gathering (G) or, after a lost leader, surfaced.
  EXPECT_TRUE(marks(s, {"MFL", "OD", "FSD", "MR", "MFR", "BR"}));
  EXPECT_TRUE(marks(s, {"MFL", "OD", "MR", "MFR", "FSD"}));
  EXPECT_FALSE(marks(s, {"MFL", "OD", "FSD", "MR", "MFR"}));  // keeping KRF: not a task end
}

TEST(FollowerSupervisor, LinkDropIsHandledAndResynchronizes) {
  const Automaton s = follower_supervisor();
  // Link lost while keeping formation, found again: wait, then gather.
  EXPECT_EQ(plant_part(s, run(s, {"MFL", "LL", "LF"})), "G");
  // Messages sent while the link is down are accepted (or lost: same state).
  EXPECT_EQ(run(s, {"MFL", "LL", "MR", "MFR"}), run(s, {"MFL", "LL"}));
  // After LF every message is accepted: the follower resynchronizes with the
  // first one, whatever it missed.
  for (const auto& m : kShared) EXPECT_TRUE(generates(s, {"MFL", "LL", "LF", m})) << m;
  // Leader lost during the own detour: avoid alone, then wait, found again.
  EXPECT_EQ(plant_part(s, run(s, {"MFL", "OD", "LL", "FSD", "LF"})), "G");
  EXPECT_EQ(plant_part(s, run(s, {"MFL", "OD", "LL", "LF", "FSD"})), "G");
  // Leader lost for good: surfacing after the timeout is allowed, a task end.
  EXPECT_TRUE(marks(s, {"MFL", "LL", "timeout"}));
  EXPECT_TRUE(marks(s, {"LL", "timeout", "MFL"}));
}

TEST(FollowerSupervisor, ForbiddenStrings) {
  const Automaton s = follower_supervisor();
  // No waiting or surfacing unless the leader is lost.
  EXPECT_FALSE(generates(s, {"timeout"}));
  EXPECT_FALSE(generates(s, {"MFL", "OD", "FSD", "timeout"}));
  EXPECT_FALSE(generates(s, {"MFL", "MR", "timeout"}));
  // The mission starts in the left formation: no right formation first.
  EXPECT_FALSE(generates(s, {"MFR"}));
  EXPECT_FALSE(generates(s, {"OD", "FSD", "MFR"}));
  // Re-form as commanded: after MR not the left formation, after ML not the right.
  EXPECT_FALSE(generates(s, {"MFL", "MR", "MFL"}));
  EXPECT_FALSE(generates(s, {"MFL", "OD", "MR", "FSD", "MFL"}));
  EXPECT_FALSE(generates(s, {"MFL", "MR", "MFR", "ML", "MFR"}));
  // A follower does not leave its own obstacle avoidance on a message.
  EXPECT_EQ(plant_part(s, run(s, {"MFL", "OD", "MR", "MFR"})), "OFA");
  // Every state with the follower waiting, avoiding alone or surfaced lies
  // after LL (spec state LOST), and timeout is enabled nowhere else.
  const EventId timeout = *s.events().find("timeout");
  for (StateId x = 0; x < s.num_states(); ++x) {
    const std::string p = plant_part(s, x);
    if (p == "W" || p == "OA" || p == "S") {
      EXPECT_EQ(spec_part(s, x), "LOST") << s.state_name(x);
    }
    if (s.successor(x, timeout) != kNoState) {
      EXPECT_EQ(p, "W") << s.state_name(x);
    }
  }
}

// --- consistency with the leader's supervisor ------------------------------

TEST(SharedEvents, FollowerNeverBlocksAMessageOfTheLeader) {
  const Automaton leader = leader_supervisor();
  const Automaton follower = relabel(follower_supervisor(), kFollowerPrivate);
  const std::vector<Violation> v = shared_event_violations(leader, follower);
  EXPECT_TRUE(v.empty()) << v.size() << " violations, first: " << v.front().event << " after "
                         << ::testing::PrintToString(v.front().word);
  const Composition c = parallel({&leader, &follower});
  EXPECT_EQ(c.automaton.num_states(), 118u);
  EXPECT_EQ(c.automaton.num_transitions(), 436u);
  EXPECT_TRUE(is_trim(c.automaton));  // the composition is nonblocking
}

TEST(SharedEvents, FaultFreeFollowerAcceptsExactlyTheLeadersMessageLanguage) {
  // P(L(S_l)) over {MFL, MFR, ML, MR} equals the projection of the follower's
  // supervisor without LL: the follower neither refuses a message sequence
  // the leader can send nor expects one it cannot.
  const Automaton pl = project(leader_supervisor(), kShared);
  const Automaton pf = project(relabel(follower_supervisor(), {}, {"LL"}), kShared);
  EquivalenceResult eq = language_equivalence(pl, pf);
  EXPECT_TRUE(eq.closed_equal) << ::testing::PrintToString(eq.witness.value_or(Word{}));
  // The leader's message language: MFL first (or MR), ML/MR lead to gathering.
  EXPECT_TRUE(generates(pl, {"MFL", "MFR", "MFL", "MR", "MFR", "ML", "MR", "ML", "MFL"}));
  EXPECT_FALSE(generates(pl, {"MFR"}));
  EXPECT_FALSE(generates(pl, {"ML"}));
  EXPECT_FALSE(generates(pl, {"MR", "MFL"}));
  EXPECT_FALSE(generates(pl, {"MFL", "ML", "MFR"}));
}

TEST(SharedEvents, FirstProposalBlocksTheLeaderAfterLL) {
  // The first proposal (kept in shared/reference/des) has no shared events in
  // W, OA and S: once the follower loses its leader, the leader's next
  // message is blocked, and the composition with the leader blocks.
  const std::string path = test::shared_dir() + "/reference/des/follower_plant.yaml";
  // Reference data the run needs (../shared): missing, the test fails.
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " missing";
  const Automaton proposal = read_automaton(path);
  ASSERT_FALSE(proposal.events().find("BR"));
  const Automaton leader = leader_supervisor();
  const Automaton follower = relabel(proposal, kFollowerPrivate);
  const std::vector<Violation> v = shared_event_violations(leader, follower);
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v.front().word, Word{"LL"});
  EXPECT_EQ(v.front().event, "MFL");
  EXPECT_FALSE(is_trim(parallel({&leader, &follower}).automaton));
}

}  // namespace
}  // namespace shoal::des
