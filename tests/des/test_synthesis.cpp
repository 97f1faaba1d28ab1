// Synthesis and the specification checks on small hand-checked examples.
#include <gtest/gtest.h>

#include "des/checks.h"
#include "common/input_error.h"
#include "des/language.h"
#include "des/operations.h"
#include "des/synthesis.h"
#include "des/test_util.h"

namespace shoal::des {
namespace {

using test::yaml;

// Wonham's small factory: two machines (test::machine), a one-slot buffer
// and the repair-M2-first rule.
const char* kBuffer = R"(
name: BUF
states: [e, f]
initial: e
marked: [e]
events: {b1: uncontrollable, a2: controllable}
transitions: [e b1 f, f a2 e]
)";
const char* kBreakdown = R"(
name: BR
states: [s0, s1]
initial: s0
marked: [s0]
events: {l2: uncontrollable, m2: controllable, m1: controllable}
transitions: [s0 l2 s1, s1 m2 s0, s0 m1 s0]
)";

TEST(Synthesis, SmallFactoryHasTheTextbookSupervisor) {
  Automaton m1 = test::machine(1), m2 = test::machine(2), buf = yaml(kBuffer), br = yaml(kBreakdown);
  SynthesisResult r = synthesize({{&m1, &m2}, {&buf, &br}});
  EXPECT_EQ(r.stats.supervisor_states, 12u);  // Wonham; libFAUDES' SupCon gives 12 / 24 too
  EXPECT_EQ(r.stats.supervisor_transitions, 24u);
  Automaton s = supervisor_automaton(r, "S");
  EXPECT_TRUE(is_trim(s));
}

TEST(Check, ControllabilityCounterexampleIsAStringAndTheEscapingEvent) {
  Automaton m1 = test::machine(1), m2 = test::machine(2), buf = yaml(kBuffer);
  CheckReport r = check_specification({{&m1, &m2}, {&buf}});
  // b1 twice without a2 in between overflows the buffer: a1 b1 a1 then b1 escapes.
  EXPECT_FALSE(r.controllable);
  ASSERT_TRUE(r.controllability_witness);
  EXPECT_EQ(r.controllability_witness->event, "b1");
  EXPECT_EQ(r.controllability_witness->word, (std::vector<std::string>{"a1", "b1", "a1"}));
  // Both machines idle (marked) with a full buffer (unmarked): a1 b1 is in
  // Lm(G) and a prefix of K but not in K, so K is not Lm(G)-closed.
  EXPECT_FALSE(r.lm_closed);
  EXPECT_EQ(r.closure_witness->word, (std::vector<std::string>{"a1", "b1"}));
}

TEST(Check, ControllableSpecificationPasses) {
  Automaton m1 = test::machine(1), m2 = test::machine(2), buf = yaml(kBuffer), br = yaml(kBreakdown);
  SynthesisResult r = synthesize({{&m1, &m2}, {&buf, &br}});
  Automaton s = supervisor_automaton(r, "S");
  CheckReport c = check_specification({{&m1, &m2}, {&s}});
  EXPECT_TRUE(c.controllable);
  EXPECT_TRUE(c.nonblocking);
}

TEST(Check, LmClosureAndBlockingWitnesses) {
  Automaton g = yaml(R"(
states: [0, 1, 2]
initial: 0
marked: [1, 2]
events: {a: controllable, b: controllable}
transitions: [0 a 1, 1 b 2]
)");
  // K = {a b}: 'a' is in Lm(G) and a prefix of K but not in K.
  Automaton h = yaml("states: [0, 1, 2]\ninitial: 0\nmarked: [2]\nevents: {a: controllable, b: controllable}\ntransitions: [0 a 1, 1 b 2]\n");
  CheckReport r = check_specification({{&g}, {&h}});
  EXPECT_FALSE(r.lm_closed);
  EXPECT_EQ(r.closure_witness->word, std::vector<std::string>{"a"});
  EXPECT_TRUE(r.nonblocking);
  // A spec that admits 'a' but then nothing that is marked: blocking after 'a'.
  Automaton g2 = yaml("states: [0, 1, 2]\ninitial: 0\nmarked: [0, 1, 2]\nevents: {a: controllable, b: controllable}\ntransitions: [0 a 1, 1 b 2]\n");
  Automaton h2 = yaml("states: [0, 1]\ninitial: 0\nmarked: [0]\nevents: {a: controllable, b: controllable}\ntransitions: [0 a 1]\n");
  CheckReport r2 = check_specification({{&g2}, {&h2}});
  EXPECT_FALSE(r2.nonblocking);
  EXPECT_EQ(r2.blocking_witness->word, std::vector<std::string>{"a"});
}

