// Property tests on thousands of seeded random plant/spec pairs: the
// supervisor is controllable, nonblocking, inside the specification and
// maximal. Maximality is checked against independent constructions written
// here with none of the engine's code: an explicit enumeration of every
// subset of product states (small products), and a textbook fixpoint over a
// map-based product (larger ones). The specification checker's
// controllability verdict is checked the same way, both ways, against the
// definition read over strings (tiny products) and over that map-based product.
#include <algorithm>
#include <map>
#include <optional>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "des/builder.h"
#include "des/checks.h"
#include "des/language.h"
#include "des/minimize.h"
#include "des/operations.h"
#include "des/synthesis.h"

namespace shoal::des {
namespace {

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(g() % n); }
  bool chance(double p) { return static_cast<double>(g() % 1000000) < p * 1e6; }
};

// A random deterministic generator over a subset of the events e0..e{k-1}.
Automaton random_automaton(Rng& rng, const std::string& name, std::uint32_t states,
                           const std::vector<std::uint32_t>& events, const std::vector<bool>& controllable,
                           double density, double marked) {
  AutomatonBuilder b(name, name);
  std::vector<EventId> ids;
  for (std::uint32_t e : events) ids.push_back(b.add_event("e" + std::to_string(e), controllable[e], 0));
  for (std::uint32_t s = 0; s < states; ++s) {
    b.add_state("q" + std::to_string(s), 0);
    if (rng.chance(marked)) b.set_marked(s);
  }
  b.set_initial(0, 0);
  for (std::uint32_t s = 0; s < states; ++s) {
    for (EventId e : ids) {
      if (rng.chance(density)) b.add_transition(s, e, rng.below(states), 0);
    }
  }
  return b.build();
}

// ---- the independent reference: a map-based product and two supC constructions

struct Naive {
  std::vector<std::vector<StateId>> tuples;  // id -> component states
  std::map<std::vector<StateId>, int> ids;
  struct Edge {
    int target;
    bool uncontrollable;
  };
  std::vector<std::vector<Edge>> out;
  std::vector<bool> marked, bad;
};

Naive naive_product(const std::vector<const Automaton*>& plants, const std::vector<const Automaton*>& specs) {
  std::vector<const Automaton*> comps(plants);
  comps.insert(comps.end(), specs.begin(), specs.end());
  std::set<std::string> names;
  for (auto* a : comps) {
    for (EventId e = 0; e < a->num_events(); ++e) names.insert(a->events().name(e));
  }
  Naive n;
  std::vector<StateId> init;
  for (auto* a : comps) init.push_back(a->initial());
  n.ids[init] = 0;
  n.tuples.push_back(init);
  for (std::size_t i = 0; i < n.tuples.size(); ++i) {
    const auto t = n.tuples[i];
    bool m = true, bad = false;
    for (std::size_t c = 0; c < comps.size(); ++c) m = m && comps[c]->marked(t[c]);
    std::vector<Naive::Edge> edges;
    for (const std::string& name : names) {
      bool plant_ok = true, all_ok = true, uc = false;
      auto next = t;
      for (std::size_t c = 0; c < comps.size(); ++c) {
        auto e = comps[c]->events().find(name);
        if (!e) continue;  // not in this component's alphabet: it does not constrain
        uc = !comps[c]->events().controllable(*e);
        const StateId s = comps[c]->successor(t[c], *e);
        if (s == kNoState) {
          all_ok = false;
          if (c < plants.size()) plant_ok = false;
        } else {
          next[c] = s;
        }
      }
      if (plant_ok && !all_ok && uc) bad = true;
      if (!all_ok) continue;
      auto [it, fresh] = n.ids.emplace(next, static_cast<int>(n.tuples.size()));
      if (fresh) n.tuples.push_back(next);
      edges.push_back({it->second, uc});
    }
    n.out.push_back(edges);
    n.marked.push_back(m);
    n.bad.push_back(bad);
  }
  return n;
}

// States of `in` that reach a marked state of `in` without leaving it (naive
// iteration to a fixpoint, deliberately unlike the engine's reverse search).
std::vector<bool> coaccessible_within(const Naive& n, const std::vector<bool>& in) {
  std::vector<bool> co(n.tuples.size(), false);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t s = 0; s < n.tuples.size(); ++s) {
      if (!in[s] || co[s]) continue;
      bool ok = n.marked[s];
      for (const auto& e : n.out[s]) ok = ok || (in[e.target] && co[e.target]);
      if (ok) co[s] = changed = true;
    }
  }
  return co;
}

