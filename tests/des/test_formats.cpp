// Readers and writers of the file formats: round trips on the project's
// models and the reference data, conversions, the Supremica benchmark set,
// malformed inputs (every error names file and line), and robustness
// against arbitrary bytes.
#include <algorithm>
#include <filesystem>
#include <functional>
#include <random>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "des/formats.h"
#include "common/input_error.h"
#include "des/model_io.h"

namespace shoal::des {
namespace {

namespace fs = std::filesystem;

const std::string kShared = SHOAL_SHARED_DIR;
const std::string kSource = SHOAL_SOURCE_DIR;

std::vector<std::string> files_under(const std::string& dir, const std::string& ext) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> model_files() { return files_under(kSource + "/models/des", ".yaml"); }
std::vector<std::string> gen_files() { return files_under(kShared + "/reference/des", ".gen"); }

// Same automaton: names, order of states and events, transitions, marking, initial.
::testing::AssertionResult identical(const Automaton& a, const Automaton& b, bool with_name = true) {
  if (with_name && a.name() != b.name()) return ::testing::AssertionFailure() << "name '" << a.name() << "' vs '" << b.name() << "'";
  if (a.num_states() != b.num_states()) return ::testing::AssertionFailure() << a.num_states() << " vs " << b.num_states() << " states";
  for (StateId s = 0; s < a.num_states(); ++s) {
    if (a.state_name(s) != b.state_name(s)) return ::testing::AssertionFailure() << "state " << s << ": '" << a.state_name(s) << "' vs '" << b.state_name(s) << "'";
    if (a.marked(s) != b.marked(s)) return ::testing::AssertionFailure() << "marking of '" << a.state_name(s) << "'";
  }
  if (a.initial() != b.initial()) return ::testing::AssertionFailure() << "initial state";
  if (a.num_events() != b.num_events()) return ::testing::AssertionFailure() << a.num_events() << " vs " << b.num_events() << " events";
  for (EventId e = 0; e < a.num_events(); ++e) {
    if (a.events().name(e) != b.events().name(e)) return ::testing::AssertionFailure() << "event " << e << ": '" << a.events().name(e) << "' vs '" << b.events().name(e) << "'";
    if (a.events().controllable(e) != b.events().controllable(e)) return ::testing::AssertionFailure() << "controllability of '" << a.events().name(e) << "'";
  }
  if (a.transitions() != b.transitions()) return ::testing::AssertionFailure() << "transitions differ";
  return ::testing::AssertionSuccess();
}

// Same automaton up to the numbering of states and events.
::testing::AssertionResult same_by_names(const Automaton& a, const Automaton& b) {
  auto states = [](const Automaton& x) {
    std::set<std::pair<std::string, bool>> s;
    for (StateId i = 0; i < x.num_states(); ++i) s.emplace(x.state_name(i), x.marked(i));
    return s;
  };
  auto events = [](const Automaton& x) {
    std::set<std::pair<std::string, bool>> s;
    for (EventId e = 0; e < x.num_events(); ++e) s.emplace(x.events().name(e), x.events().controllable(e));
    return s;
  };
  auto transitions = [](const Automaton& x) {
    std::set<std::tuple<std::string, std::string, std::string>> s;
    for (const Transition& t : x.transitions()) s.emplace(x.state_name(t.source), x.events().name(t.event), x.state_name(t.target));
    return s;
  };
  if (states(a) != states(b)) return ::testing::AssertionFailure() << "states or marking differ";
  if (events(a) != events(b)) return ::testing::AssertionFailure() << "events or controllability differ";
  if (a.empty() != b.empty() || (!a.empty() && a.state_name(a.initial()) != b.state_name(b.initial())))
    return ::testing::AssertionFailure() << "initial state differs";
  if (transitions(a) != transitions(b)) return ::testing::AssertionFailure() << "transitions differ";
  return ::testing::AssertionSuccess();
}

bool all_events_used(const Automaton& a) {
  std::vector<bool> used(a.num_events());
  for (const Transition& t : a.transitions()) used[t.event] = true;
  return std::all_of(used.begin(), used.end(), [](bool u) { return u; });
}

// The message of the InputError `f` throws, or a marker if it throws none.
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// --- round trips -------------------------------------------------------------

// .fsm fixes the initial state first and events in order of first use, so a
// round trip keeps names, not numbering; a second round trip is exact.
void expect_fsm_round_trip(const Automaton& a, const std::string& what) {
  const std::string text = write_fsm(a);
  const Automaton b = parse_fsm(text, "rt.fsm");
  EXPECT_TRUE(same_by_names(a, b)) << what;
  EXPECT_EQ(write_fsm(b), text) << what;
  EXPECT_TRUE(identical(parse_fsm(write_fsm(b), "rt.fsm"), b)) << what;
}

TEST(RoundTrip, ProjectModelsInEveryWritableFormat) {
  const auto files = model_files();
  ASSERT_GE(files.size(), 5u);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const Automaton a = parse_yaml(read_text_file(f), f);
    EXPECT_TRUE(identical(a, parse_yaml(write_yaml(a), "rt.yaml")));
    EXPECT_TRUE(identical(a, parse_gen(write_gen(a), "rt.gen")));
    if (all_events_used(a)) expect_fsm_round_trip(a, f);
  }
}

TEST(RoundTrip, EveryReferenceGenFile) {
  const auto files = gen_files();
  ASSERT_EQ(files.size(), 103u);
  int fsm_round_trips = 0;
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const Automaton a = parse_gen(read_text_file(f), f);
    EXPECT_GT(a.num_states(), 0u);
    EXPECT_TRUE(identical(a, parse_gen(write_gen(a), "rt.gen")));
    EXPECT_TRUE(identical(a, parse_yaml(write_yaml(a), "rt.yaml")));
    if (all_events_used(a)) {
      expect_fsm_round_trip(a, f);
      ++fsm_round_trips;
    } else {
      EXPECT_TRUE(contains(error_of([&] { write_fsm(a); }), "cannot represent"));
    }
  }
  EXPECT_GT(fsm_round_trips, 90);
}

