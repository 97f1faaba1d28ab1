// The relay role's supervisor (models/des/relay_plant.yaml and
// relay_spec.yaml over the vehicle's own follower_plant.yaml;
// docs/relay-supervisor.md): the checks, phi in key states and the rules over
// every state, that it never disables an event of the vehicle's own follower
// supervisor, that the commands settle, and consistency with the downstream
// follower's specification H_f, both ways, by brute force.
#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "des/builder.h"
#include "des/checks.h"
#include "des/model_io.h"
#include "des/operations.h"
#include "des/phi.h"
#include "des/synthesis.h"
#include "des/test_util.h"

namespace shoal::des {
namespace {

using test::relabel;

using Word = std::vector<std::string>;

const std::vector<std::string> kCommands = {"dMFL", "dMFR", "dML", "dMR"};
const std::vector<std::string> kReadings = {"fKeepL", "fKeepR", "fReadyL", "fReadyR", "fBusy", "fDone"};

std::string model(const std::string& name) { return test::source_dir() + "/models/des/" + name; }

struct Relay {
  Automaton own = read_automaton(model("follower_plant.yaml"));  // G_f: the vehicle's own modes
  Automaton link = read_automaton(model("relay_plant.yaml"));    // G_link
  Automaton spec = read_automaton(model("relay_spec.yaml"));     // H_r
  ProductInput input() const { return {{&own, &link}, {&spec}}; }
};

Automaton relay_supervisor() {
  Relay r;
  return supervisor_automaton(synthesize(r.input()), "S_r");
}

Automaton follower_supervisor() {
  Automaton plant = read_automaton(model("follower_plant.yaml"));
  Automaton spec = read_automaton(model("follower_spec.yaml"));
  return supervisor_automaton(synthesize({{&plant}, {&spec}}), "S_f");
}

// "a|b|c" of a supervisor state: its parts (G_f, G_link, H_r).
std::vector<std::string> parts(const std::string& name) {
  std::vector<std::string> out;
  std::size_t from = 0;
  for (std::size_t bar; (bar = name.find('|', from)) != std::string::npos; from = bar + 1) {
    out.push_back(name.substr(from, bar - from));
  }
  out.push_back(name.substr(from));
  return out;
}


// The downstream follower's H_f as the relay's commands meet it: MFL..MR are
// the relay's dMFL..dMR; its LL, LF and timeout are its own (renamed so that
// they do not synchronize with the relay's).
Automaton downstream_hf() {
  return relabel(read_automaton(model("follower_spec.yaml")), {{"MFL", "dMFL"},
                                                               {"MFR", "dMFR"},
                                                               {"ML", "dML"},
                                                               {"MR", "dMR"},
                                                               {"LL", "fLL"},
                                                               {"LF", "fLF"},
                                                               {"timeout", "ftimeout"}});
}

// Breadth-first over a composition: the reachable joint states in order.
std::vector<StateId> reachable(const Automaton& j) {
  std::vector<std::uint8_t> seen(j.num_states(), 0);
  std::vector<StateId> queue{j.initial()};
  seen[j.initial()] = 1;
  for (std::size_t k = 0; k < queue.size(); ++k) {
    for (StateId t : j.out_targets(queue[k])) {
      if (!seen[t]) {
        seen[t] = 1;
        queue.push_back(t);
      }
    }
  }
  return queue;
}

bool has(const Automaton& a, StateId s, const std::string& event) {
  const auto e = a.events().find(event);
  return e && a.successor(s, *e) != kNoState;
}

// --- the checks ------------------------------------------------------------

TEST(RelaySpec, ControllableLmClosedNonblocking) {
  Relay r;
  const CheckReport c = check_specification(r.input());
  EXPECT_TRUE(c.controllable) << (c.controllability_witness ? c.controllability_witness->event : "");
  EXPECT_TRUE(c.lm_closed);
  EXPECT_TRUE(c.nonblocking);
  EXPECT_FALSE(c.k_empty);
  EXPECT_EQ(c.product_states, 63u);
  EXPECT_EQ(c.product_transitions, 820u);
}

TEST(RelaySupervisor, SixtyThreeStatesNothingPruned) {
  Relay r;
  EXPECT_EQ(r.link.num_states(), 3u);
  EXPECT_EQ(r.link.num_transitions(), 26u);
  EXPECT_EQ(r.spec.num_states(), 15u);
  EXPECT_EQ(r.spec.num_transitions(), 208u);
  const SynthesisResult s = synthesize(r.input());
  EXPECT_EQ(s.stats.supervisor_states, 63u);
  EXPECT_EQ(s.stats.supervisor_transitions, 820u);
  EXPECT_EQ(s.stats.iterations, 1u);
  EXPECT_EQ(s.stats.removed_uncontrollable + s.stats.removed_blocking + s.stats.unreachable, 0u);
  EXPECT_TRUE(is_trim(supervisor_automaton(s, "S_r")));
}

// --- phi -------------------------------------------------------------------

// Rows written out: the state (G_f | G_link | H_r) and phi over dMFL dMFR dML
// dMR (1 enabled, 0 disabled by the rules, - refused by the follower's H_f).
TEST(RelaySupervisor, PhiInKeyStatesIsTheRules) {
  Relay r;
  const PhiTable phi = phi_from_synthesis(synthesize(r.input()), kCommands);
  const std::vector<std::pair<std::string, std::string>> expected = {
      // R3, gathering: the follower is told the relay's side once
      {"G|G1|G_L", "0 - - 0"},  // the start: it was told left (G1 is ML's state)
      {"G|G2|G_L", "- 0 1 -"},  // told right before, now left: dML
      {"G|KF|G_L", "0 0 1 0"},  // it keeps a formation: gather for left
      {"G|G1|G_R", "0 - - 1"},
      // R1 + R3 on the relay's own detour, alone, or waiting: no formation
      {"OFA|KF|OFA_L", "0 0 1 0"},
      {"OFA|G2|OFA_L", "- 0 1 -"},
      {"OFA|G1|OFA_R", "0 - - 1"},
      {"OA|G1|OA_R", "0 - - 1"},
      {"W|KF|W_R", "0 0 0 1"},
      {"W|G1|W_L", "0 - - 0"},
      // R2, keeping left
      {"KLF|KF|KLF_hold", "0 0 0 0"},   // it keeps left too (or no reading yet)
      {"KLF|G1|KLF_ready", "1 - - 0"},  // gathered for left: the formation
      {"KLF|KF|KLF_ready", "1 0 1 0"},  // again (back in G after its detour); ranked: dMFL
      {"KLF|G2|KLF_ready", "- 0 1 -"},  // told right last: dML first (R5)
      {"KLF|G1|KLF_other", "0 - - 0"},  // not ready, already told left
      {"KLF|KF|KLF_other", "0 0 1 0"},  // e.g. it keeps right: gather for left
      // R2, keeping right
      {"KRF|G1|KRF_ready", "0 - - 1"},  // dMR first (R5)
      {"KRF|G2|KRF_ready", "- 1 0 -"},
      {"KRF|KF|KRF_ready", "0 1 0 1"},
      {"KRF|KF|KRF_other", "0 0 0 1"},
      {"KRF|G2|KRF_hold", "- 0 0 -"},
      // R4
      {"S|KF|END", "0 0 0 0"},
      {"KLF|KF|END", "0 0 0 0"},
      {"G|G2|END", "- 0 0 -"},
  };
  for (const auto& [state, cells] : expected) {
    const auto row = std::find(phi.states.begin(), phi.states.end(), state);
    ASSERT_NE(row, phi.states.end()) << state << " is not a supervisor state";
    const std::size_t i = static_cast<std::size_t>(row - phi.states.begin());
    std::string got;
    for (std::size_t c = 0; c < phi.events.size(); ++c) got += (c ? " " : "") + std::string(1, control_symbol(phi.at(i, c)));
    EXPECT_EQ(got, cells) << state;
  }
}

// The rules over every state of the supervisor, from the state's parts.
TEST(RelaySupervisor, EveryStateObeysTheRules) {
  Relay r;
  const PhiTable phi = phi_from_synthesis(synthesize(r.input()), kCommands);
  ASSERT_EQ(phi.states.size(), 63u);
  int enabled = 0;
  for (std::size_t i = 0; i < phi.states.size(); ++i) {
    const auto p = parts(phi.states[i]);
    ASSERT_EQ(p.size(), 3u);
    const std::string &mode = p[0], &link = p[1], &spec = p[2];
    const auto on = [&](int c) { return phi.at(i, static_cast<std::size_t>(c)) == Control::Enabled; };
    const auto refused = [&](int c) { return phi.at(i, static_cast<std::size_t>(c)) == Control::NotPossible; };
    const bool left = spec.back() == 'L' || spec.rfind("KLF", 0) == 0;
    const bool right = spec.back() == 'R' || spec.rfind("KRF", 0) == 0;
    // R5 in the link: what H_f refuses is not possible (G1: MFR, ML; G2: MFL, MR).
    EXPECT_EQ(refused(1) && refused(2), link == "G1") << phi.states[i];
    EXPECT_EQ(refused(0) && refused(3), link == "G2") << phi.states[i];
    // R1: a formation command only in that formation, and only when ready.
    if (on(0)) {
      EXPECT_TRUE(mode == "KLF" && spec == "KLF_ready") << phi.states[i];
    }
    if (on(1)) {
      EXPECT_TRUE(mode == "KRF" && spec == "KRF_ready") << phi.states[i];
    }
    // R3/R2: gathering only for the relay's side, and not to one that keeps it.
    if (on(2)) {
      EXPECT_TRUE(left && spec != "KLF_hold") << phi.states[i];
    }
    if (on(3)) {
      EXPECT_TRUE(right && spec != "KRF_hold") << phi.states[i];
    }
    // R4: nothing from END (the relay surfaced, or its follower is out).
    if (spec == "END") {
      EXPECT_FALSE(on(0) || on(1) || on(2) || on(3)) << phi.states[i];
    }
    // Gathering for its side wherever the relay is not in a formation and the
    // follower was not told that side last.
    if (left && mode != "KLF" && spec != "END") {
      EXPECT_EQ(on(2), link != "G1") << phi.states[i];
    }
    if (right && mode != "KRF" && spec != "END") {
      EXPECT_EQ(on(3), link != "G2") << phi.states[i];
    }
    enabled += on(0) + on(1) + on(2) + on(3);
  }
  EXPECT_EQ(enabled, 28);
}

// H_r follows the relay's own modes move by move: its state names the mode
// G_f is in (KLF_* in KLF, OFA_L in OFA, ...), except END.
TEST(RelaySupervisor, SpecificationTracksTheOwnMode) {
  const Automaton s = relay_supervisor();
  for (StateId x = 0; x < s.num_states(); ++x) {
    const auto p = parts(s.state_name(x));
    if (p[2] == "END") continue;
    EXPECT_EQ(p[2].substr(0, p[2].find('_')), p[0]) << s.state_name(x);
  }
}

// A reading moves H_r only while the relay keeps a formation (R2): keeping
// that formation or no reading: hold; gathered for it: ready; anything else:
// other. fDone ends the role everywhere (R4); elsewhere a reading changes
// nothing.
TEST(RelaySupervisor, ReadingsCountOnlyInAFormation) {
  const Automaton s = relay_supervisor();
  for (StateId x = 0; x < s.num_states(); ++x) {
    const auto p = parts(s.state_name(x));
    const std::string f = p[2].substr(0, 3);  // KLF, KRF, or another mode
    const char side = f == "KLF" ? 'L' : 'R';
    for (const auto& r : kReadings) {
      const StateId y = s.successor(x, *s.events().find(r));
      ASSERT_NE(y, kNoState) << r << " in " << s.state_name(x);
      const auto q = parts(s.state_name(y));
      EXPECT_EQ(q[0], p[0]) << r << " in " << s.state_name(x);
      EXPECT_EQ(q[1], p[1]) << r << " in " << s.state_name(x);
      std::string want = p[2];
      if (r == "fDone") {
        want = "END";
      } else if (p[2] != "END" && (f == "KLF" || f == "KRF")) {
        want = f + (r == std::string("fKeep") + side ? "_hold" : r == std::string("fReady") + side ? "_ready" : "_other");
      }
      EXPECT_EQ(q[2], want) << r << " in " << s.state_name(x);
    }
  }
}

// --- never in the way of the vehicle's own supervisor -----------------------

// The relay supervisor never disables an event of the vehicle's own modes.
// The uncontrollable ones (OD, FSD, BR, LL, LF) are covered by
// controllability; the messages the vehicle receives and its timeout are
// controllable (as in G_f), so a missing move in H_r would silently disable
// them: checked here.
std::vector<std::string> disabled_own_events(const ProductInput& in) {
  const PhiTable phi = phi_from_synthesis(synthesize(in), {"MFL", "MFR", "ML", "MR", "timeout"});
  std::vector<std::string> out;
  for (std::size_t i = 0; i < phi.states.size(); ++i) {
    for (std::size_t c = 0; c < phi.events.size(); ++c) {
      if (phi.at(i, c) == Control::Disabled) out.push_back(phi.events[c] + " in " + phi.states[i]);
    }
  }
  return out;
}

TEST(RelaySupervisor, NeverDisablesAnOwnEvent) {
  Relay r;
  const auto d = disabled_own_events(r.input());
  EXPECT_TRUE(d.empty()) << d.size() << ", first: " << d.front();
}

TEST(RelaySupervisor, AMissingOwnMoveInTheSpecificationIsFound) {
  // The same check on a copy of H_r without OFA_L --MR--> OFA_R: the engine
  // still calls it controllable (MR is controllable), the check does not.
  Relay r;
  const std::string text = read_text_file(model("relay_spec.yaml"));
  const std::string line = "  - OFA_L MR OFA_R\n";
  const std::size_t at = text.find(line);
  ASSERT_NE(at, std::string::npos);
  const Automaton gap = test::yaml(text.substr(0, at) + text.substr(at + line.size()), "relay_spec_gap.yaml");
  const ProductInput in{{&r.own, &r.link}, {&gap}};
  EXPECT_TRUE(check_specification(in).controllable);
  const auto d = disabled_own_events(in);
  ASSERT_EQ(d.size(), 3u);  // OFA_L in G1, G2 and KF
  EXPECT_EQ(d.front().substr(0, 9), "MR in OFA");
}

// Composed by name with the vehicle's own follower supervisor S_f, the relay
// supervisor takes every event S_f can take, and the composition is
// nonblocking: the two run side by side on the same own events.
TEST(RelaySupervisor, ComposedWithTheOwnFollowerSupervisorItBlocksNothing) {
  const Automaton sf = follower_supervisor();
  const Automaton sr = relay_supervisor();
  const Composition c = parallel({&sf, &sr});
  EXPECT_EQ(c.automaton.num_states(), 87u);
  EXPECT_EQ(c.automaton.num_transitions(), 1080u);
  EXPECT_TRUE(is_trim(c.automaton));
  int joint = 0;
  for (StateId j : reachable(c.automaton)) {
    const StateId xf = c.component_states[j * c.num_components + 0];
    const StateId xr = c.component_states[j * c.num_components + 1];
    for (EventId e : sf.out_events(xf)) {
      EXPECT_TRUE(has(sr, xr, sf.events().name(e))) << sf.events().name(e) << " at " << c.automaton.state_name(j);
    }
    ++joint;
  }
  EXPECT_EQ(joint, 87);
}

// --- the commands settle -----------------------------------------------------

// From every state, commands alone (no own event, no reading) run out after
// at most two: the longest path of command events is 2, and there is no
// cycle of them (a chattering relay would have one).
TEST(RelaySupervisor, CommandsAloneRunOutAfterAtMostTwo) {
  const Automaton s = relay_supervisor();
  std::set<EventId> commands;
  for (const auto& n : kCommands) commands.insert(*s.events().find(n));
  // Longest command path from x (depth-first; -1 marks a state on the stack).
  std::vector<int> longest(s.num_states(), -2);
  std::function<int(StateId)> depth = [&](StateId x) -> int {
    if (longest[x] == -1) return 1000;  // a cycle
    if (longest[x] >= 0) return longest[x];
    longest[x] = -1;
    int best = 0;
    const auto ev = s.out_events(x);
    const auto tg = s.out_targets(x);
    for (std::size_t i = 0; i < ev.size(); ++i) {
      if (commands.count(ev[i])) best = std::max(best, 1 + depth(tg[i]));
    }
    return longest[x] = best;
  };
  int worst = 0;
  for (StateId x = 0; x < s.num_states(); ++x) worst = std::max(worst, depth(x));
  EXPECT_EQ(worst, 2);
  // The two-command cases are exactly the steps before a formation command.
  for (StateId x = 0; x < s.num_states(); ++x) {
    if (depth(x) == 2) {
      const std::string n = s.state_name(x);
      EXPECT_TRUE(n == "KLF|G2|KLF_ready" || n == "KLF|KF|KLF_ready" || n == "KRF|G1|KRF_ready" ||
                  n == "KRF|KF|KRF_ready")
          << n;
    }
  }
}

// --- consistency with the downstream follower's H_f ---------------------------

// In every state of S_r || H_f reachable together (the follower's LL, LF and
// timeout interleaved in every order H_f allows), every command S_r enables
// is accepted by H_f. Returns the violations as "command at joint state".
std::vector<std::string> refused_commands(const Automaton& relay, const Automaton& hf) {
  const Composition c = parallel({&relay, &hf});
  std::vector<std::string> out;
  for (StateId j : reachable(c.automaton)) {
    const StateId xr = c.component_states[j * c.num_components + 0];
    const StateId xh = c.component_states[j * c.num_components + 1];
    for (const auto& cmd : kCommands) {
      if (has(relay, xr, cmd) && !has(hf, xh, cmd)) out.push_back(cmd + " at " + c.automaton.state_name(j));
    }
  }
  return out;
}

TEST(RelayConsistency, EveryCommandTheRelayEnablesTheFollowerAccepts) {
  const Automaton sr = relay_supervisor();
  const Automaton hf = downstream_hf();
  const auto v = refused_commands(sr, hf);
  EXPECT_TRUE(v.empty()) << v.size() << ", first: " << v.front();
  const Composition c = parallel({&sr, &hf});
  EXPECT_EQ(c.automaton.num_states(), 168u);
  EXPECT_EQ(c.automaton.num_transitions(), 2413u);
  EXPECT_TRUE(is_trim(c.automaton));  // nonblocking together
  // The same as controllability with the roles swapped: the commands count
  // as uncontrollable, H_f as the specification (the engine's check; the
  // follower's link events are free in a one-state plant).
  const Automaton sr_u = [&] {
    AutomatonBuilder b("S_r", "commands uncontrollable");
    for (EventId e = 0; e < sr.num_events(); ++e) {
      const std::string& n = sr.events().name(e);
      b.add_event(n, sr.events().controllable(e) && n[0] != 'd', 0);
    }
    for (StateId s = 0; s < sr.num_states(); ++s) {
      b.add_state(sr.state_name(s), 0);
      if (sr.marked(s)) b.set_marked(s);
    }
    b.set_initial(sr.initial(), 0);
    for (const Transition& t : sr.transitions()) b.add_transition(t.source, t.event, t.target, 0);
    return b.build();
  }();
  const Automaton free_link = test::yaml(
      "name: F\nstates: [X]\ninitial: X\nmarked: [X]\nevents: {fLL: controllable, fLF: controllable, ftimeout: "
      "controllable}\ntransitions: [X fLL X, X fLF X, X ftimeout X]\n");
  EXPECT_TRUE(check_specification({{&sr_u, &free_link}, {&hf}}).controllable);
}

TEST(RelayConsistency, ALinkThatDoesNotCopyHfSendsWhatTheFollowerRefuses) {
  // The check fails where it should: with a link that takes every command
  // (H_f not copied), the relay repeats ML at the start, which H_f refuses.
  Relay r;
  Automaton receptive = test::yaml(read_text_file(model("relay_plant.yaml")) +
                                       "  - G1 dML G1\n  - G1 dMFR KF\n  - G2 dMR G2\n  - G2 dMFL KF\n",
                                   "relay_plant_receptive.yaml");
  const Automaton sr = supervisor_automaton(synthesize({{&r.own, &receptive}, {&r.spec}}), "S_r'");
  const auto v = refused_commands(sr, downstream_hf());
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v.front(), "dML at G|G1|G_L|G1");
}

// The other way: G_link is an exact shadow of H_f while the follower has not
// lost the relay (no LL), and a conservative one after: H_f is then in the
// state G_link names, or in KF or LOST, which accept every command.
TEST(RelayConsistency, TheLinkIsHfExactlyWithoutLLAndConservativeAfter) {
  const Automaton sr = relay_supervisor();
  const Automaton hf = downstream_hf();
  const auto check = [&](const Automaton& h, bool exact) {
    const Composition c = parallel({&sr, &h});
    int n = 0;
    for (StateId j : reachable(c.automaton)) {
      const std::string link = parts(sr.state_name(c.component_states[j * c.num_components + 0]))[1];
      const std::string hstate = h.state_name(c.component_states[j * c.num_components + 1]);
      if (exact) {
        EXPECT_EQ(hstate, link) << c.automaton.state_name(j);
      } else {
        EXPECT_TRUE(hstate == link || hstate == "KF" || hstate == "LOST") << c.automaton.state_name(j);
      }
      ++n;
    }
    return n;
  };
  EXPECT_EQ(check(relabel(hf, {}, {"fLL"}), true), 63);
  EXPECT_EQ(check(hf, false), 168);
  // And H_f accepts no command G_link refuses, without LL: the link's
  // command language is H_f's message language (H_f without LL, LF, timeout).
  Relay r;
  const Automaton link_commands = relabel(r.link, {}, std::set<std::string>(kReadings.begin(), kReadings.end()));
  const Automaton hf_commands = relabel(hf, {}, {"fLL", "fLF", "ftimeout"});
  for (StateId x = 0; x < link_commands.num_states(); ++x) {
    const StateId y = *hf_commands.find_state(link_commands.state_name(x));
    for (const auto& cmd : kCommands) EXPECT_EQ(has(link_commands, x, cmd), has(hf_commands, y, cmd)) << cmd;
  }
}

}  // namespace
}  // namespace shoal::des
