// `shoal run` as a user meets it: --out never destroys data, exit codes say
// what happened, bad input is refused before anything is written.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_util.h"

namespace {

namespace fs = std::filesystem;
using shoal::test::Outcome;

// A fresh, empty working folder for one test.
fs::path workdir(const std::string& name) {
  const fs::path p = shoal::test::cli_scratch("run_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// Runs shoal with `cwd` as its working folder.
Outcome run_in(const fs::path& cwd, const std::string& args) { return shoal::test::run_shoal_in(cwd, args); }

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) out.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// The shipped default scenario with `from` replaced by `to` (every occurrence
// must exist once), written into `dir`; its references resolve from the
// project's folder.
fs::path scenario_with(const fs::path& dir, const std::string& file, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = read(fs::path(SHOAL_SOURCE_DIR) / "scenarios/paper_sec4.yaml");
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("test setup: no '" + from + "' in paper_sec4.yaml");
    text.replace(at, from.size(), to);
  }
  const fs::path p = dir / file;
  std::ofstream(p) << text;
  return p;
}

const std::pair<std::string, std::string> kShort{"duration: 3000", "duration: 60"};

TEST(RunOut, RefusesEveryPathShoalDidNotCreateAndTouchesNothing) {
  const fs::path cwd = workdir("refuse");
  fs::create_directories(cwd / "keep");
  std::ofstream(cwd / "keep" / "notes.txt") << "mine";
  std::ofstream(cwd / "file.txt") << "data";
  const std::vector<std::string> before = listing(cwd);
  struct Case {
    const char* args;
    bool names_force;
  };
  for (const Case& c : {Case{"--out keep", true}, Case{"--out keep/", true}, Case{"--out keep --force", true},
                        Case{"--out file.txt", true}, Case{"--out file.txt --force", true}, Case{"--out .", true},
                        Case{"--out ./ --force", true}, Case{"--out ''", false}, Case{"--out /dev/null --force", true}}) {
    SCOPED_TRACE(c.args);
    const Outcome r = run_in(cwd, std::string("run --quiet ") + c.args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
    if (c.names_force) {
      EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
    }
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(listing(cwd), before);
  }
  EXPECT_EQ(read(cwd / "keep" / "notes.txt"), "mine");
  EXPECT_EQ(read(cwd / "file.txt"), "data");
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));  // as root the old code replaced the device with a folder
}

TEST(RunOut, AScenarioNameCannotLeaveOut) {
  const fs::path cwd = workdir("names");
  fs::create_directories(cwd / "inner");
  for (const char* name : {"../../escaped", "/tmp/shoal_abs_name_test"}) {
    SCOPED_TRACE(name);
    const fs::path s = scenario_with(cwd, "named.yaml", {kShort, {"name: paper_sec4", std::string("name: \"") + name + "\""}});
    const Outcome r = run_in(cwd / "inner", "run --quiet " + s.string());
    EXPECT_EQ(r.code, 3) << r.err;  // 60 s do not cover the area
    EXPECT_FALSE(fs::exists(cwd / "escaped-seed1"));
    EXPECT_FALSE(fs::exists(shoal::test::cli_scratch() / "escaped-seed1"));
    EXPECT_FALSE(fs::exists("/tmp/shoal_abs_name_test-seed1"));
  }
  // Both results are under inner/out/, one folder deep.
  std::vector<std::string> folders;
  for (const auto& e : fs::directory_iterator(cwd / "inner" / "out")) folders.push_back(e.path().filename().string());
  std::sort(folders.begin(), folders.end());
  EXPECT_EQ(folders, (std::vector<std::string>{"______escaped-seed1", "_tmp_shoal_abs_name_test-seed1"}));
}