TEST(RoundTrip, GenToYamlToFsmToGen) {
  int converted = 0;
  for (const std::string& f : gen_files()) {
    SCOPED_TRACE(f);
    const Automaton a = parse_gen(read_text_file(f), f);
    if (!all_events_used(a)) continue;
    const Automaton y = parse_yaml(write_yaml(a), "c.yaml");
    const Automaton m = parse_fsm(write_fsm(y), "c.fsm");
    const Automaton g = parse_gen(write_gen(m), "c.gen");
    EXPECT_TRUE(same_by_names(a, g));
    EXPECT_TRUE(identical(m, g));
    ++converted;
  }
  EXPECT_GT(converted, 90);
}

TEST(RoundTrip, EmptyGenerator) {
  const Automaton e = parse_yaml("states: []\nevents: {}\n", "e.yaml");
  ASSERT_TRUE(e.empty());
  EXPECT_TRUE(identical(e, parse_gen(write_gen(e), "e.gen")));
  EXPECT_TRUE(identical(parse_fsm(write_fsm(e), "e.fsm"), e, false));
}

// --- .gen --------------------------------------------------------------------

const std::string kRef = kShared + "/reference/des/libfaudes-examples/";

TEST(Gen, StatesDeclaredByTransitionsAndEventFlags) {
  // syn_5_planta: no <States>; "f +o+" and "r" are uncontrollable.
  const Automaton a = parse_gen(read_text_file(kRef + "syn_5_planta.gen"), "syn_5_planta.gen");
  EXPECT_EQ(a.name(), "process and transport");
  ASSERT_EQ(a.num_states(), 5u);
  const char* order[] = {"F1", "F2", "F3", "P2", "P1"};
  for (StateId s = 0; s < 5; ++s) EXPECT_EQ(a.state_name(s), order[s]);
  EXPECT_EQ(a.state_name(a.initial()), "F1");
  EXPECT_FALSE(a.events().controllable(*a.events().find("f")));
  EXPECT_FALSE(a.events().controllable(*a.events().find("r")));
  EXPECT_TRUE(a.events().controllable(*a.events().find("a")));
}

