// The relay role (mission/relay_role.h) over the relay supervisor: its choice
// equals that of the executive's former C++ rule (Executive::drive_followers
// at 9c924bd, written out below as old_drive_followers) on every reachable
// pair of relay state and follower status; a model without an event the role
// needs is an input error naming it; no call allocates.
#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <regex>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "common/input_error.h"
#include "des/model_io.h"
#include "des/synthesis.h"
#include "mission/message_shadow.h"
#include "mission/relay_role.h"
#include "mission/supervisor.h"
#include "support/counting_new.h"

namespace shoal::mission {
namespace {

using Ev = MessageShadow::Event;
using Report = RelayRole::Report;

std::string model(const std::string& name) { return std::string(SHOAL_SOURCE_DIR) + "/models/des/" + name; }

constexpr std::array<Report, 6> kReports{Report::KeepingLeft, Report::KeepingRight, Report::ReadyLeft,
                                         Report::ReadyRight,  Report::Neither,      Report::Done};

struct Models {
  des::Automaton own = des::read_automaton(model("follower_plant.yaml"));
  des::Automaton follower_spec = des::read_automaton(model("follower_spec.yaml"));
  des::Automaton link = des::read_automaton(model("relay_plant.yaml"));
  des::Automaton spec = des::read_automaton(model("relay_spec.yaml"));
  des::SynthesisResult follower = des::synthesize({{&own}, {&follower_spec}});
  des::SynthesisResult relay = des::synthesize({{&own, &link}, {&spec}});
  Supervisor follower_sup{follower, "AUV1"};
  RelayRole role() const { return RelayRole(Supervisor(relay, "AUV1->AUV2"), follower_sup.events(), link); }
};

// --- the former C++ rule -----------------------------------------------------

enum class Mode { G, KLF, KRF, OFA, OA, W, S };

Mode mode_of(const std::string& plant_state) {
  static const std::map<std::string, Mode> m = {{"G", Mode::G},   {"KLF", Mode::KLF}, {"KRF", Mode::KRF},
                                                {"OFA", Mode::OFA}, {"OA", Mode::OA},   {"W", Mode::W},
                                                {"S", Mode::S}};
  return m.at(plant_state);
}

// Executive::drive_followers for one follower whose outbox is empty: its own
// mode, the side it was last told (right_side), the follower's status as
// heard, and the MessageShadow of what it sent. Returns the plan's length
// (the messages in `seq`, sent in that order in the same period).
int old_drive_followers(Mode m, bool right_side, Report heard, const MessageShadow& shadow, std::array<Ev, 2>& seq) {
  if (m == Mode::S) return 0;
  const bool keeping = m == Mode::KLF || m == Mode::KRF;
  const bool right = keeping ? m == Mode::KRF : right_side;
  if (heard == Report::Done) return 0;
  Ev target = right ? Ev::MR : Ev::ML;
  bool again = false;
  if (keeping) {
    if (heard == (right ? Report::KeepingRight : Report::KeepingLeft)) return 0;
    if (heard == (right ? Report::ReadyRight : Report::ReadyLeft)) {
      target = right ? Ev::MFR : Ev::MFL;
      again = true;
    }
  }
  return shadow.plan(target, again, seq);
}

// --- exhaustive comparison ---------------------------------------------------

// Everything the former rule's inputs hold, tracked independently of the
// relay models: the vehicle's own mode (G_f run on its own events), the side
// last told (set by every message it takes, as take_command does), the
// shadow of H_f (run on the commands sent), and whether the follower
// reported done (a done follower stays done).
struct Node {
  RelayRole role;
  des::StateId own;
  bool right = false;
  MessageShadow shadow;
  des::StateId hf;
  int last = Ev::ML;
  bool done = false;
  auto key() const { return std::make_tuple(role.supervisor().state(), own, right, hf, last, done); }
};

TEST(RelayRole, ChoosesWhatTheFormerCRuleChoseOnEveryReachablePair) {
  Models m;
  const des::Automaton& gf = m.own;
  const des::Automaton& hf = m.follower_spec;
  std::vector<Node> nodes{{m.role(), gf.initial(), false, MessageShadow(hf), hf.initial()}};
  std::set<decltype(nodes[0].key())> seen{nodes[0].key()};
  const auto visit = [&](Node n) {
    if (seen.insert(n.key()).second) nodes.push_back(std::move(n));
  };
  int pairs = 0, two_step = 0, none = 0;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const Node node = nodes[k];  // a copy: nodes grows below
    const Mode mode = mode_of(gf.state_name(node.own));
    // The decision, for every status the follower can report here.
    for (Report r : kReports) {
      if (node.done && r != Report::Done) continue;
      std::array<Ev, 2> seq{};
      const int n = old_drive_followers(mode, node.right, r, node.shadow, seq);
      RelayRole role = node.role;
      const std::string at = role.supervisor().state_name() + " reading " + RelayRole::kReadingEvents[int(r)];
      const std::optional<Ev> first = role.decide(r);
      ++pairs;
      if (n == 0) {
        EXPECT_FALSE(first) << at << ": sends " << MessageShadow::kNames[*first] << ", the former rule nothing";
        ++none;
        continue;
      }
      ASSERT_TRUE(first) << at << ": sends nothing, the former rule " << MessageShadow::kNames[seq[0]];
      EXPECT_EQ(*first, seq[0]) << at;
      ASSERT_EQ(role.sent(*first), FireResult::Fired) << at;
      const std::optional<Ev> second = role.next();
      if (n == 2) {
        ++two_step;
        ASSERT_TRUE(second) << at << ": no second command, the former rule sends " << MessageShadow::kNames[seq[1]];
        EXPECT_EQ(*second, seq[1]) << at;
        ASSERT_EQ(role.sent(*second), FireResult::Fired) << at;
        EXPECT_FALSE(role.next()) << at;
      } else {
        EXPECT_FALSE(second) << at << ": a second command " << MessageShadow::kNames[*second];
      }
    }
    // Successors: every own move of G_f, every reading, every enabled command.
    for (des::EventId e : gf.out_events(node.own)) {
      const std::string& name = gf.events().name(e);
      Node next = node;
      ASSERT_EQ(next.role.own(*m.follower_sup.events().find(name)), FireResult::Fired)
          << name << " in " << node.role.supervisor().state_name();
      next.own = gf.successor(node.own, e);
      if (name == "MFL" || name == "ML") next.right = false;
      if (name == "MFR" || name == "MR") next.right = true;
      visit(std::move(next));
    }
    for (Report r : kReports) {
      if (node.done && r != Report::Done) continue;
      Node next = node;
      next.role.read(r);
      next.done = r == Report::Done;
      visit(std::move(next));
    }
    for (Ev c : RelayRole::kRanking) {
      if (!node.role.allowed(c)) continue;
      ASSERT_TRUE(node.shadow.allows(c)) << MessageShadow::kNames[c] << " in " << node.role.supervisor().state_name();
      Node next = node;
      ASSERT_EQ(next.role.sent(c), FireResult::Fired);
      next.shadow.apply(c);
      next.hf = hf.successor(node.hf, *hf.events().find(MessageShadow::kNames[c]));
      next.last = c;
      visit(std::move(next));
    }
  }
  // Every state of the relay supervisor was met, and the tracked inputs
  // split none of them except where the former rule does not look: in KF by
  // the last formation command (MFL or MFR: both are neither ML nor MR, and
  // a formation target is sent again either way), and in END (nothing is
  // sent). So each relay state fixes what the former rule reads.
  std::set<des::StateId> states;
  for (const Node& n : nodes) {
    states.insert(n.role.supervisor().state());
    const std::string name = n.role.supervisor().state_name();
    const std::string link = name.substr(name.find('|') + 1, name.rfind('|') - name.find('|') - 1);
    const std::string spec = name.substr(name.rfind('|') + 1);
    EXPECT_EQ(hf.state_name(n.hf), link) << name;
    if (spec == "END") continue;
    EXPECT_FALSE(n.done) << name;
    EXPECT_EQ(n.right, spec.back() == 'R' || spec.rfind("KRF", 0) == 0) << name;
    if (link == "G1") {
      EXPECT_EQ(n.last, Ev::ML) << name;
    }
    if (link == "G2") {
      EXPECT_EQ(n.last, Ev::MR) << name;
    }
    if (link == "KF") {
      EXPECT_TRUE(n.last == Ev::MFL || n.last == Ev::MFR) << name;
    }
  }
  EXPECT_EQ(states.size(), 63u);
  EXPECT_EQ(states.size(), nodes.front().role.supervisor().num_states());
  // The two-message plans: keeping left, the follower gathered for left but
  // last told MR (three relay states: hold, ready, other), and the mirror.
  EXPECT_EQ(two_step, 6);
  EXPECT_GT(none, 0);
  RecordProperty("input_combinations", static_cast<int>(nodes.size()));
  RecordProperty("pairs_compared", pairs);
}

// --- the ranking, and a run through the default scenario ------------------------

TEST(RelayRole, RanksTheFormationCommandFirst) {
  Models m;
  RelayRole role = m.role();
  const auto own = [&](const char* e) { ASSERT_EQ(role.own(*m.follower_sup.events().find(e)), FireResult::Fired) << e; };
  // Keeping left, its follower told MFL, then back in G after its own detour.
  own("MFL");
  ASSERT_EQ(role.decide(Report::ReadyLeft), Ev::MFL);
  role.sent(Ev::MFL);
  role.read(Report::ReadyLeft);
  EXPECT_EQ(role.supervisor().state_name(), "KLF|KF|KLF_ready");
  EXPECT_TRUE(role.allowed(Ev::MFL));
  EXPECT_TRUE(role.allowed(Ev::ML));  // phi enables both
  EXPECT_FALSE(role.allowed(Ev::MFR));
  EXPECT_FALSE(role.allowed(Ev::MR));
  EXPECT_EQ(role.next(), Ev::MFL);  // the ranking: the formation
}

TEST(RelayRole, TheDefaultScenarioSeenByAUV1) {
  // AUV1 follows AUV0 and leads AUV2 (sim/mission.cpp's chain). Each step: an
  // own event of AUV1 (or none), AUV2's status, and what AUV1 sends.
  Models m;
  RelayRole role = m.role();
  struct Step {
    const char* own;  // nullptr: none
    Report heard;
    std::vector<Ev> sends;
  };
  const std::vector<Step> steps = {
      {nullptr, Report::Neither, {}},            // start: AUV2 gathers for left already (G1)
      {"MFL", Report::Neither, {}},              // AUV1 keeps left; AUV2 not yet gathered
      {nullptr, Report::ReadyLeft, {Ev::MFL}},   // AUV2 gathered: make the formation
      {nullptr, Report::KeepingLeft, {}},        // both keep left
      {"OD", Report::KeepingLeft, {Ev::ML}},     // AUV1's own detour: AUV2 must gather
      {"MR", Report::Neither, {Ev::MR}},         // AUV0 re-forms right during AUV1's detour
      {"FSD", Report::Neither, {}},              // AUV1 back in G (for right), AUV2 told already
      {"MFR", Report::ReadyRight, {Ev::MFR}},    // AUV0 makes the right formation: so does AUV1
      {nullptr, Report::KeepingRight, {}},
      {"BR", Report::KeepingRight, {Ev::MR}},    // AUV1's border: it gathers, so does AUV2
      {"ML", Report::KeepingRight, {Ev::ML}},    // AUV0 gathers for the next lane, on the left
      {"MFL", Report::ReadyRight, {}},           // AUV0's formation; AUV2's report predates ML: wait
      {nullptr, Report::ReadyLeft, {Ev::MFL}},
      {"LL", Report::KeepingLeft, {Ev::ML}},     // AUV1 loses AUV0: waits, AUV2 gathers
      {"timeout", Report::Neither, {}},          // AUV1 surfaces: nothing more
      {nullptr, Report::ReadyLeft, {}},
  };
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& s = steps[i];
    if (s.own) {
      ASSERT_EQ(role.own(*m.follower_sup.events().find(s.own)), FireResult::Fired) << "step " << i;
    }
    std::vector<Ev> sent;
    for (std::optional<Ev> c = role.decide(s.heard); c && sent.size() < 3; c = role.next()) {
      sent.push_back(*c);
      ASSERT_EQ(role.sent(*c), FireResult::Fired);
    }
    EXPECT_EQ(sent, s.sends) << "step " << i << " in " << role.supervisor().state_name();
  }
  EXPECT_EQ(role.supervisor().state_name(), "S|G1|END");
  // From G1 the right formation needs MR first, in the same period.
  RelayRole r2 = m.role();
  ASSERT_EQ(r2.own(*m.follower_sup.events().find("MR")), FireResult::Fired);
  ASSERT_EQ(r2.own(*m.follower_sup.events().find("MFR")), FireResult::Fired);
  ASSERT_EQ(r2.decide(Report::ReadyRight), Ev::MR);
  r2.sent(Ev::MR);
  EXPECT_EQ(r2.next(), Ev::MFR);
}

