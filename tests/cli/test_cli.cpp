// The shoal executable as users meet it: exit codes, messages, no partial output.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_util.h"

namespace {

namespace fs = std::filesystem;

using shoal::test::Outcome;

Outcome run(const std::string& args) { return shoal::test::run_shoal(args); }

std::string model(const std::string& name) { return std::string(SHOAL_SOURCE_DIR) + "/models/des/" + name; }

fs::path scratch(const std::string& name) { return shoal::test::cli_scratch(name); }

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = scratch(name);
  std::ofstream(p) << text;
  return p;
}

TEST(Cli, MainJobPrintsTheFourteenStateSupervisor) {
  Outcome r = run("des synth --plant " + model("leader_plant.yaml") + " --spec " + model("leader_spec.yaml") + " --table");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("supervisor: 14 states, 20 transitions"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pruned: nothing"), std::string::npos) << r.out;
}

TEST(Cli, JsonOutputParsesAsOneDocument) {
  Outcome r = run("des synth --json --plant " + model("leader_plant.yaml") + " --spec " + model("leader_spec.yaml"));
  EXPECT_EQ(r.code, 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);  // throws (and fails) unless exactly one document
  ASSERT_TRUE(j.is_object()) << r.out;
  EXPECT_EQ(j["supervisor"]["states"], 14) << r.out;
  EXPECT_EQ(j["supervisor"]["transitions"], 20) << r.out;
  EXPECT_EQ(j["supervisor"]["empty"], false) << r.out;
}

TEST(Cli, HelpOnEverySubcommandExitsZero) {
  for (const char* sub : {"", "des", "des info", "des check", "des synth", "des table", "des compose"}) {
    Outcome r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, BadInputIsOneMessageAndExitTwo) {
  const fs::path bad = write("nd.yaml", "states: [x, y]\ninitial: x\nevents: {a: controllable}\ntransitions:\n  - x a y\n  - x a x\n");
  Outcome r = run("des info " + bad.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("nd.yaml:6:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("lines 5 and 6"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(Cli, UnknownOptionIsExitTwo) {
  Outcome r = run("des synth --no-such-option");
  EXPECT_EQ(r.code, 2);
}

TEST(Cli, SpecEventOutsideThePlantNamesTheFileAndWritesNothing) {
  const fs::path spec = write("outside.yaml", "states: [0]\ninitial: 0\nmarked: [0]\nevents: {zz: controllable}\n");
  const fs::path out = scratch("never_written.yaml");
  fs::remove(out);
  Outcome r = run("des synth --plant " + model("leader_plant.yaml") + " --spec " + spec.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("outside.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'zz'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, FailedRunLeavesAnExistingOutputUntouched) {
  const fs::path out = scratch("keep.yaml");
  std::ofstream(out) << "old";
  Outcome r = run("des synth --plant " + model("leader_plant.yaml") + " --spec " + model("leader_spec.yaml") +
              " -o " + out.string() + " --format bogus");
  EXPECT_EQ(r.code, 2);
  std::ifstream in(out);
  std::string content((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(content, "old");
}

TEST(Cli, SynthWritesASupervisorThatTableReadsBack) {
  const fs::path out = scratch("leader_sup.yaml");
  Outcome r = run("des synth --plant " + model("leader_plant.yaml") + " --spec " + model("leader_spec.yaml") + " -o " +
              out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  Outcome t = run("des table " + out.string() + " --plant " + model("leader_plant.yaml") +
              " --events MFL,MFR,FL,wait,ROA,LOA,ML,MR --json");
  ASSERT_EQ(t.code, 0) << t.err;
  const nlohmann::json j = nlohmann::json::parse(t.out);
  ASSERT_EQ(j["phi"]["rows"].size(), 14u) << t.out;  // one row per supervisor state, Table I's 14
  EXPECT_EQ(j["phi"]["rows"][13]["state"], 14) << t.out;
  EXPECT_EQ(j["phi"]["events"].size(), 8u) << t.out;
}

TEST(Cli, CheckReportsACounterexample) {
  const fs::path plant = write("m.yaml",
                               "states: [I, W]\ninitial: I\nmarked: [I, W]\nevents: {a: controllable, b: uncontrollable}\n"
                               "transitions: [I a W, W b I]\n");
  const fs::path spec = write("nob.yaml", "states: [0]\ninitial: 0\nmarked: [0]\nevents: {a: controllable, b: uncontrollable}\ntransitions: [0 a 0]\n");
  Outcome r = run("des check --plant " + plant.string() + " --spec " + spec.string());
  EXPECT_EQ(r.code, 3) << r.err;  // a check that fails is a negative result
  EXPECT_EQ(r.err, "shoal: des check: the specification is not controllable\n");
  const Outcome ok = run("des check --plant " + model("leader_plant.yaml") + " --spec " + model("leader_spec.yaml"));
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(r.out.find("controllable w.r.t. L(G): no -- after 'a' the uncontrollable event 'b' escapes"),
            std::string::npos)
      << r.out;
}

}  // namespace

namespace {

TEST(CliRun, DefaultMissionWritesTheResultFolder) {
  const fs::path out = scratch("run_default");
  fs::remove_all(out);
  Outcome r = run("run --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"trajectories.csv", "events.csv", "scenario.yaml", "summary.json", "figure.svg", "figure.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_GT(fs::file_size(out / f), 100u) << f;
  }
  std::ifstream in(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["supervisor_violations"], 0);
  EXPECT_EQ(summary["leader_string_in_spec"], true);
  // A share: the default mission covers 97.1 % (tests/mission), at most all of it.
  EXPECT_GE(summary["covered_share"].get<double>(), 0.95);
  EXPECT_LE(summary["covered_share"].get<double>(), 1.0);
  // The echoed scenario runs again to the same outcome.
  fs::remove_all(scratch("run_echo"));
  Outcome again = run("run --quiet --json " + (out / "scenario.yaml").string() + " --out " + scratch("run_echo").string());
  ASSERT_EQ(again.code, 0) << again.err;
  const nlohmann::json echo = nlohmann::json::parse(again.out);
  EXPECT_EQ(echo["outcome"], "area covered") << again.out;
}

TEST(CliRun, UncontrollableSpecificationStopsWithTheCounterexampleAndNoFolder) {
  const fs::path spec = write("bad_spec.yaml",
                              "name: H_bad\nstates: [A, B]\ninitial: A\nmarked: [A]\n"
                              "events: {MFL: controllable, OD: uncontrollable}\ntransitions: [A MFL B, B MFL A]\n");
  std::ifstream in(std::string(SHOAL_SOURCE_DIR) + "/scenarios/paper_sec4.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string from = "leader_spec: models/des/leader_spec.yaml";
  text.replace(text.find(from), from.size(), "leader_spec: " + spec.string());
  // Keep the other references resolvable: run from the project root copy.
  const fs::path scen = fs::path(SHOAL_SOURCE_DIR) / "build" / "bad_scenario_for_test.yaml";
  std::ofstream(scen) << text;
  const fs::path out = scratch("run_bad");
  fs::remove_all(out);
  Outcome r = run("run --quiet " + scen.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not controllable"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'OD' escapes"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove(scen);
}

}  // namespace