TEST(Gen, IndexSuffixAndLowercaseFlag) {
  // "s0#1": state s0 with index 1; "uc +c+": explicitly uncontrollable.
  const Automaton b = parse_gen(read_text_file(kRef + "syn_5_plantb.gen"), "syn_5_plantb.gen");
  EXPECT_EQ(b.name(), "Plant B");
  EXPECT_EQ(b.state_name(0), "s0");
  EXPECT_EQ(b.state_name(4), "s8");
  const Automaton c = parse_gen(read_text_file(kRef + "syn_2_ctrlpfx.gen"), "syn_2_ctrlpfx.gen");
  EXPECT_TRUE(c.events().controllable(*c.events().find("c")));
  EXPECT_FALSE(c.events().controllable(*c.events().find("uc")));
  // "s14 uc 15": the bare 15 is the 15th state's index, i.e. s15.
  EXPECT_EQ(c.successor(*c.find_state("s14"), *c.events().find("uc")), *c.find_state("s15"));
}

TEST(Gen, ConsecutiveRangesAndIntegerStates) {
  const Automaton a = parse_gen(read_text_file(kRef + "syn_lplace2.gen"), "syn_lplace2.gen");
  EXPECT_EQ(a.name(), "plant component place 2");
  ASSERT_EQ(a.num_states(), 7u);
  EXPECT_EQ(a.state_name(6), "7");
  const Automaton sup = parse_gen(read_text_file(kShared + "/reference/des/bench/classic/small_factory_SUPER_libfaudes.gen"), "s.gen");
  EXPECT_EQ(sup.name(), "SupCon((MACH1||MACH2),(BUFSPEC||BRSPEC))");
  EXPECT_EQ(sup.num_states(), 12u);
  EXPECT_EQ(sup.num_transitions(), 24u);
  EXPECT_EQ(sup.state_name(4), "6");  // libFAUDES' indices become the names
}

TEST(Gen, TokenVarietyOnOneLine) {
  const std::string text =
      "<?xml version=\"1.0\"?>\n"
      "<!-- libFAUDES ignores XML comments -->\n"
      "<Generator ftype=\"Generator\"> 'quoted name' % a comment\n"
      "<Alphabet> a +CO+ \"b c\" b +o+ <Attr> x <Deep> y </Deep> </Attr> </Alphabet>\n"
      "<States> <Consecutive> 1 3 </Consecutive> 9 </States>\n"
      "<TransRel> 1 a 2 +x+ 2 b 3 <A/> 3 \"b c\" 9 9 a &#x31; </TransRel>\n"
      "<InitStates> 1 </InitStates> <MarkedStates> 3 9 </MarkedStates>\n"
      "<GlobalStuff> whatever </GlobalStuff>\n"
      "</Generator>\n";
  const std::string err = error_of([&] { parse_gen(text, "t.gen"); });
  // "&#x31;" is no entity libFAUDES decodes, so it is an (undeclared) name.
  EXPECT_TRUE(contains(err, "t.gen:6:")) << err;
  EXPECT_TRUE(contains(err, "&#x31;")) << err;
  std::string fixed = text;
  fixed.replace(fixed.find("&#x31;"), 6, "1");
  const Automaton a = parse_gen(fixed, "t.gen");
  EXPECT_EQ(a.name(), "quoted name");
  ASSERT_EQ(a.num_events(), 3u);
  EXPECT_TRUE(a.events().controllable(0));
  EXPECT_EQ(a.events().name(1), "b c");
  EXPECT_FALSE(a.events().controllable(2));
  EXPECT_EQ(a.num_states(), 4u);
  EXPECT_EQ(a.num_transitions(), 4u);
  EXPECT_TRUE(a.marked(*a.find_state("9")));
}