// Is the state set Q (bit mask) controllable and nonblocking, with the initial state?
bool good_subset(const Naive& n, const std::vector<bool>& in) {
  if (!in[0]) return false;
  const std::size_t N = n.tuples.size();
  for (std::size_t s = 0; s < N; ++s) {
    if (!in[s]) continue;
    if (n.bad[s]) return false;
    for (const auto& e : n.out[s]) {
      if (e.uncontrollable && !in[e.target]) return false;
    }
  }
  // Every state of Q reaches a marked state of Q inside Q.
  const std::vector<bool> co = coaccessible_within(n, in);
  for (std::size_t s = 0; s < N; ++s) {
    if (in[s] && !co[s]) return false;
  }
  return true;
}

std::vector<bool> reachable_within(const Naive& n, const std::vector<bool>& in) {
  std::vector<bool> r(n.tuples.size(), false);
  if (n.tuples.empty() || !in[0]) return r;
  std::vector<int> stack{0};
  r[0] = true;
  while (!stack.empty()) {
    int s = stack.back();
    stack.pop_back();
    for (const auto& e : n.out[s]) {
      if (in[e.target] && !r[e.target]) {
        r[e.target] = true;
        stack.push_back(e.target);
      }
    }
  }
  return r;
}

// Union of every good subset (the supremal one), by enumerating all subsets.
std::vector<bool> supremal_by_enumeration(const Naive& n) {
  const std::size_t N = n.tuples.size();
  std::vector<bool> u(N, false), in(N);
  for (std::uint64_t mask = 1; mask < (1ULL << N); ++mask) {
    for (std::size_t s = 0; s < N; ++s) in[s] = (mask >> s) & 1;
    if (!good_subset(n, in)) continue;
    for (std::size_t s = 0; s < N; ++s) u[s] = u[s] || in[s];
  }
  return reachable_within(n, u);
}

// The textbook fixpoint, written plainly.
std::vector<bool> supremal_by_fixpoint(const Naive& n) {
  const std::size_t N = n.tuples.size();
  std::vector<bool> in(N, true);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t s = 0; s < N; ++s) {
      if (!in[s]) continue;
      bool drop = n.bad[s];
      for (const auto& e : n.out[s]) drop = drop || (e.uncontrollable && !in[e.target]);
      if (drop) in[s] = false, changed = true;
    }
    const std::vector<bool> co = coaccessible_within(n, in);
    for (std::size_t s = 0; s < N; ++s) {
      if (in[s] && !co[s]) in[s] = false, changed = true;
    }
  }
  return reachable_within(n, in);
}

struct Instance {
  std::vector<Automaton> plants, specs;
  std::vector<const Automaton*> plant_ptrs() const {
    std::vector<const Automaton*> p;
    for (const auto& a : plants) p.push_back(&a);
    return p;
  }
  std::vector<const Automaton*> spec_ptrs() const {
    std::vector<const Automaton*> p;
    for (const auto& a : specs) p.push_back(&a);
    return p;
  }
};

Instance random_instance(std::uint64_t seed, bool modular) {
  Rng rng(seed);
  const std::uint32_t k = 2 + rng.below(3);
  std::vector<bool> controllable(k);
  for (auto&& c : controllable) c = rng.chance(0.5);
  std::vector<std::uint32_t> all(k);
  for (std::uint32_t e = 0; e < k; ++e) all[e] = e;
  auto subset = [&]() {
    std::vector<std::uint32_t> s;
    for (std::uint32_t e = 0; e < k; ++e) {
      if (rng.chance(0.6)) s.push_back(e);
    }
    if (s.empty()) s.push_back(rng.below(k));
    return s;
  };
  Instance in;
  const int np = modular ? 2 : 1, ns = modular ? 2 : 1;
  for (int i = 0; i < np; ++i) {
    auto ev = (np == 1) ? all : subset();
    in.plants.push_back(random_automaton(rng, "G" + std::to_string(i), 1 + rng.below(modular ? 3 : 5), ev,
                                         controllable, 0.55, 0.45));
  }
  // Spec events must be plant events: draw them from the plants' union.
  std::set<std::uint32_t> plant_events;
  for (const auto& a : in.plants) {
    for (EventId e = 0; e < a.num_events(); ++e) plant_events.insert(std::stoul(a.events().name(e).substr(1)));
  }
  for (int i = 0; i < ns; ++i) {
    std::vector<std::uint32_t> ev;
    for (std::uint32_t e : plant_events) {
      if (rng.chance(0.7)) ev.push_back(e);
    }
    if (ev.empty()) ev.push_back(*plant_events.begin());
    in.specs.push_back(random_automaton(rng, "H" + std::to_string(i), 1 + rng.below(modular ? 2 : 4), ev,
                                        controllable, 0.6, 0.5));
  }
  return in;
}

