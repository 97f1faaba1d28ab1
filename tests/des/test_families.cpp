// The generated families against libFAUDES' measurements: exact plant,
// plant || specs and supervisor sizes, so benchmark timings compare identical
// problems.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "des/families.h"
#include "des/operations.h"
#include "des/synthesis.h"
#include "des/test_util.h"

namespace shoal::des {
namespace {

// One row of shared/reference/des/bench/libfaudes-supcon-measured.csv. The
// K columns there are plant || specs, except for the philosophers, where
// libFAUDES was handed the one-state spec itself (plant || spec would be the
// plant: 3^N states, not 1).
struct Row {
  const char* spec;   // family_by_name
  const char* label;  // the CSV's
  std::uint64_t plant_states, plant_trans, k_states, k_trans, sup_states, sup_trans;
  bool sup_unmeasured = false;  // libFAUDES timed out: sup_* are ours, not the CSV's
};

// Without it gtest (and ctest's test list) shows a row as raw bytes.
void PrintTo(const Row& row, std::ostream* os) { *os << row.spec; }

// The members small enough for a test run of about a second in Release.
constexpr Row kRows[] = {
    {"philosophers:6", "own_philosophers_N6", 729, 3402, 1, 18, 727, 3390},
    {"philosophers:8", "own_philosophers_N8", 6561, 40824, 1, 24, 6559, 40808},
    {"philosophers:10", "own_philosophers_N10", 59049, 459270, 1, 30, 59047, 459250},
    {"serialline:4:1", "own_serialline_N4_K1", 16, 64, 128, 320, 54, 120},
    {"serialline:6:1", "own_serialline_N6_K1", 64, 384, 2048, 7168, 486, 1512},
    {"serialline:8:1", "own_serialline_N8_K1", 256, 2048, 32768, 147456, 4374, 17496},
    {"serialline:9:1", "own_serialline_N9_K1", 512, 4608, 131072, 655360, 13122, 58320},
    {"serialline:4:3", "own_serialline_N4_K3", 16, 64, 1024, 3328, 686, 2184},
    {"serialline:5:3", "own_serialline_N5_K3", 32, 160, 8192, 32768, 4802, 18816},
    {"serialline:6:3", "own_serialline_N6_K3", 64, 384, 65536, 311296, 33614, 156408},
    {"serialline_bd:3:2", "own_serialline_bd_N3_K2", 27, 108, 243, 864, 147, 493},
    {"serialline_bd:4:2", "own_serialline_bd_N4_K2", 81, 432, 2187, 10206, 1029, 4501},
    {"serialline_bd:5:2", "own_serialline_bd_N5_K2", 243, 1620, 19683, 113724, 7203, 38857},
    {"serialline_bd:6:2", "own_serialline_bd_N6_K2", 729, 5832, 177147, 1220346, 50421, 323449},
    {"cmt:1:1", "own_cmt_n1_k1", 25, 70, 18, 38, 6, 9},
    {"cmt:2:1", "own_cmt_n2_k1", 100, 320, 88, 252, 38, 105},
    {"cmt:3:1", "own_cmt_n3_k1", 225, 750, 207, 644, 195, 595},
    {"cmt:4:1", "own_cmt_n4_k1", 400, 1360, 375, 1214, 362, 1159},
    {"cmt:5:1", "own_cmt_n5_k1", 625, 2150, 595, 1968, 579, 1895},
    {"cmt:6:1", "own_cmt_n6_k1", 900, 3120, 864, 2900, 842, 2806},
    {"cmt:8:1", "own_cmt_n8_k1", 1600, 5600, 1553, 5306, 1525, 5183},
    {"cmt:10:1", "own_cmt_n10_k1", 2500, 8800, 2441, 8430, 2409, 8283},
    {"cmt:1:2", "own_cmt_n1_k2", 225, 1050, 77, 216, 15, 33},
    {"cmt:2:2", "own_cmt_n2_k2", 3025, 17600, 1925, 8880, 384, 1794},
    {"cmt:3:2", "own_cmt_n3_k2", 14400, 90000, 10559, 57165, 8612, 44828},
    {"cmt:4:2", "own_cmt_n4_k2", 44100, 285600, 34585, 202218, 30449, 173913},
    {"cmt:5:2", "own_cmt_n5_k2", 105625, 698750, 87500, 533851, 79177, 472788},
    {"cmt:1:3", "own_cmt_n1_k3", 1225, 7350, 204, 642, 29, 78},
    {"cmt:2:3", "own_cmt_n2_k3", 48400, 387200, 19752, 111742, 2238, 13548},
};

// The rest of the own_* rows: 1-5 s each and up to 0.5 GB, too much for every
// test run; they pass, run them with --gtest_also_run_disabled_tests. The two
// rows libFAUDES did not finish in 60 s (exit 124) have no measured
// supervisor; theirs here are the closed forms (3^12 - 2 and 2 * 7^7), marked
// `sup_unmeasured`.
constexpr Row kLargeRows[] = {
    {"philosophers:11", "own_philosophers_N11", 177147, 1515591, 1, 33, 177145, 1515569},
    {"philosophers:12", "own_philosophers_N12", 531441, 4960116, 1, 36, 531439, 4960092, true},
    {"serialline:10:1", "own_serialline_N10_K1", 1024, 10240, 524288, 2883584, 39366, 192456},
    {"serialline:11:1", "own_serialline_N11_K1", 2048, 22528, 2097152, 12582912, 118098, 629856},
    {"serialline:7:3", "own_serialline_N7_K3", 128, 896, 524288, 2883584, 235298, 1267728},
    {"serialline:8:3", "own_serialline_N8_K3", 256, 2048, 4194304, 26214400, 1647086, 10084200, true},
    {"serialline_bd:7:2", "own_serialline_bd_N7_K2", 2187, 20412, 1594323, 12754584, 352947, 2624293},
    {"cmt:3:3", "own_cmt_n3_k3", 462400, 4080000, 242401, 1717711, 164361, 1105375},
};

std::vector<const Automaton*> pointers(const std::vector<Automaton>& v) {
  std::vector<const Automaton*> p;
  for (const Automaton& a : v) p.push_back(&a);
  return p;
}

class LibfaudesRow : public testing::TestWithParam<Row> {};

TEST_P(LibfaudesRow, PlantKAndSupervisorSizesAreLibfaudes) {
  const Row& row = GetParam();
  std::optional<Family> f = family_by_name(row.spec);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->name, row.spec);