TEST(Gen, WriterQuotesWhatIsNotAPlainSymbol) {
  const Automaton a = parse_yaml(
      "name: 'odd <names> & \"quotes\"'\n"
      "states: ['5', '+s', 'true', 'a<b', 'x&amp;', '%c', \"it's\"]\n"
      "initial: '5'\nmarked: ['true']\n"
      "events: {'1e': controllable, 'inf': uncontrollable, '-x': controllable}\n"
      "transitions: [['5', '1e', '+s'], ['+s', 'inf', 'true'], ['true', '-x', 'a<b']]\n",
      "odd.yaml");
  const std::string text = write_gen(a);
  EXPECT_TRUE(contains(text, "\"5\"")) << text;  // a name, not index 5
  EXPECT_TRUE(contains(text, "\"a&lt;b\"")) << text;
  EXPECT_TRUE(identical(a, parse_gen(text, "odd.gen")));
}

TEST(Gen, WriterUsesIndicesForNumberedStates) {
  const Automaton a = parse_yaml("states: ['1', '2', '10']\ninitial: '2'\nevents: {a: controllable}\ntransitions: ['1 a 10']\n", "n.yaml");
  const std::string text = write_gen(a);
  EXPECT_TRUE(contains(text, "<States>\n1\n2\n10\n</States>")) << text;
  EXPECT_TRUE(identical(a, parse_gen(text, "n.gen"), false));
}

TEST(Gen, WriterRefusesWhatLibfaudesCannotRead) {
  auto refuse = [](const std::string& yaml, const std::string& why) {
    const Automaton a = parse_yaml(yaml, "w.yaml");
    const std::string err = error_of([&] { write_gen(a); });
    EXPECT_TRUE(contains(err, "cannot be represented")) << err;
    EXPECT_TRUE(contains(err, why)) << err;
  };
  refuse("states: ['a b']\ninitial: 'a b'\nevents: {}\n", "'a b'");
  refuse("states: ['a#1']\ninitial: 'a#1'\nevents: {}\n", "'a#1'");
  refuse("states: [x]\ninitial: x\nevents: {'é': controllable}\n", "event");
}

// --- .fsm --------------------------------------------------------------------

TEST(Fsm, ReadsTabAndSpaceSeparatedFiles) {
  const std::string text =
      "3\n\n"
      "idle state\t1\t2\n"
      "start\tbusy\tc\to\n"
      "fail\tdown\tuc\tuo\n\n"
      "busy 0 1\n"
      "done \"idle state\" uc o\n";  // no tab: split at blanks (so no quotes either)
  const std::string err = error_of([&] { parse_fsm(text, "m.fsm"); });
  EXPECT_TRUE(contains(err, "m.fsm:8:")) << err;  // 5 fields
  std::string ok =
      "3\n\nidle state\t1\t2\nstart\tbusy\tc\to\nfail\tdown\tuc\tuo\n\nbusy 0 1\ndone  down  uc  o\n\ndown\t0\t0\n";
  const Automaton a = parse_fsm(ok, "dir/machine.fsm");
  EXPECT_EQ(a.name(), "machine");
  EXPECT_EQ(a.state_name(a.initial()), "idle state");
  EXPECT_TRUE(a.marked(0));
  ASSERT_EQ(a.num_events(), 3u);
  EXPECT_EQ(a.events().name(0), "start");
  EXPECT_TRUE(a.events().controllable(0));
  EXPECT_FALSE(a.events().controllable(2));
  EXPECT_EQ(a.num_transitions(), 3u);
}

TEST(Fsm, WriterPutsInitialFirstAndRefusesUnusedEvents) {
  const Automaton a = parse_yaml("states: [A, B]\ninitial: B\nmarked: [A]\nevents: {b: controllable, a: uncontrollable}\ntransitions: ['B a A', 'A b B']\n", "f.yaml");
  const std::string text = write_fsm(a);
  EXPECT_EQ(text, "2\n\nB\t0\t1\na\tA\tuc\to\n\nA\t1\t1\nb\tB\tc\to\n\n");
  expect_fsm_round_trip(a, "initial not first");
  const Automaton unused = parse_yaml("states: [A]\ninitial: A\nevents: {a: controllable, z: controllable}\ntransitions: ['A a A']\n", "u.yaml");
  const std::string err = error_of([&] { write_fsm(unused); });
  EXPECT_TRUE(contains(err, "'z'")) << err;
  EXPECT_TRUE(contains(err, "cannot represent")) << err;
  // A tab (the .fsm separator) cannot reach the writer: names are printable
  // UTF-8, checked by the builder for every format.
  EXPECT_TRUE(contains(error_of([&] { parse_yaml("states: [\"a\\tb\"]\ninitial: \"a\\tb\"\nevents: {}\n", "t.yaml"); }),
                       "control character"));
}