TEST(RunOut, ForceReplacesAnEarlierResultWholeAndTheDefaultPathIsShoals) {
  const fs::path cwd = workdir("force");
  const fs::path s = scenario_with(cwd, "short.yaml", {kShort});
  ASSERT_EQ(run_in(cwd, "run --quiet short.yaml --out res --seed 1").code, 3);
  std::ofstream(cwd / "res" / "stray.txt") << "left by an earlier version of this folder";
  Outcome again = run_in(cwd, "run --quiet short.yaml --out res --seed 2");
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  EXPECT_EQ(nlohmann::json::parse(read(cwd / "res" / "summary.json"))["seed"], 1);
  // A file the user added to the result folder: not even --force replaces it.
  Outcome blocked = run_in(cwd, "run --quiet short.yaml --out res --seed 2 --force");
  EXPECT_EQ(blocked.code, 2);
  EXPECT_NE(blocked.err.find("'stray.txt'"), std::string::npos) << blocked.err;
  EXPECT_TRUE(fs::exists(cwd / "res" / "stray.txt"));
  fs::remove(cwd / "res" / "stray.txt");
  Outcome forced = run_in(cwd, "run --quiet short.yaml --out res --seed 2 --force");
  EXPECT_EQ(forced.code, 3) << forced.err;
  EXPECT_EQ(nlohmann::json::parse(read(cwd / "res" / "summary.json"))["seed"], 2);
  // The marker lists what shoal wrote.
  const std::string marker = read(cwd / "res" / ".shoal-result");
  for (const char* f : {"summary.json", "events.csv", "trajectories.csv", "figure.png"}) {
    EXPECT_NE(marker.find(std::string("\n") + f + "\n"), std::string::npos) << marker;
  }
  // The default path under out/ is replaced by a later run of the same name and seed.
  EXPECT_EQ(run_in(cwd, "run --quiet short.yaml").code, 3);
  EXPECT_EQ(run_in(cwd, "run --quiet short.yaml").code, 3);
  // Nothing but the results and the scenario: no temporary siblings left.
  EXPECT_EQ(listing(cwd).size(), listing(cwd / "res").size() + 1 + listing(cwd / "out").size() + 1 + 1);
}

