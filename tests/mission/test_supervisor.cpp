// The run-time supervisor: phi(x) gates controllable events exactly as the
// synthesized supervisor does (Table I), uncontrollable events are never
// disabled, and the leader's scenario strings of the paper run through.
#include <gtest/gtest.h>

#include "des/model_io.h"
#include "des/phi.h"
#include "des/synthesis.h"
#include "mission/message_shadow.h"
#include "mission/supervisor.h"
#include "common/random.h"

namespace shoal::mission {
namespace {

struct Leader {
  des::Automaton plant = des::read_automaton(std::string(SHOAL_SOURCE_DIR) + "/models/des/leader_plant.yaml");
  des::Automaton spec = des::read_automaton(std::string(SHOAL_SOURCE_DIR) + "/models/des/leader_spec.yaml");
  des::SynthesisResult synthesis = des::synthesize({{&plant}, {&spec}});
};

TEST(Supervisor, EnabledSetsAreThePhiTableInEveryState) {
  Leader l;
  Supervisor s(l.synthesis, "AUV0");
  const des::PhiTable phi = des::phi_from_synthesis(l.synthesis, {});
  ASSERT_EQ(s.num_states(), phi.states.size());
  // Walk every state by firing along a breadth-first spanning of the supervisor.
  const des::Automaton a = des::supervisor_automaton(l.synthesis, "S");
  for (des::StateId x = 0; x < a.num_states(); ++x) {
    // Reach x: shortest event word from the initial state.
    std::vector<des::StateId> parent(a.num_states(), des::kNoState);
    std::vector<des::EventId> via(a.num_states(), des::kNoEvent);
    std::vector<des::StateId> queue{0};
    parent[0] = 0;
    for (std::size_t i = 0; i < queue.size(); ++i) {
      auto ev = a.out_events(queue[i]);
      auto tg = a.out_targets(queue[i]);
      for (std::size_t k = 0; k < ev.size(); ++k) {
        if (parent[tg[k]] == des::kNoState) {
          parent[tg[k]] = queue[i];
          via[tg[k]] = ev[k];
          queue.push_back(tg[k]);
        }
      }
    }
    std::vector<des::EventId> word;
    for (des::StateId y = x; y != 0; y = parent[y]) word.insert(word.begin(), via[y]);
    s.reset();
    for (des::EventId e : word) ASSERT_EQ(s.fire(e), FireResult::Fired);
    ASSERT_EQ(s.state(), x);
    for (std::size_t c = 0; c < phi.events.size(); ++c) {
      const des::EventId e = *s.events().find(phi.events[c]);
      const des::Control expected = phi.at(x, c);
      EXPECT_EQ(s.enabled(e), expected == des::Control::Enabled) << x << " " << phi.events[c];
      EXPECT_EQ(s.possible_in_plant(e), expected != des::Control::NotPossible) << x << " " << phi.events[c];
    }
  }
}

TEST(Supervisor, ThePapersLeaderScenarioRunsAndForbiddenEventsAreRefused) {
  Leader l;
  Supervisor s(l.synthesis, "AUV0");
  // Left formation, obstacle, bypass on the left (same side: formation kept),
  // border, right formation, obstacle, bypass on the left (other side:
  // compute, send ML, gather), left formation again.
  for (const char* e : {"MFL", "OD", "LOA", "FSD", "MFL", "BR", "MFR", "OD", "LOA", "FSD", "ML", "MFL"}) {
    ASSERT_EQ(s.fire(e), FireResult::Fired) << e << " in " << s.state_name();
  }
  EXPECT_EQ(s.plant_state_name(), "PFL");
  s.reset();
  EXPECT_EQ(s.fire("MFR"), FireResult::Disabled);      // the mission starts in the left formation
  EXPECT_EQ(s.fire("FL"), FireResult::Disabled);       // never give up on a follower
  EXPECT_EQ(s.fire("LOA"), FireResult::NotPossible);   // nothing to bypass while gathering
  EXPECT_EQ(s.fire("nonsense"), FireResult::Unknown);
  ASSERT_EQ(s.fire("MFL"), FireResult::Fired);
  // Uncontrollable events the plant can do are never disabled.
  for (des::EventId e = 0; e < s.events().size(); ++e) {
    if (!s.events().controllable(e) && s.possible_in_plant(e)) {
      EXPECT_TRUE(s.enabled(e)) << s.events().name(e);
    }
  }
  const auto en = s.enabled_controllable();
  EXPECT_TRUE(en.empty());  // in PFL the leader has no controllable move (Table I row 2)
}

struct Follower {
  des::Automaton plant = des::read_automaton(std::string(SHOAL_SOURCE_DIR) + "/models/des/follower_plant.yaml");
  des::Automaton spec = des::read_automaton(std::string(SHOAL_SOURCE_DIR) + "/models/des/follower_spec.yaml");
  des::SynthesisResult synthesis = des::synthesize({{&plant}, {&spec}});
};

TEST(MessageShadow, PlansTheShortestMessagesTheFollowerAccepts) {
  using E = MessageShadow::Event;
  Follower f;
  MessageShadow m(f.spec);
  std::array<E, 2> seq;
  // Start (G1): gathering left, as after ML.
  EXPECT_EQ(m.last(), E::ML);
  EXPECT_EQ(m.plan(E::ML, false, seq), 0);
  ASSERT_EQ(m.plan(E::MFR, false, seq), 2);  // right formation first: not from G1
  EXPECT_EQ(seq[0], E::MR);
  EXPECT_EQ(seq[1], E::MFR);
  ASSERT_EQ(m.plan(E::MFL, false, seq), 1);
  m.apply(E::MR);  // G2
  ASSERT_EQ(m.plan(E::MFL, false, seq), 2);
  EXPECT_EQ(seq[0], E::ML);
  m.apply(E::MFR);  // KF
  EXPECT_EQ(m.plan(E::MFR, false, seq), 0);
  EXPECT_EQ(m.plan(E::MFR, true, seq), 1);  // again: a follower back in G after its own detour
  // Leader lost: what was commanded is unknown, and every message is accepted.
  m.apply(E::LL);
  EXPECT_EQ(m.plan(E::ML, false, seq), 1);
  m.apply(E::LF);
  EXPECT_TRUE(m.allows(E::MFL) && m.allows(E::MFR) && m.allows(E::ML) && m.allows(E::MR));
}

TEST(MessageShadow, EveryPlannedMessageIsAcceptedByTheFollowersSupervisor) {
  // A seeded walk: the follower's own events (OD, FSD, BR, LL, LF, timeout)
  // whenever its plant can take them, and a leader that asks for a random
  // command, sent as the shadow plans it. The follower's supervisor must
  // fire every message.
  using E = MessageShadow::Event;
  Follower f;
  Supervisor sup(f.synthesis, "AUV2");
  MessageShadow m(f.spec);
  BoundedNoise rng(7);
  const char* own[] = {"OD", "FSD", "BR", "LL", "LF", "timeout"};
  int sent = 0;
  for (int step = 0; step < 5000; ++step) {
    if (rng.unit() < 0.5) {
      const char* e = own[static_cast<int>(rng.unit() * 6)];
      if (!sup.enabled(*sup.events().find(e))) continue;
      ASSERT_EQ(sup.fire(e), FireResult::Fired);
      if (std::string(e) == "LL") m.apply(E::LL);
      if (std::string(e) == "LF") m.apply(E::LF);
      continue;
    }
    std::array<E, 2> seq;
    const int n = m.plan(static_cast<E>(static_cast<int>(rng.unit() * 4)), rng.unit() < 0.3, seq);
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(sup.fire(std::string(MessageShadow::kNames[seq[i]])), FireResult::Fired)
          << "step " << step << ": " << MessageShadow::kNames[seq[i]] << " in " << sup.state_name();
      m.apply(seq[i]);
      ++sent;
    }
  }
  EXPECT_GT(sent, 1000);
}

}  // namespace
}  // namespace shoal::mission