TEST(Synthesis, UncontrollableChainsArePrunedBackwards) {
  // c (controllable) then u1 u2 (uncontrollable) leads to a state the spec forbids:
  // the supervisor must disable c at the start and keep only the empty string.
  Automaton g = yaml(R"(
states: [0, 1, 2, 3]
initial: 0
marked: [0, 1, 2, 3]
events: {c: controllable, u1: uncontrollable, u2: uncontrollable}
transitions: [0 c 1, 1 u1 2, 2 u2 3]
)");
  Automaton h = yaml("states: [0, 1, 2]\ninitial: 0\nmarked: [0, 1, 2]\nevents: {c: controllable, u1: uncontrollable, u2: uncontrollable}\ntransitions: [0 c 1, 1 u1 2]\n");
  SynthesisResult r = synthesize({{&g}, {&h}});
  EXPECT_EQ(r.stats.bad_states, 1u);
  EXPECT_EQ(r.stats.removed_uncontrollable, 2u);  // the bad one, and its u1-predecessor
  EXPECT_EQ(r.stats.supervisor_states, 1u);
  EXPECT_EQ(r.stats.supervisor_transitions, 0u);
}

TEST(Synthesis, BlockingRemovalTriggersAnotherUncontrollablePass) {
  // After u the plant can only reach an unmarked dead end: the state after u
  // blocks, so u must not be possible, so c (which enables u) is disabled.
  Automaton g = yaml(R"(
states: [0, 1, 2, 3]
initial: 0
marked: [0, 3]
events: {c: controllable, u: uncontrollable, d: controllable}
transitions: [0 c 1, 1 u 2, 1 d 3, 3 c 0]
)");
  Automaton h = yaml("states: [0]\ninitial: 0\nmarked: [0]\nevents: {c: controllable}\ntransitions: [0 c 0]\n");
  SynthesisResult r = synthesize({{&g}, {&h}});
  EXPECT_EQ(r.stats.iterations, 2u);
  EXPECT_EQ(r.stats.removed_blocking, 1u);
  EXPECT_EQ(r.stats.supervisor_states, 1u);
}

TEST(Synthesis, EmptySupervisorWhenTheInitialStateIsLost) {
  Automaton g = yaml("states: [0, 1]\ninitial: 0\nmarked: [0, 1]\nevents: {u: uncontrollable}\ntransitions: [0 u 1]\n");
  Automaton h = yaml("states: [0]\ninitial: 0\nmarked: [0]\nevents: {u: uncontrollable}\n");
  SynthesisResult r = synthesize({{&g}, {&h}});
  EXPECT_TRUE(r.empty());
  EXPECT_TRUE(supervisor_automaton(r, "S").empty());
}

TEST(Synthesis, SpecEventsOutsideThePlantAreAnInputError) {
  Automaton g = test::machine(1);
  Automaton h = yaml("states: [0]\ninitial: 0\nevents: {zz: controllable}\n", "spec.yaml");
  try {
    synthesize({{&g}, {&h}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'zz'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("spec.yaml"), std::string::npos);
  }
}

TEST(Synthesis, PlantsMustAgreeOnControllabilityTheSpecDoesNotDecide) {
  Automaton g = test::machine(1);
  Automaton g2 = yaml("states: [0]\ninitial: 0\nevents: {a1: uncontrollable}\n", "plant2.yaml");
  EXPECT_THROW(synthesize({{&g, &g2}, {}}), InputError);
  // A spec that calls a1 uncontrollable does not change the plant's a1: the
  // spec forbids a1 outright, which a controllable a1 allows.
  Automaton h = yaml("states: [0]\ninitial: 0\nmarked: [0]\nevents: {a1: uncontrollable}\n", "spec.yaml");
  SynthesisResult r = synthesize({{&g}, {&h}});
  EXPECT_EQ(r.stats.supervisor_states, 1u);
}

TEST(Synthesis, SupervisorLanguageIsInsideTheSpecification) {
  Automaton m1 = test::machine(1), m2 = test::machine(2), buf = yaml(kBuffer), br = yaml(kBreakdown);
  SynthesisResult r = synthesize({{&m1, &m2}, {&buf, &br}});
  Automaton s = supervisor_automaton(r, "S");
  Composition k = parallel({&m1, &m2, &buf, &br});
  EXPECT_TRUE(marked_language_included(s, k.automaton).included);
  EXPECT_TRUE(closed_language_included(s, k.automaton).included);
}

}  // namespace
}  // namespace shoal::des