// --- Supremica -----------------------------------------------------------------

TEST(Supremica, ReadsEveryCiolekBenchmarkFile) {
  const auto files = files_under(kShared + "/reference/des/bench/ciolek", ".xml");
  ASSERT_EQ(files.size(), 216u);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    std::vector<TypedAutomaton> all;
    EXPECT_NO_THROW(all = parse_supremica(read_text_file(f), f));
    EXPECT_GT(all.size(), 0u);
    for (const auto& t : all) EXPECT_FALSE(t.automaton.empty());
  }
}

TEST(Supremica, TransferLineInDetail) {
  const std::string f = kShared + "/reference/des/bench/ciolek/TL/TL-1-1.xml";
  const auto all = parse_supremica(read_text_file(f), f);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].role, Role::Plant);
  EXPECT_EQ(all[1].role, Role::Plant);
  EXPECT_EQ(all[2].role, Role::Plant);
  EXPECT_EQ(all[3].role, Role::Specification);
  const Automaton& buffer = all[0].automaton;
  EXPECT_EQ(buffer.name(), "Buffer(1)");
  ASSERT_EQ(buffer.num_states(), 3u);
  EXPECT_EQ(buffer.state_name(buffer.initial()), "Buffer(1)[0]");
  EXPECT_FALSE(buffer.marked(*buffer.find_state("Buffer(1)[-1]")));
  EXPECT_TRUE(buffer.marked(*buffer.find_state("Buffer(1)[1]")));
  ASSERT_EQ(buffer.num_events(), 3u);
  EXPECT_EQ(buffer.events().name(0), "return.1");  // the automaton's own order
  EXPECT_FALSE(buffer.events().controllable(*buffer.events().find("put.1")));
  EXPECT_TRUE(buffer.events().controllable(*buffer.events().find("get.1")));
  EXPECT_EQ(buffer.num_transitions(), 6u);
  EXPECT_EQ(all[3].automaton.num_events(), 7u);
  EXPECT_FALSE(all[3].automaton.marked(*all[3].automaton.find_state("init")));
}

// --- malformed input: every error names the file and the offending line -----

struct Bad {
  const char* what;
  std::string text;
  int line;
  std::vector<std::string> parts;  // more text the message must hold
};

void expect_errors(const std::string& file, const std::function<void(const std::string&)>& parse,
                   const std::vector<Bad>& cases) {
  for (const Bad& c : cases) {
    SCOPED_TRACE(file + ": " + c.what);
    const std::string err = error_of([&] { parse(c.text); });
    EXPECT_TRUE(contains(err, file + ":" + std::to_string(c.line) + ":")) << err;
    for (const auto& p : c.parts) EXPECT_TRUE(contains(err, p)) << err;
  }
}