  Composition plant = parallel(pointers(f->plants));
  EXPECT_EQ(plant.automaton.num_states(), row.plant_states);
  EXPECT_EQ(plant.automaton.num_transitions(), row.plant_trans);

  SynthesisResult r = synthesize(f->input());
  if (std::string_view(row.spec).starts_with("philosophers")) {
    ASSERT_EQ(f->specs.size(), 1u);
    EXPECT_EQ(f->specs[0].num_states(), row.k_states);
    EXPECT_EQ(f->specs[0].num_transitions(), row.k_trans);
    EXPECT_EQ(r.stats.product_states, row.plant_states);  // the spec permits everything
  } else {
    EXPECT_EQ(r.stats.product_states, row.k_states);
    EXPECT_EQ(r.stats.product_transitions, row.k_trans);
  }
  EXPECT_EQ(r.stats.supervisor_states, row.sup_states);
  EXPECT_EQ(r.stats.supervisor_transitions, row.sup_trans);
}

std::string row_name(const testing::TestParamInfo<Row>& info) { return info.param.label; }

INSTANTIATE_TEST_SUITE_P(Families, LibfaudesRow, testing::ValuesIn(kRows), row_name);
INSTANTIATE_TEST_SUITE_P(DISABLED_Large, LibfaudesRow, testing::ValuesIn(kLargeRows), row_name);

// The numbers above are copied from the CSV; this catches a slip in copying.
TEST(LibfaudesCsv, TheTableAboveIsTheMeasuredCsv) {
  const std::string path = test::shared_dir() + "/reference/des/bench/libfaudes-supcon-measured.csv";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path << " missing";  // reference data the run needs (../shared)
  std::map<std::string, std::vector<std::string>> csv;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells(1);
    for (char ch : line) {
      if (ch == ',') cells.emplace_back();
      else cells.back() += ch;
    }
    csv[cells[0]] = cells;
  }
  std::vector<Row> rows(std::begin(kRows), std::end(kRows));
  rows.insert(rows.end(), std::begin(kLargeRows), std::end(kLargeRows));
  for (const Row& row : rows) {
    auto it = csv.find(row.label);
    ASSERT_NE(it, csv.end()) << row.label;
    std::vector<std::string> c = it->second;
    ASSERT_GE(c.size(), 7u) << row.label;
    c.resize(std::max<std::size_t>(c.size(), 10));  // a timed-out row ends early
    EXPECT_EQ(c[2], std::to_string(row.plant_states)) << row.label;
    EXPECT_EQ(c[3], std::to_string(row.plant_trans)) << row.label;
    EXPECT_EQ(c[5], std::to_string(row.k_states)) << row.label;
    EXPECT_EQ(c[6], std::to_string(row.k_trans)) << row.label;
    EXPECT_EQ(c[1], row.sup_unmeasured ? "124" : "0") << row.label;
    if (row.sup_unmeasured) continue;
    EXPECT_EQ(c[8], std::to_string(row.sup_states)) << row.label;
    EXPECT_EQ(c[9], std::to_string(row.sup_trans)) << row.label;
  }
}