// --- binding ----------------------------------------------------------------------

// Copies of the relay models in a temporary folder, with `from` renamed `to`
// in both files.
struct RenamedCopy {
  std::filesystem::path dir;
  des::Automaton link, spec;
  RenamedCopy(const std::string& from, const std::string& to) {
    dir = std::filesystem::temp_directory_path() /
          ("shoal_relay_" + from + "_" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(dir);
    for (const char* f : {"relay_plant.yaml", "relay_spec.yaml"}) {
      std::ofstream(dir / f) << std::regex_replace(des::read_text_file(model(f)), std::regex("\\b" + from + "\\b"), to);
    }
    link = des::read_automaton((dir / "relay_plant.yaml").string());
    spec = des::read_automaton((dir / "relay_spec.yaml").string());
  }
  ~RenamedCopy() { std::filesystem::remove_all(dir); }
};

TEST(RelayRole, AModelWithoutAnEventItNeedsIsAnInputErrorNamingIt) {
  Models m;
  for (const std::string event : {"dMFL", "dMR", "fReadyL", "fDone"}) {
    RenamedCopy copy(event, event + "x");
    const des::SynthesisResult r = des::synthesize({{&m.own, &copy.link}, {&copy.spec}});
    try {
      RelayRole role(Supervisor(r, "AUV1->AUV2"), m.follower_sup.events(), copy.link);
      ADD_FAILURE() << "no error without " << event;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), (copy.dir / "relay_plant.yaml").string());
      EXPECT_NE(e.problem().find("no event '" + event + "'"), std::string::npos) << e.problem();
    }
  }
  // An own event of the follower supervisor that the relay models lack.
  des::Alphabet own = m.follower_sup.events();
  own.add("surface_now", false);
  try {
    RelayRole role(Supervisor(m.relay, "AUV1->AUV2"), own, m.link);
    ADD_FAILURE() << "no error without surface_now";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), model("relay_plant.yaml"));
    EXPECT_NE(e.problem().find("no event 'surface_now'"), std::string::npos) << e.problem();
  }
}