TEST(Malformed, Gen) {
  const std::string head = "<Generator name=\"g\">\n<Alphabet> a +C+ b </Alphabet>\n<States> x y </States>\n<TransRel>\n";
  const std::string tail = "</TransRel>\n<InitStates> x </InitStates>\n<MarkedStates> y </MarkedStates>\n</Generator>\n";
  expect_errors("bad.gen", [](const std::string& t) { parse_gen(t, "bad.gen"); },
                {
                    {"mismatched end tag", "<Generator>\n<Alphabet> a\n</Alphabt>\n", 3, {"</Alphabt>"}},
                    {"unterminated string", head + "x a \"y\n" + tail, 5, {"quoted string"}},
                    {"unterminated option", "<Generator>\n<Alphabet>\na +C\n</Alphabet>\n", 3, {"+option+"}},
                    {"no generator", "\n\n<States> x </States>\n", 3, {"<Generator>"}},
                    {"unknown event", head + "x a y\ny c x\n" + tail, 6, {"unknown event 'c'"}},
                    {"undeclared state", head + "x a y\ny b z\n" + tail, 6, {"undeclared state 'z'"}},
                    {"undeclared index", head + "x a 7\n" + tail, 5, {"undeclared state index 7"}},
                    {"undeclared marked state", head + "x a y\n</TransRel>\n<InitStates> x </InitStates>\n<MarkedStates>\nw\n</MarkedStates>\n</Generator>\n", 9, {"'w'"}},
                    {"nondeterminism", head + "x a y\ny b x\nx a x\n" + tail, 7, {"lines 5 and 7", "nondeterministic"}},
                    {"no initial state", head + "x a y\n</TransRel>\n<InitStates>\n</InitStates>\n</Generator>\n", 7, {"initial"}},
                    {"no InitStates section", head + "x a y\n</TransRel>\n\n</Generator>\n", 8, {"initial"}},
                    {"two initial states", head + "x a y\n</TransRel>\n<InitStates> x\ny </InitStates>\n</Generator>\n", 8, {"second initial state 'y'", "line 7"}},
                    {"duplicate state", "<Generator>\n<Alphabet> a </Alphabet>\n<States> x\ny x </States>\n", 4, {"'x' declared twice"}},
                    {"duplicate index", "<Generator>\n<States> <Consecutive> 1 3 </Consecutive>\n2 </States>\n", 3, {"declared twice"}},
                    {"duplicate event", "<Generator>\n<Alphabet> a\na </Alphabet>\n", 3, {"'a' declared twice"}},
                    {"missing TransRel", "<Generator>\n<States> x </States>\n</Generator>\n", 3, {"TransRel"}},
                    {"sections out of order", head + "</TransRel>\n<States> z </States>\n</Generator>\n", 6, {"out of order"}},
                    {"unclosed generator", head + "x a y\n" + "</TransRel>\n<InitStates> x </InitStates>\n", 1, {"never closed"}},
                    {"content after end", head + "x a y\n" + tail + "junk\n", 10, {"'junk'"}},
                    {"bad index suffix", "<Generator>\n<States> s#1 t#x </States>\n", 2, {"'t#x'"}},
                    {"index out of range", "<Generator>\n<States>\n0 </States>\n", 3, {"out of range"}},
                    {"huge range", "<Generator>\n<States> <Consecutive> 1 4000000000 </Consecutive> </States>\n", 2, {"implausible"}},
                    {"stray >", "<Generator>\n<Alphabet> a </Alphabet>\n<States> x > </States>\n", 3, {"stray '>'"}},
                    {"binary token", "<Generator>\n<Alphabet> =abc= </Alphabet>\n", 2, {"binary"}},
                });
}

TEST(Malformed, Fsm) {
  auto fsm = [](const std::string& s) {  // write the examples with '|' for tabs
    std::string t = s;
    std::replace(t.begin(), t.end(), '|', '\t');
    return t;
  };
  expect_errors("bad.fsm", [](const std::string& t) { parse_fsm(t, "bad.fsm"); },
                {
                    {"bad state count", fsm("two\n"), 1, {"number of states"}},
                    {"bad state line", fsm("2\n\nx|1|1\na|y|c|o\n\ny|zero|1\na|x|c|o\n"), 6, {"state line"}},
                    {"count too small", fsm("2\n\nx|1|1\na|y|c|o\nb|y|c|o\n\ny|0|0\n"), 5, {"'x' list more transitions"}},
                    {"file ends early", fsm("2\n\nx|1|1\na|y|c|o\n\ny|0|3\na|x|c|o\n"), 6, {"3 transitions"}},
                    {"bad controllability", fsm("2\n\nx|1|1\na|y|yes|o\n\ny|0|0\n"), 4, {"c or uc"}},
                    {"controllability differs", fsm("2\n\nx|1|1\na|y|c|o\n\ny|0|1\na|x|uc|o\n"), 7, {"line 4", "'a'"}},
                    {"undeclared state", fsm("2\n\nx|1|1\na|y|c|o\n\ny|0|1\na|z|c|o\n"), 7, {"undeclared state 'z'"}},
                    {"nondeterminism", fsm("2\n\nx|1|2\na|y|c|o\na|x|c|o\n\ny|0|0\n"), 5, {"lines 4 and 5"}},
                    {"no initial state", fsm("2\n\n"), 1, {"no initial state"}},
                    {"duplicate state", fsm("2\n\nx|1|1\na|x|c|o\n\nx|0|0\n"), 6, {"'x' declared twice"}},
                    {"more states than declared", fsm("1\n\nx|1|0\n\ny|0|0\n"), 5, {"one more than the 1"}},
                });
}