// Compares the engine's supervisor with the reference state set, and checks
// the defining properties with the engine's own checkers.
void expect_supremal(const Instance& inst, const std::vector<bool>& reference, const Naive& n, std::uint64_t seed) {
  const auto plants = inst.plant_ptrs();
  const auto specs = inst.spec_ptrs();
  SynthesisResult r = synthesize({plants, specs});
  std::set<std::vector<StateId>> ours, theirs;
  for (StateId p : r.product_of) {
    std::vector<StateId> t;
    for (std::size_t c = 0; c < r.graph.num_components(); ++c) t.push_back(r.graph.component_state(p, c));
    ours.insert(t);
  }
  for (std::size_t s = 0; s < reference.size(); ++s) {
    if (reference[s]) theirs.insert(n.tuples[s]);
  }
  ASSERT_EQ(ours, theirs) << "seed " << seed;
  if (r.empty()) return;
  Automaton s = supervisor_automaton(r, "S");
  CheckReport c = check_specification({plants, {&s}});
  EXPECT_TRUE(c.controllable) << "seed " << seed;
  EXPECT_TRUE(c.nonblocking) << "seed " << seed;
  EXPECT_TRUE(is_trim(s)) << "seed " << seed;
  std::vector<const Automaton*> all(plants);
  all.insert(all.end(), specs.begin(), specs.end());
  const Automaton k = parallel(all).automaton;
  EXPECT_TRUE(marked_language_included(s, k).included) << "seed " << seed;
  EXPECT_TRUE(closed_language_included(s, k).included) << "seed " << seed;
}

TEST(SynthesisProperties, MaximalAgainstSubsetEnumeration) {
  int compared = 0, nonempty = 0, pruned = 0;
  for (std::uint64_t seed = 1; seed <= 3000; ++seed) {
    const Instance inst = random_instance(seed, seed % 3 == 0);
    const Naive n = naive_product(inst.plant_ptrs(), inst.spec_ptrs());
    if (n.tuples.size() > 11) continue;
    const auto ref = supremal_by_enumeration(n);
    nonempty += ref[0];
    pruned += ref[0] && std::count(ref.begin(), ref.end(), true) < static_cast<long>(n.tuples.size());
    expect_supremal(inst, ref, n, seed);
    ++compared;
  }
  // The generator must actually exercise both outcomes.
  EXPECT_GT(compared, 1500);
  EXPECT_GT(nonempty, compared / 10);
  EXPECT_GT(pruned, 50);  // non-empty yet strictly smaller than the product
  EXPECT_LT(nonempty, compared);
}

TEST(SynthesisProperties, MaximalAgainstTextbookFixpoint) {
  int compared = 0;
  for (std::uint64_t seed = 100000; seed < 102000; ++seed) {
    const Instance inst = random_instance(seed, seed % 2 == 0);
    const Naive n = naive_product(inst.plant_ptrs(), inst.spec_ptrs());
    expect_supremal(inst, supremal_by_fixpoint(n), n, seed);
    ++compared;
  }
  EXPECT_EQ(compared, 2000);
}

TEST(SynthesisProperties, FixpointAndEnumerationAgree) {
  // The two references check each other on the small cases.
  for (std::uint64_t seed = 5000; seed < 5400; ++seed) {
    const Instance inst = random_instance(seed, false);
    const Naive n = naive_product(inst.plant_ptrs(), inst.spec_ptrs());
    if (n.tuples.size() > 10) continue;
    EXPECT_EQ(supremal_by_enumeration(n), supremal_by_fixpoint(n)) << "seed " << seed;
  }
}

// ---- controllability against its definition (des/checks.h): with K =
// Lm(G || H), for every s in closure(K) and uncontrollable u with su in L(G),
// su is in closure(K). Two references, neither using the engine's product or
// searches.

// By strings: every string of L(G || H) up to a length bound, run on the
// component automata themselves (an event outside a component's alphabet
// leaves it where it is). closure(K) is the set of those strings with a
// marked extension inside the bound. With N at most the product of the
// component sizes (a bound on the reachable product states), a shortest
// counterexample has |s| <= N - 1, and a string in closure(K) has a marked
// extension of length <= N - 1, so strings up to 2N - 1 decide every s with
// |s| <= N - 1 and every su exactly.
struct ByStrings {
  std::vector<const Automaton*> comps;
  std::size_t plants = 0;
  std::vector<std::string> names;  // the global alphabet, sorted
  std::vector<bool> uncontrollable;
  std::size_t depth = 0;           // N - 1
  std::set<std::vector<int>> closure_k;