TEST(RelayRole, ACommandDeclaredUncontrollableIsAnInputError) {
  Models m;
  std::string text = des::read_text_file(model("relay_plant.yaml"));
  const std::string decl = "  dML: controllable";
  text.replace(text.find(decl), decl.size(), "  dML: uncontrollable");
  const des::Automaton link = des::parse_yaml(text, "relay_plant_dML_uncontrollable.yaml");
  // The engine synthesizes a supervisor for it (one that prunes every state
  // where the specification forbids dML): the role refuses it.
  const des::SynthesisResult r = des::synthesize({{&m.own, &link}, {&m.spec}});
  ASSERT_FALSE(r.empty());
  try {
    RelayRole role(Supervisor(r, "AUV1->AUV2"), m.follower_sup.events(), link);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("'dML' uncontrollable"), std::string::npos) << e.problem();
  }
}

// --- no allocation in the loop -----------------------------------------------------

TEST(RelayRole, NoCallAllocates) {
  Models m;
  RelayRole role = m.role();
  const des::Automaton& gf = m.own;
  std::vector<des::EventId> own_id(gf.num_events());
  for (des::EventId e = 0; e < gf.num_events(); ++e) own_id[e] = *m.follower_sup.events().find(gf.events().name(e));
  std::minstd_rand rng(7);
  des::StateId x = gf.initial();
  int commands = 0;
  const long before = test::allocation_count();
  for (int step = 0; step < 20000; ++step) {
    const auto ev = gf.out_events(x);
    if (!ev.empty() && rng() % 4 == 0) {
      const des::EventId e = ev[rng() % ev.size()];
      if (gf.events().name(e) == "timeout") continue;  // surfacing would end the walk
      if (role.own(own_id[e]) != FireResult::Fired) break;
      x = gf.successor(x, e);
    }
    const Report r = kReports[rng() % 5];  // never Done: it would end the walk
    for (std::optional<Ev> c = role.decide(r); c; c = role.next()) {
      role.sent(*c);
      ++commands;
    }
  }
  const long after = test::allocation_count();
  EXPECT_EQ(after - before, 0);
  EXPECT_GT(commands, 1000);
}

}  // namespace
}  // namespace shoal::mission