TEST(Malformed, Supremica) {
  auto doc = [](const std::string& body) {
    return "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n<Automata name=\"x\">\n"  // lines 1-2
           "<Automaton name=\"A\" type=\"Plant\">\n"                                   // 3
           "<Events><Event id=\"0\" label=\"a\"/><Event id=\"1\" label=\"b\" controllable=\"false\"/></Events>\n"  // 4
           "<States>\n<State id=\"0\" name=\"p\" initial=\"true\"/>\n<State id=\"1\" name=\"q\" accepting=\"true\"/>\n</States>\n"  // 5-8
           "<Transitions>\n" +  // 9
           body +               // 10...
           "</Transitions>\n</Automaton>\n</Automata>\n";
  };
  std::string no_init = doc("<Transition source=\"0\" dest=\"1\" event=\"0\"/>\n");
  no_init.replace(no_init.find(" initial=\"true\""), 15, "");
  std::string dup = doc("");
  dup.replace(dup.find("name=\"q\""), 8, "name=\"p\"");
  std::string bad_type = doc("");
  bad_type.replace(bad_type.find("Plant"), 5, "Property");
  std::string latin1 = doc("<Transition source=\"0\" dest=\"1\" event=\"0\"/>\n");
  latin1.replace(latin1.find("name=\"q\""), 8, "name=\"q\xe9\"");  // Latin-1 'é'
  expect_errors("bad.xml", [](const std::string& t) { parse_supremica(t, "bad.xml"); },
                {
                    {"xml syntax", doc("<Transition source=\"0\" dest=\"1\" event=\"0\">\n"), 11, {"XML syntax error", "mismatch"}},
                    {"unknown event", doc("<Transition source=\"0\" dest=\"1\" event=\"0\"/>\n<Transition source=\"1\" dest=\"0\" event=\"7\"/>\n"), 11, {"event=\"7\""}},
                    {"undeclared state", doc("<Transition source=\"0\" dest=\"5\" event=\"0\"/>\n"), 10, {"dest=\"5\""}},
                    {"nondeterminism", doc("<Transition source=\"0\" dest=\"1\" event=\"0\"/>\n<Transition source=\"0\" dest=\"0\" event=\"0\"/>\n"), 11, {"lines 10 and 11"}},
                    {"no initial state", no_init, 3, {"automaton 'A' has no initial state"}},
                    {"duplicate state", dup, 7, {"'p' declared twice"}},
                    {"unsupported type", bad_type, 3, {"'Property'"}},
                    {"latin-1 then error", latin1 + "<", 14, {"XML syntax error"}},
                });
  const auto ok = parse_supremica(latin1, "ok.xml");
  EXPECT_TRUE(ok.front().automaton.find_state("q\xc3\xa9").has_value());  // read as UTF-8
}