// The README's figures for the textbook instances the families generalize.
TEST(Families, SmallestMembersAreTheClassicModels) {
  Family ph5 = dining_philosophers(5);  // bench/classic/ph5: 243 plant states, 3^5 - 2 supervisor
  EXPECT_EQ(ph5.plants.size(), 10u);
  EXPECT_EQ(parallel(pointers(ph5.plants)).automaton.num_states(), 243u);
  EXPECT_EQ(synthesize(ph5.input()).stats.supervisor_states, 241u);

  Family cmt = cat_mouse_tower(1, 1);  // bench/classic/cmt_1_1: 10 room plants, 5 exclusion specs
  EXPECT_EQ(cmt.plants.size(), 10u);
  EXPECT_EQ(cmt.specs.size(), 5u);
  for (const Automaton& a : cmt.plants) EXPECT_EQ(a.num_states(), 2u) << a.name();
  for (const Automaton& a : cmt.specs) EXPECT_EQ(a.num_states(), 3u) << a.name();
}

// Plant sizes the constructions imply, beyond the measured rows: 3^N
// philosophers' states, 2^N and 3^N machines, multisets of k positions among
// 5n rooms per kind of animal.
TEST(Families, PlantSizesFollowTheirFormulas) {
  EXPECT_EQ(parallel(pointers(dining_philosophers(3).plants)).automaton.num_states(), 27u);
  EXPECT_EQ(parallel(pointers(serial_line(7, 2).plants)).automaton.num_states(), 128u);
  EXPECT_EQ(parallel(pointers(serial_line_breakdown(6, 4).plants)).automaton.num_states(), 729u);
  // C(5n + k - 1, k) squared: n = 3, k = 2 gives C(16, 2)^2 = 120^2.
  EXPECT_EQ(parallel(pointers(cat_mouse_tower(3, 2).plants)).automaton.num_states(), 14400u);
  // Supervisors the buffer structure forces: per buffer, the pairs (upstream
  // machine, content) that cannot overflow: 2 (2K + 1)^(N-1) without
  // breakdowns, 3 (3K + 1)^(N-1) with (a broken machine still counts as holding
  // its part, since it is reached only from working).
  EXPECT_EQ(synthesize(serial_line(3, 5).input()).stats.supervisor_states, 2u * 11 * 11);
  EXPECT_EQ(synthesize(serial_line_breakdown(3, 3).input()).stats.supervisor_states, 3u * 10 * 10);
}

TEST(Families, EventNamesDoNotCollideAcrossFamilies) {
  std::map<std::string, std::string> owner;
  for (const char* spec : {"philosophers:3", "serialline:3:1", "serialline_bd:3:1", "cmt:2:1", "random:1:3:3:3"}) {
    Family f = *family_by_name(spec);
    std::set<std::string> mine;
    for (const auto* group : {&f.plants, &f.specs}) {
      for (const Automaton& a : *group) {
        for (EventId e = 0; e < a.num_events(); ++e) mine.insert(a.events().name(e));
      }
    }
    for (const std::string& e : mine) {
      auto [it, fresh] = owner.emplace(e, spec);
      EXPECT_TRUE(fresh) << e << " in " << spec << " and " << it->second;
    }
  }
}

// ---------------------------------------------------------------------- random

std::string dump(const Family& f) {
  std::ostringstream out;
  for (const auto* group : {&f.plants, &f.specs}) {
    for (const Automaton& a : *group) {
      out << a.name() << " init " << a.initial() << '\n';
      for (EventId e = 0; e < a.num_events(); ++e) {
        out << a.events().name(e) << (a.events().controllable(e) ? " c" : " u") << '\n';
      }
      for (StateId s = 0; s < a.num_states(); ++s) out << (a.marked(s) ? 'm' : '.');
      out << '\n';
      for (const Transition& t : a.transitions()) out << t.source << ' ' << t.event << ' ' << t.target << '\n';
    }
  }
  return out.str();
}