TEST(RunExit, AFailedMissionExitsThreeWithItsResultsAndOneLine) {
  const fs::path cwd = workdir("failed");
  const Outcome r = run_in(cwd, "run --quiet " + (fs::path(SHOAL_SOURCE_DIR) / "scenarios/blocked_lane.yaml").string() +
                                    " --out res");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("shoal: mission failed: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("no feasible detour"), std::string::npos) << r.err;
  for (const char* f : {"trajectories.csv", "events.csv", "scenario.yaml", "summary.json", "figure.svg", "figure.png"}) {
    EXPECT_TRUE(fs::exists(cwd / "res" / f)) << f;
  }
  const auto j = nlohmann::json::parse(read(cwd / "res" / "summary.json"));
  EXPECT_FALSE(j["goal_met"].get<bool>());
  ASSERT_EQ(j["failures"].size(), 2u);  // the goal, and with it the coverage (5 % of 95 %)
  EXPECT_EQ(j["failures"][0]["kind"], "goal_not_reached");
  EXPECT_EQ(j["failures"][1]["kind"], "coverage");
  EXPECT_LT(j["failures"][1]["value"].get<double>(), 0.1);
  EXPECT_NEAR(j["failures"][0]["time"].get<double>(), j["mission_time_s"].get<double>(), 1e-9);
  EXPECT_EQ(j["failures"][0]["vehicles"], nlohmann::json::array({"AUV0"}));
  EXPECT_TRUE(j["failures"][0]["value"].is_null());
  // The right formation was never kept: no number stands in for it.
  EXPECT_TRUE(j["formation_errors"]["KRF"]["distance"]["rms"].is_null());
  EXPECT_NE(r.out.find("KRF: never kept"), std::string::npos) << r.out;
}

TEST(RunExit, ABrokenSeparationBoundFailsTheRun) {
  const fs::path cwd = workdir("separation");
  // 11.6 m is just below the formation's spacing (11.66 m to each leader, so the
  // starts are accepted): the keeping errors break it within the first minute.
  const fs::path s = scenario_with(cwd, "tight.yaml", {kShort, {"wait_timeout: 120", "wait_timeout: 120\nmin_separation: 11.6"}});
  const Outcome r = run_in(cwd, "run --quiet --json tight.yaml --out res");
  EXPECT_EQ(r.code, 3) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool found = false;
  for (const auto& f : j["failures"]) {
    if (f["kind"] != "separation") continue;
    found = true;
    EXPECT_LT(f["value"].get<double>(), 11.6);
    EXPECT_EQ(f["vehicles"].size(), 2u);
  }
  EXPECT_TRUE(found) << r.out;
  EXPECT_EQ(j["min_separation_bound_m"], 11.6);
  EXPECT_NE(read(cwd / "res" / "scenario.yaml").find("min_separation: 11.6"), std::string::npos);  // echoed
}

TEST(RunExit, FiguresWithNoValueAreNullAndNa) {
  const fs::path cwd = workdir("novalue");
  std::string fleet_from = "  - name: AUV1";
  std::string text = read(fs::path(SHOAL_SOURCE_DIR) / "scenarios/paper_sec4.yaml");
  // One vehicle, no obstacle.
  text.replace(text.find(fleet_from), text.find("\n# Written by") - text.find(fleet_from), "");
  text.replace(text.find("obstacles:\n"), text.find("current:") - text.find("obstacles:\n"), "obstacles: []\n");
  text.replace(text.find("duration: 3000"), 14, "duration: 30");
  std::ofstream(cwd / "solo.yaml") << text;
  const Outcome r = run_in(cwd, "run --quiet solo.yaml --out res");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.out.find("min separation n/a"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("min obstacle clearance n/a"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("e+"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read(cwd / "res" / "summary.json"));
  EXPECT_TRUE(j["min_vehicle_separation_m"].is_null());
  EXPECT_TRUE(j["min_obstacle_clearance_m"].is_null());
}

// Every bad value is refused before the run: exit 2, one line naming the key
// (or option) and the admissible range, and nothing written.
TEST(RunBadInput, IsRefusedWithTheKeyAndRangeAndNothingWritten) {
  struct Case {
    const char* what;
    std::vector<std::pair<std::string, std::string>> edits;
    std::string extra_args;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {"negative start speed", {{"start: [-6, 30, 0, 1.5]", "start: [-6, 30, 0, -1.5]"}}, "", "fleet[1].start[3]: speed must be in [0, 3] m/s"},
      {"start speed of 10^6", {{"start: [0, 20, 0, 1.5]", "start: [0, 20, 0, 1e6]"}}, "", "fleet[0].start[3]: speed must be in [0, 3]"},
      {"start heading of 10^9 degrees", {{"start: [0, 20, 0, 1.5]", "start: [0, 20, 1e9, 1.5]"}}, "", "fleet[0].start[2]: heading must be in [-360, 360]"},
      {"obstacle outside the area", {{"center: [150, 28]", "center: [150, 628]"}}, "", "obstacles[0]: lies entirely outside the area"},
      {"duration 1e300", {{"duration: 3000", "duration: 1e300"}}, "", "duration: must be in (0, 86400] s"},
      {"lane spacing 0.001", {{"lane_spacing: 40", "lane_spacing: 0.001"}}, "", "area.lane_spacing: 0.001 m makes 239950 lanes"},
      {"an area of 10^9 m", {{"[[0, 0], [400, 0], [400, 240], [0, 240]]", "[[0, 0], [1e9, 0], [1e9, 1e9], [0, 1e9]]"}}, "", "area.polygon: the area spans"},
      {"a sub-step of 1e-9 s", {{"integrator_substep: 0.02", "integrator_substep: 1e-9"}}, "", "integrator_substep: must be in [0.0001, 10] s"},
      {"a start inside the rock", {{"start: [0, 20, 0, 1.5]", "start: [150, 28, 0, 1.5]"}}, "", "fleet[0].start: inside obstacles[0]"},
      {"two starts 1 m apart", {{"start: [-6, 30, 0, 1.5]", "start: [0, 21, 0, 1.5]"}}, "", "fleet[1].start: 1.00 m from fleet[0]"},
      {"a start 10^8 m away", {{"start: [-12, 40, 0, 1.5]", "start: [-1e8, 40, 0, 1.5]"}}, "", "fleet[2].start: 100000000 m outside the area's bounding box; at most 10000 m"},
      {"two followers of one leader (one slot)", {{"    leader: AUV1", "    leader: AUV0"}}, "", "fleet[2].leader: 'AUV0' already leads fleet[1] ('AUV1')"},
      {"a negative min_separation", {{"wait_timeout: 120", "wait_timeout: 120\nmin_separation: -1"}}, "", "min_separation: must be in (0, 1000] m"},
      {"seed -1", {}, "--seed -1", "--seed: expected a whole number in [0, 18446744073709551615], got '-1'"},
      {"seed 2^64", {}, "--seed 18446744073709551616", "--seed: expected a whole number"},
      {"seed 1.5", {}, "--seed 1.5", "--seed: expected a whole number"},
      {"empty --out", {}, "--out ''", "--out: empty path"},
      {"a missing scenario", {}, "MISSING", "cannot find 'nope.yaml' (looked in: nope.yaml, "},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const fs::path cwd = workdir("bad");
    std::string args = "run --quiet ";
    if (c.extra_args == "MISSING") {
      args += "nope.yaml";
    } else {
      scenario_with(cwd, "s.yaml", c.edits);
      args += "s.yaml " + c.extra_args;
    }
    const auto before = listing(cwd);
    const Outcome r = run_in(cwd, args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(listing(cwd), before);  // no out/, no temporary folder
  }
}

// Renamed events in copies of the follower's models (valid models that pass
// every check): exit 2 naming the event and the file, never a crash.
TEST(RunBadInput, ModelsWithoutAnEventTheExecutiveUsesAreRefused) {
  const fs::path cwd = workdir("renamed");
  for (const char* f : {"follower_plant.yaml", "follower_spec.yaml"}) {
    std::string t = read(fs::path(SHOAL_SOURCE_DIR) / "models/des" / f);
    for (const char* e : {"LL", "LF"}) {
      const std::string from = std::string(" ") + e, to = std::string(" Link") + (e[1] == 'L' ? "Lost" : "Found");
      for (std::size_t at = 0; (at = t.find(from + ":", at)) != std::string::npos;) t.replace(at, from.size(), to);
      for (std::size_t at = 0; (at = t.find(from + " ", at)) != std::string::npos;) t.replace(at, from.size(), to);
      for (std::size_t at = 0; (at = t.find(from + "\n", at)) != std::string::npos;) t.replace(at, from.size(), to);
    }
    std::ofstream(cwd / f) << t;
  }
  std::string scen = read(fs::path(SHOAL_SOURCE_DIR) / "scenarios/link_outage.yaml");
  for (const char* f : {"follower_plant", "follower_spec"}) {
    const std::string from = std::string("models/des/") + f + ".yaml";
    scen.replace(scen.find(from), from.size(), std::string(f) + ".yaml");
  }
  std::ofstream(cwd / "renamed.yaml") << scen;
  const auto before = listing(cwd);
  const Outcome r = run_in(cwd, "run --quiet renamed.yaml --out res");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("no event 'LL'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("follower_plant.yaml"), std::string::npos) << r.err;
  EXPECT_EQ(listing(cwd), before);
}

TEST(RunPaths, AShippedScenarioIsFoundFromAnyFolder) {
  const fs::path cwd = workdir("paths");
  const Outcome r = run_in(cwd, "run --quiet --json scenarios/link_outage.yaml --out res");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["outcome"], "area covered");
}

TEST(RunHelp, StatesExitCodesAndDefaults) {
  const Outcome r = run_in(workdir("help"), "run --help");
  EXPECT_EQ(r.code, 0);
  for (const char* s : {"Exit codes: 0", "3 the mission failed", "2 bad", "out/NAME-seedN", "--force",
                        "default: the scenario's"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  }
}

}  // namespace