TEST(Malformed, Yaml) {
  expect_errors("bad.yaml", [](const std::string& t) { parse_yaml(t, "bad.yaml"); },
                {
                    {"syntax", "states: [x\ninitial: x\n", 2, {"syntax"}},
                    {"unknown event", "states: [x, y]\ninitial: x\nevents: {a: controllable}\ntransitions:\n  - x a y\n  - y b x\n", 6, {"'b'"}},
                    {"undeclared state", "states: [x, y]\ninitial: x\nevents: {a: controllable}\ntransitions:\n  - x a z\n", 5, {"'z'"}},
                    {"nondeterminism", "states: [x, y]\ninitial: x\nevents: {a: controllable}\ntransitions:\n  - x a y\n  - x a x\n", 6, {"lines 5 and 6"}},
                    {"duplicate state", "states:\n  - x\n  - x\ninitial: x\nevents: {}\n", 3, {"'x' declared twice"}},
                });
  EXPECT_TRUE(contains(error_of([] { parse_yaml("states: [x]\nevents: {}\n", "bad.yaml"); }), "bad.yaml"));
}

// --- DOT -----------------------------------------------------------------------

TEST(Dot, MarksInitialAndMarkedAndMergesEdges) {
  const Automaton a = parse_yaml(
      "name: 'my \"G\"'\nstates: [A, 'B\\1']\ninitial: A\nmarked: ['B\\1']\n"
      "events: {a: controllable, b: controllable, u: uncontrollable}\n"
      "transitions: ['A a B\\1', 'A b B\\1', 'A u B\\1', 'B\\1 u A']\n",
      "d.yaml");
  const std::string dot = write_dot(a);
  EXPECT_TRUE(contains(dot, "digraph \"my \\\"G\\\"\" {")) << dot;
  EXPECT_TRUE(contains(dot, "start [shape=point, style=invis];")) << dot;
  EXPECT_TRUE(contains(dot, "start -> s0;")) << dot;
  EXPECT_TRUE(contains(dot, "s1 [label=\"B\\\\1\", shape=doublecircle];")) << dot;
  EXPECT_TRUE(contains(dot, "s0 -> s1 [label=\"a, b\"];")) << dot;
  EXPECT_TRUE(contains(dot, "s0 -> s1 [label=\"u\", style=dashed];")) << dot;
  EXPECT_TRUE(contains(dot, "s1 -> s0 [label=\"u\", style=dashed];")) << dot;
  EXPECT_FALSE(contains(dot, "s0 [label=\"A\", shape")) << dot;
}

// --- robustness: arbitrary bytes never crash, hang, or throw anything else ---

TEST(Robustness, MutatedAndTruncatedInputsOnlyRaiseInputError) {
  const std::vector<std::pair<std::string, std::function<void(const std::string&)>>> parsers = {
      {read_text_file(kRef + "syn_2_ctrlpfx.gen"), [](const std::string& t) { parse_gen(t, "f.gen"); }},
      {read_text_file(kRef + "syn_5_plantb.gen"), [](const std::string& t) { parse_gen(t, "f.gen"); }},
      {write_fsm(parse_gen(read_text_file(kRef + "syn_lplace2.gen"), "x.gen")), [](const std::string& t) { parse_fsm(t, "f.fsm"); }},
      {read_text_file(kShared + "/reference/des/bench/ciolek/TL/TL-1-1.xml"), [](const std::string& t) { parse_supremica(t, "f.xml"); }},
  };
  const std::string alphabet = "<>/\"'+%#&;=!?-[]\n\t 0123456789xaCc";
  std::mt19937 rng(20180620);
  for (const auto& [sample, parse] : parsers) {
    auto attempt = [&](const std::string& input) {
      try {
        parse(input);
      } catch (const InputError&) {
      }
    };
    for (std::size_t n = 0; n <= sample.size(); n += 7) attempt(sample.substr(0, n));
    for (int round = 0; round < 400; ++round) {
      std::string m = sample;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits; ++e) {
        const std::size_t at = rng() % m.size();
        switch (rng() % 3) {
          case 0: m[at] = alphabet[rng() % alphabet.size()]; break;
          case 1: m.erase(at, 1 + rng() % 8); break;
          default: m.insert(at, 1, static_cast<char>(rng() % 256)); break;
        }
        if (m.empty()) m.push_back(' ');
      }
      attempt(m);
    }
    std::string noise(512, '\0');
    for (char& c : noise) c = static_cast<char>(rng() % 256);
    attempt(noise);
  }
}

}  // namespace
}  // namespace shoal::des