TEST(RandomFamily, SameSeedSameProblem) {
  EXPECT_EQ(dump(random_family(42, 4, 6, 5, 2, 3)), dump(random_family(42, 4, 6, 5, 2, 3)));
  EXPECT_EQ(dump(random_family(7, 3, 4, 4)), dump(*family_by_name("random:7:3:4:4")));
}

TEST(RandomFamily, DifferentSeedsDiffer) {
  const std::string a = dump(random_family(1, 4, 6, 5, 2, 3));
  for (std::uint64_t seed : {2ull, 3ull, 1000ull, ~0ull}) {
    EXPECT_NE(a, dump(random_family(seed, 4, 6, 5, 2, 3))) << seed;
  }
}

TEST(RandomFamily, SizesAreAsRequestedAndComponentsAreTrim) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Family f = random_family(seed, 5, 7, 4, 3, 5);
    ASSERT_EQ(f.plants.size(), 5u);
    ASSERT_EQ(f.specs.size(), 3u);
    for (const Automaton& a : f.plants) {
      EXPECT_EQ(a.num_states(), 7u);
      EXPECT_EQ(a.num_events(), 4u);
      EXPECT_TRUE(is_trim(a)) << a.name();
    }
    for (const Automaton& a : f.specs) {
      EXPECT_EQ(a.num_states(), 5u);
      EXPECT_EQ(a.num_events(), 4u);  // the plants have at least 4 events in all
      EXPECT_TRUE(is_trim(a)) << a.name();
    }
    // A valid synthesis input: specs use plant events, one status per event.
    EXPECT_NO_THROW(synthesize(f.input()));
  }
}

// Not a degenerate generator: some seeds give real supervisors, and some
// lose states to uncontrollable events or blocking on the way.
TEST(RandomFamily, SupervisorsAreNontrivialForSomeSeeds) {
  int nonempty = 0, pruned = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    SynthesisResult r = synthesize(random_family(seed, 4, 6, 5, 1, 3).input());
    nonempty += r.stats.supervisor_states > 1;
    pruned += r.stats.supervisor_states > 1 && r.stats.supervisor_states < r.stats.product_states;
  }
  EXPECT_GE(nonempty, 5);
  EXPECT_GE(pruned, 1);
}

TEST(RandomFamily, ComponentsShareEvents) {
  Family f = random_family(5, 6, 5, 6, 0);
  std::map<std::string, int> users;
  for (const Automaton& a : f.plants) {
    for (EventId e = 0; e < a.num_events(); ++e) ++users[a.events().name(e)];
  }
  int shared = 0;
  for (const auto& [name, n] : users) shared += n > 1;
  EXPECT_GT(shared, 0);
}

// ---------------------------------------------------------------------- names

TEST(FamilyByName, UnknownOrMalformedIsNullopt) {
  for (const char* spec : {"", "philosophers", "philosophers:", "philosophers:6:1", "philosophers:x",
                           "serialline:4", "cmt:2:2:2", "random", "random:1:2:3", "random:x:1:1:1",
                           "random:1:1:1:1:1:1:1", "hanoi:3", "cmt:2:2 "}) {
    EXPECT_FALSE(family_by_name(spec)) << '"' << spec << '"';
  }
}

TEST(FamilyByName, OutOfRangeThrowsWithAReason) {
  EXPECT_THROW(family_by_name("philosophers:1"), std::invalid_argument);
  EXPECT_THROW(family_by_name("serialline:1:1"), std::invalid_argument);
  EXPECT_THROW(family_by_name("serialline_bd:3:0"), std::invalid_argument);
  EXPECT_THROW(family_by_name("cmt:0:1"), std::invalid_argument);
  EXPECT_THROW(family_by_name("random:1:0:3:3"), std::invalid_argument);
}

TEST(FamilyByName, EveryFamilyNameRoundTrips) {
  for (const char* spec : {"philosophers:4", "serialline:3:2", "serialline_bd:3:2", "cmt:2:1",
                           "random:9:2:3:4:1:2"}) {
    std::optional<Family> f = family_by_name(spec);
    ASSERT_TRUE(f) << spec;
    EXPECT_EQ(f->name, spec);
    EXPECT_EQ(dump(*family_by_name(f->name)), dump(*f));
  }
  EXPECT_EQ(family_by_name("random:9:2:3:4")->name, "random:9:2:3:4:1:3");
}

}  // namespace
}  // namespace shoal::des