  // Steps every component on names[e]; false if a plant (plants_only) or any
  // component cannot.
  bool step(std::vector<StateId>& q, int e, bool plants_only) const {
    const std::size_t n = plants_only ? plants : comps.size();
    for (std::size_t c = 0; c < n; ++c) {
      const auto id = comps[c]->events().find(names[e]);
      if (!id) continue;
      const StateId t = comps[c]->successor(q[c], *id);
      if (t == kNoState) return false;
      q[c] = t;
    }
    return true;
  }
  std::optional<std::vector<StateId>> run(const std::vector<int>& w, bool plants_only) const {
    std::vector<StateId> q;
    for (const Automaton* a : comps) q.push_back(a->initial());
    for (int e : w) {
      if (!step(q, e, plants_only)) return std::nullopt;
    }
    return q;
  }
  bool marked(const std::vector<StateId>& q) const {
    for (std::size_t c = 0; c < comps.size(); ++c) {
      if (!comps[c]->marked(q[c])) return false;
    }
    return true;
  }
  // Visits every extension of w in L(G || H) up to `left` more events; true
  // if one is marked (then w goes into closure_k).
  bool visit(const std::vector<StateId>& q, std::vector<int>& w, std::size_t left) {
    bool co = marked(q);
    if (left > 0) {
      for (int e = 0; e < static_cast<int>(names.size()); ++e) {
        std::vector<StateId> next = q;
        if (!step(next, e, false)) continue;
        w.push_back(e);
        co = visit(next, w, left - 1) || co;
        w.pop_back();
      }
    }
    if (co) closure_k.insert(w);
    return co;
  }

  ByStrings(const std::vector<const Automaton*>& p, const std::vector<const Automaton*>& h) : comps(p), plants(p.size()) {
    comps.insert(comps.end(), h.begin(), h.end());
    std::map<std::string, bool> ev;
    std::size_t bound = 1;
    for (const Automaton* a : comps) {
      for (EventId e = 0; e < a->num_events(); ++e) ev[a->events().name(e)] = !a->events().controllable(e);
      bound *= a->num_states();
    }
    for (const auto& [name, uc] : ev) names.push_back(name), uncontrollable.push_back(uc);
    depth = bound - 1;
    std::vector<int> w;
    visit(*run({}, false), w, 2 * depth + 1);
  }

  // The definition, over every s in closure(K) with |s| <= N - 1. Fills the
  // first counterexample found (s, u).
  bool controllable(std::vector<int>* s_out = nullptr, int* u_out = nullptr) const {
    for (const std::vector<int>& s : closure_k) {
      if (s.size() > depth) continue;
      for (int u = 0; u < static_cast<int>(names.size()); ++u) {
        if (!uncontrollable[u]) continue;
        std::vector<int> su = s;
        su.push_back(u);
        if (!run(su, true)) continue;  // su not in L(G)
        if (closure_k.count(su)) continue;
        if (s_out) *s_out = s, *u_out = u;
        return false;
      }
    }
    return true;
  }
  // Is (s, u) a counterexample by the definition?
  bool is_counterexample(const std::vector<std::string>& s, const std::string& u) const {
    std::vector<int> su;
    for (const std::string& x : s) su.push_back(index(x));
    if (!closure_k.count(su)) return false;
    su.push_back(index(u));
    return uncontrollable[su.back()] && run(su, true) && !closure_k.count(su);
  }
  int index(const std::string& x) const {
    return static_cast<int>(std::find(names.begin(), names.end(), x) - names.begin());
  }
};

// By states: the definition read on the map-based product above. A product
// state stands for the strings reaching it; they are in closure(K) iff it is
// coaccessible, and su is in L(G) but not in L(G || H) where a spec refuses a
// plant-enabled u (the state is `bad`).
bool controllable_by_states(const Naive& n) {
  const std::vector<bool> co = coaccessible_within(n, std::vector<bool>(n.tuples.size(), true));
  for (std::size_t s = 0; s < n.tuples.size(); ++s) {
    if (!co[s]) continue;
    if (n.bad[s]) return false;
    for (const auto& e : n.out[s]) {
      if (e.uncontrollable && !co[e.target]) return false;
    }
  }
  return true;
}

// check_specification's verdict against the string reference, both ways, on
// every random instance whose product bound is small enough to enumerate
// (and the state reference against it too).
TEST(CheckProperties, ControllableAgreesWithTheDefinitionOverStrings) {
  int compared = 0, yes = 0, no = 0, into_blocking = 0;
  for (std::uint64_t seed = 1; seed <= 20000; ++seed) {
    const Instance inst = random_instance(seed, seed % 3 == 0);
    const auto plants = inst.plant_ptrs();
    const auto specs = inst.spec_ptrs();
    std::size_t bound = 1;
    for (const auto* a : plants) bound *= a->num_states();
    for (const auto* a : specs) bound *= a->num_states();
    if (bound > 5) continue;
    const ByStrings ref(plants, specs);
    std::vector<int> s;
    int u = -1;
    const bool want = ref.controllable(&s, &u);
    // The two references agree with each other.
    ASSERT_EQ(controllable_by_states(naive_product(plants, specs)), want) << "seed " << seed;
    const CheckReport c = check_specification({plants, specs});
    ASSERT_EQ(c.controllable, want) << "seed " << seed;
    ++compared;
    if (want) {
      ++yes;
      continue;
    }
    ++no;
    // The escape leads into L(G || H) yet out of closure(K): a move into a
    // blocking state, not a spec refusing u.
    s.push_back(u);
    into_blocking += ref.run(s, false).has_value();
    ASSERT_TRUE(c.controllability_witness.has_value()) << "seed " << seed;
    EXPECT_TRUE(ref.is_counterexample(c.controllability_witness->word, c.controllability_witness->event))
        << "seed " << seed << ": the engine's witness is not a counterexample";
  }
  // Both verdicts, and both kinds of escape, occur often.
  EXPECT_GT(compared, 800);
  EXPECT_GT(compared, 6000);  // 8431 with these seeds
  EXPECT_GT(yes, 2000);
  EXPECT_GT(no, 300);           // 643
  EXPECT_GT(into_blocking, 50);  // 116
}

// The same verdict against the state reference on larger instances (product
// bounds up to 20 states, two plants and two specs).
TEST(CheckProperties, ControllableAgreesWithTheDefinitionOverStates) {
  int yes = 0, no = 0;
  for (std::uint64_t seed = 200000; seed < 210000; ++seed) {
    const Instance inst = random_instance(seed, seed % 2 == 0);
    const Naive n = naive_product(inst.plant_ptrs(), inst.spec_ptrs());
    const bool want = controllable_by_states(n);
    const CheckReport c = check_specification({inst.plant_ptrs(), inst.spec_ptrs()});
    ASSERT_EQ(c.controllable, want) << "seed " << seed;
    (want ? yes : no)++;
  }
  EXPECT_GT(yes, 2000);
  EXPECT_GT(no, 400);  // 880 with these seeds
}

TEST(MinimizeProperties, EquivalentAndNoTwoStatesEquivalent) {
  for (std::uint64_t seed = 1; seed <= 500; ++seed) {
    Rng rng(seed);
    std::vector<bool> ctrl{true, false, true};
    Automaton a = random_automaton(rng, "A", 1 + rng.below(8), {0, 1, 2}, ctrl, 0.6, 0.4);
    Automaton m = minimize(a);
    auto eq = language_equivalence(a, m);
    ASSERT_TRUE(eq.closed_equal && eq.marked_equal) << "seed " << seed;
    // Minimality: re-rooted at any two distinct states, the languages differ.
    auto reroot = [&](StateId root) {
      AutomatonBuilder b("r", "r");
      for (EventId e = 0; e < m.num_events(); ++e) b.add_event(m.events().name(e), m.events().controllable(e), 0);
      for (StateId s = 0; s < m.num_states(); ++s) {
        b.add_state(m.state_name(s), 0);
        if (m.marked(s)) b.set_marked(s);
      }
      b.set_initial(root, 0);
      for (const Transition& t : m.transitions()) b.add_transition(t.source, t.event, t.target, 0);
      return b.build();
    };
    for (StateId x = 0; x < m.num_states(); ++x) {
      for (StateId y = x + 1; y < m.num_states(); ++y) {
        auto e2 = language_equivalence(reroot(x), reroot(y));
        EXPECT_FALSE(e2.closed_equal && e2.marked_equal) << "seed " << seed << " states " << x << "," << y;
      }
    }
  }
}

}  // namespace
}  // namespace shoal::des
