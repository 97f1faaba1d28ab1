// Issue 13 for every command but `shoal run`, through the binary as users
// meet it: bad input is exit 2 with one message naming the option and its
// admissible range (nothing written); a negative result is exit 3 with the
// report printed and a one-line reason; no placeholder figures (null in JSON,
// n/a in text); paths found from any working folder; help with units and
// defaults. JSON is parsed, never searched as text.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_util.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using shoal::test::Outcome;

const std::string kRoot = SHOAL_SOURCE_DIR;
constexpr int kBadInput = 2, kFailed = 3;

Outcome run(const std::string& args) { return shoal::test::run_shoal(args); }

Outcome run_in(const fs::path& dir, const std::string& args) { return shoal::test::run_shoal_in(dir, args); }

// A fresh empty folder outside the project.
fs::path empty_folder(const std::string& name) {
  const fs::path dir = shoal::test::cli_scratch("cwd_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

fs::path area_file() {
  const fs::path p = shoal::test::cli_scratch("input_area.yaml");
  std::ofstream(p) << "polygon: [[0, 0], [200, 0], [200, 100], [0, 100]]\n";
  return p;
}

// ---- exit 2 -------------------------------------------------------------------

struct BadCase {
  std::string args;
  std::vector<std::string> must_mention;  // the option, the range with its unit
  bool csv = false;                       // follow/formation: --csv given too, must not be created
};

void expect_refused(const BadCase& c) {
  const fs::path csv = shoal::test::cli_scratch("never_written.csv");
  fs::remove(csv);
  const Outcome r = run(c.args + (c.csv ? " --csv " + csv.string() : ""));
  EXPECT_EQ(r.code, kBadInput) << c.args << "\n" << r.err;
  EXPECT_TRUE(r.out.empty()) << c.args << "\n" << r.out;
  EXPECT_EQ(lines(r.err), 1u) << c.args << "\n" << r.err;
  for (const auto& m : c.must_mention) EXPECT_NE(r.err.find(m), std::string::npos) << c.args << ": '" << m << "' in " << r.err;
  // No largest double, no 1e300 placeholder.
  EXPECT_EQ(r.err.find("1.79769"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("e+300"), std::string::npos) << r.err;
  if (c.csv) {
    EXPECT_FALSE(fs::exists(csv)) << c.args;
  }
}

TEST(CliInput, FollowAndFormationRefuseValuesOutsideTheirRanges) {
  const std::string area = area_file().string();
  const BadCase cases[] = {
      {"follow --line -5", {"--line", "[1, 100000] m", "got -5"}, true},
      {"follow --line 1e308", {"--line", "[1, 100000] m"}, true},
      {"follow --line 1e999", {"--line", "[1, 100000] m"}, true},
      {"follow --line 100 --duration 0", {"--duration", "[1, 86400] s"}, true},
      {"follow --line 100 --duration 1e9", {"--duration", "[1, 86400] s"}, true},
      {"follow --line 100 --duration nan", {"--duration", "[1, 86400] s"}, true},
      {"follow --line 100 --duration 10s", {"--duration", "expected a number"}, true},
      {"follow --line 100 --transient -1", {"--transient", "[0, 86400] s"}, true},
      {"follow --line 100 --seed -1", {"--seed", "[0, 18446744073709551615]"}, true},
      {"follow --line 100 --seed 18446744073709551616", {"--seed"}, true},
      {"follow --line 100 --noise-scale -1", {"--noise-scale", "[0, 100]"}, true},
      {"follow --line 100 --max-y1 0", {"--max-y1", "(0, 1000] m"}, true},
      {"follow --line 100 --start 0,0,0,5,0,0", {"--start u", "[0, 3] m/s"}, true},
      {"follow --line 100 --start 0,0,400,1.5,0,0", {"--start psi", "[-360, 360] deg"}, true},
      {"follow --line 100 --start 0,0,0,1.5,0,500", {"--start r", "[-180, 180] deg/s"}, true},
      {"follow --line 100 --start 1e8,0,0,1.5,0,0", {"--start x", "[-1e+07, 1e+07] m"}, true},
      {"follow --line 100 --start 0,0,0", {"--start", "6 comma-separated numbers"}, true},
      {"follow --line 100 --start ''", {"--start"}, true},
      {"follow --circle 1", {"--circle", "[5, 2000] m"}, true},
      {"follow --lawnmower " + area + " --spacing 0", {"--spacing", "[1, 1000] m"}, true},
      {"follow --lawnmower " + area + " --heading 1000", {"--heading", "[-360, 360] deg"}, true},
      {"follow --line ''", {"--line", "[1, 100000] m"}, true},
      {"follow --path ''", {"--path", "empty path"}, true},
      {"formation --line 100 --followers 0", {"--followers", "[1, 50]"}, true},
      {"formation --line 100 --followers 2.5", {"--followers", "[1, 50]"}, true},
      {"formation --line 100 --min-separation -1", {"--min-separation", "[0, 100] m"}, true},
      {"formation --line 100 --gather-from 1e5", {"--gather-from", "[0, 1000] m"}, true},
      {"formation --line 100 --duration -3", {"--duration", "[1, 86400] s"}, true},
      {"follow --line 100 --csv ''", {"--csv", "empty path"}},
      {"follow --line 100 --csv " + shoal::test::cli_scratch().string(), {"--csv", "is a folder"}},
      {"formation --line 100 --csv /no/such/folder/x.csv", {"--csv", "does not exist"}},
  };
  for (const auto& c : cases) expect_refused(c);
}

// A lawn-mower area or a waypoint file whose path would exceed 100 km is
// refused before anything is planned or run.
TEST(CliInput, PathsLongerThanTheLimitAreRefused) {
  const fs::path big = shoal::test::cli_scratch("huge_area.yaml");
  std::ofstream(big) << "polygon: [[0, 0], [50000, 0], [50000, 50000], [0, 50000]]\n";
  expect_refused({"follow --lawnmower " + big.string() + " --spacing 20", {"huge_area.yaml", "km long; at most 100 km"}, true});
  const fs::path wide = shoal::test::cli_scratch("wide_area.yaml");
  std::ofstream(wide) << "polygon: [[0, 0], [200000, 0], [200000, 10], [0, 10]]\n";
  expect_refused({"follow --lawnmower " + wide.string(), {"wide_area.yaml", "km across; at most 100 km"}, true});
  const fs::path far = shoal::test::cli_scratch("far_waypoints.yaml");
  std::ofstream(far) << "waypoints: [[0, 0], [90000, 0], [0, 1000]]\n";
  expect_refused({"formation --path " + far.string(), {"far_waypoints.yaml", "at most 100 km"}, true});
}

TEST(CliInput, VehicleStepRefusesValuesOutsideTheirRanges) {
  const std::string v = "vehicle step --vehicle " + kRoot + "/models/vehicles/paper_auv.yaml";
  const BadCase cases[] = {
      {v + " -F 1e6 -G 0 -T 1", {"--force", "[-10000, 10000] N"}},
      {v + " -F 0 -G -2e4 -T 1", {"--torque", "[-10000, 10000] N m"}},
      {v + " -F 0 -G 0 -T 5e7", {"--duration", "[0, 86400] s"}},
      {v + " -F 0 -G 0 -T -1", {"--duration", "[0, 86400] s"}},
      {v + " -F 0 -G 0 -T 1 --substep 0", {"--substep", "[0.001, 0.2] s"}},
      {v + " -F 0 -G 0 -T 1 --substep 1", {"--substep", "[0.001, 0.2] s"}},
      {v + " -F 0 -G 0 -T 1 --state 0,0,0,1.5,0,1000", {"--state r", "[-180, 180] deg/s"}},
      {v + " -F 0 -G 0 -T 1 --state 0,0,0,-1,0,0", {"--state u", "[0, 3] m/s"}},
      {v + " -F 0 -G 0 -T 1 --current 10,0", {"--current vx", "[-5, 5] m/s"}},
      {v + " -F 0 -G 0 -T 1 --current 0,0 --current-file x.yaml", {"--current and --current-file"}},
  };
  for (const auto& c : cases) expect_refused(c);
}

TEST(CliInput, DesignAndDesRefuseValuesOutsideTheirRanges) {
  const std::string g = kRoot + "/models/gains/mission.yaml";
  const fs::path out = shoal::test::cli_scratch("never_written_gains.yaml");
  fs::remove(out);
  const BadCase cases[] = {
      {"design verify " + g + " --runs -1", {"--runs", "[1, 1000000]"}},
      {"design verify " + g + " --runs 0", {"--runs", "[1, 1000000]"}},
      {"design verify " + g + " --seed -1", {"--seed", "[0, 18446744073709551615]"}},
      {"design verify " + g + " --duration 0", {"--duration", "[1, 86400] s"}},
      {"design verify " + g + " --settle 400", {"--settle", "less than --duration"}},
      {"design synth --out ''", {"--out", "empty path"}},
      {"design synth --out " + out.string() + " --evaluations 5", {"--evaluations", "[10, 100000]"}},
      {"design synth --out /no/such/folder/g.yaml", {"--out", "does not exist"}},
      {"des synth --plant " + kRoot + "/models/des/leader_plant.yaml --spec " + kRoot +
           "/models/des/leader_spec.yaml --max-states 0",
       {"--max-states", "[1, 4294967294]"}},
      {"des trim " + kRoot + "/models/des/leader_plant.yaml -o ''", {"--out", "empty path"}},
  };
  for (const auto& c : cases) expect_refused(c);
  EXPECT_FALSE(fs::exists(out));
}

// A failed run leaves an existing output file as it was.
TEST(CliInput, ARefusedRunLeavesAnExistingCsvUntouched) {
  const fs::path csv = shoal::test::cli_scratch("kept.csv");
  std::ofstream(csv) << "old";
  const Outcome r = run("follow --line 100 --duration 1e6 --csv " + csv.string());
  EXPECT_EQ(r.code, kBadInput);
  std::ifstream in(csv);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), {}), "old");
}

// ---- paths from any working folder -----------------------------------------------

TEST(CliInput, RelativePathsWorkFromAnotherWorkingFolder) {
  const fs::path dir = empty_folder("relative");
  {
    const Outcome r = run_in(dir, "follow --vehicle models/vehicles/paper_auv.yaml --gains models/gains/hand_tuned.yaml "
                                  "--line 100 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j["vehicle"]["name"], "paper_auv");
    EXPECT_EQ(fs::path(j["vehicle"]["file"].get<std::string>()), fs::path(kRoot) / "models/vehicles/paper_auv.yaml");
  }
  {
    const Outcome r = run_in(dir, "vehicle step --vehicle models/vehicles/paper_auv.yaml -F 0 -G 0 -T 1");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(json::parse(r.out)["vehicle"]["name"], "paper_auv");
  }
  {
    const Outcome r = run_in(dir, "design check models/gains/mission.yaml --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(json::parse(r.out)["ok"].get<bool>());
  }
  {
    const Outcome r = run_in(dir, "des info models/des/leader_plant.yaml --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(json::parse(r.out)["automata"][0]["states"], 7);
  }
}

// The working folder comes first: a file there is taken before the project's.
TEST(CliInput, TheWorkingFolderComesBeforeTheProject) {
  const fs::path dir = empty_folder("first");
  fs::create_directories(dir / "models/vehicles");
  std::ifstream in(kRoot + "/models/vehicles/paper_auv.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text.replace(text.find("name: paper_auv"), 15, "name: local_auv");
  std::ofstream(dir / "models/vehicles/paper_auv.yaml") << text;
  std::ofstream(dir / "area.yaml") << "polygon: [[0, 0], [100, 0], [100, 60], [0, 60]]\n";
  const Outcome r = run_in(dir, "follow --lawnmower area.yaml --spacing 30 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["vehicle"]["name"], "local_auv");  // the default --vehicle, found in the working folder
  EXPECT_GT(j["path_length"].get<double>(), 100.0);
}

TEST(CliInput, AMissingFileSaysWhereItLooked) {
  const fs::path dir = empty_folder("missing");
  const std::string here = fs::canonical(dir).string();
  struct Case {
    std::string args, option, file;
  } cases[] = {
      {"follow --line 100 --vehicle models/vehicles/nope.yaml", "--vehicle", "models/vehicles/nope.yaml"},
      {"formation --lawnmower nope_area.yaml", "--lawnmower", "nope_area.yaml"},
      {"design check models/gains/nope.yaml", "gains", "models/gains/nope.yaml"},
      {"vehicle step --vehicle models/vehicles/paper_auv.yaml -F 0 -G 0 -T 1 --current-file nope_current.yaml",
       "--current-file", "nope_current.yaml"},
      {"des info nope.gen", "file", "nope.gen"},
  };
  for (const auto& c : cases) {
    const Outcome r = run_in(dir, c.args);
    EXPECT_EQ(r.code, kBadInput) << c.args;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(c.option + ": cannot find"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("(looked in: " + c.file + ", "), std::string::npos) << r.err;  // the working folder
    EXPECT_NE(r.err.find(kRoot + "/" + c.file), std::string::npos) << r.err;            // the project's data
    EXPECT_NE(r.err.find("the working folder is " + here + ")"), std::string::npos) << r.err;
  }
}

// ---- exit 3: the command ran, its result is negative ------------------------------

TEST(CliInput, FollowThatStopsShortOfTheEndIsExitThreeWithItsReport) {
  const fs::path csv = shoal::test::cli_scratch("short.csv");
  fs::remove(csv);
  const Outcome r = run("follow --line 1000 --duration 300 --json --csv " + csv.string());
  EXPECT_EQ(r.code, kFailed) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("follow failed: the target did not reach the end of the path"), std::string::npos) << r.err;
  const json j = json::parse(r.out);
  EXPECT_FALSE(j["passed"].get<bool>());
  EXPECT_FALSE(j["reached_end"].get<bool>());
  ASSERT_EQ(j["failures"].size(), 1u) << r.out;
  const json& f = j["failures"][0];
  EXPECT_EQ(f["kind"], "end_not_reached");
  EXPECT_EQ(f["time"].get<double>(), 300.0);
  EXPECT_EQ(f["vehicles"], json::array({"AUV0"}));
  // 300 s at 1.5 m/s: the target covered at most 450 m of the 1000.
  EXPECT_GE(f["value"].get<double>(), 550.0 - 1e-6);
  EXPECT_LT(f["value"].get<double>(), 1000.0);
  EXPECT_TRUE(fs::exists(csv));  // results still written
}

// With no --duration the run covers the path: `follow --line 1000` reaches the end.
TEST(CliInput, FollowsDefaultDurationCoversThePath) {
  const Outcome r = run("follow --line 1000 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["passed"].get<bool>());
  EXPECT_TRUE(j["failures"].empty());
  EXPECT_TRUE(j["reached_end"].get<bool>());
  EXPECT_FALSE(j["duration_given"].get<bool>());
  EXPECT_EQ(j["duration"].get<double>(), std::ceil(1000 / 1.5 + 60));  // the nominal speed of hand_tuned.yaml
  EXPECT_EQ(j["target_short_of_end"].get<double>(), 0.0);
}

TEST(CliInput, FollowBeyondItsCrossTrackLimitIsExitThree) {
  const Outcome r = run("follow --line 400 --max-y1 0.001 --json");
  EXPECT_EQ(r.code, kFailed) << r.err;
  EXPECT_NE(r.err.find("above --max-y1 0.001 m"), std::string::npos) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["failures"].size(), 1u) << r.out;
  const json& f = j["failures"][0];
  EXPECT_EQ(f["kind"], "cross_track");
  EXPECT_EQ(f["value"].get<double>(), j["y1"]["max_abs"].get<double>());
  EXPECT_GT(f["value"].get<double>(), 0.001);
  EXPECT_GE(f["time"].get<double>(), 100.0);  // after the transient
}

TEST(CliInput, FormationTooCloseIsExitThreeWithTheVehiclesAndTheTime) {
  const Outcome r = run("formation --line 300 --min-separation 50 --json");
  EXPECT_EQ(r.code, kFailed) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("formation failed"), std::string::npos) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["failures"].size(), 1u) << r.out;
  const json& f = j["failures"][0];
  EXPECT_EQ(f["kind"], "separation");
  EXPECT_EQ(f["vehicles"].size(), 2u);
  EXPECT_EQ(f["value"].get<double>(), j["min_separation"].get<double>());
  EXPECT_LT(f["value"].get<double>(), 50.0);
  EXPECT_EQ(f["time"].get<double>(), j["min_separation_time"].get<double>());
  EXPECT_EQ(f["vehicles"], j["min_separation_vehicles"]);
  // The same run against the default 3 m passes.
  const Outcome ok = run("formation --line 300 --json");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(json::parse(ok.out)["passed"].get<bool>());
}

// Followers that never reach their slots: never kept, no figures, exit 3.
TEST(CliInput, AFormationNeverKeptIsReportedAsNeverKept) {
  const Outcome r = run("formation --line 1000 --gather-from 300 --duration 60 --json");
  EXPECT_EQ(r.code, kFailed) << r.err;
  const json j = json::parse(r.out);
  std::vector<std::string> kinds;
  for (const auto& f : j["failures"]) kinds.push_back(f["kind"]);
  EXPECT_EQ(std::count(kinds.begin(), kinds.end(), "never_kept"), 2) << r.out;
  for (const auto& f : j["failures"]) {
    if (f["kind"] != "never_kept") continue;
    EXPECT_TRUE(f["time"].is_null());
    EXPECT_TRUE(f["value"].is_null());
  }
  for (const auto& f : j["followers"]) {
    EXPECT_FALSE(f["kept"].get<bool>());
    EXPECT_TRUE(f["handover_time"].is_null());
    EXPECT_TRUE(f["ds"]["max_abs"].is_null());
    EXPECT_TRUE(f["ds"]["rms"].is_null());
    EXPECT_EQ(f["ds"]["samples"], 0);
  }
  const Outcome text = run("formation --line 1000 --gather-from 300 --duration 60");
  EXPECT_NE(text.out.find("AUV1: handover never; never kept the formation"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("verdict: FAILED"), std::string::npos) << text.out;
}

TEST(CliInput, DesignCheckNotCertifiedIsExitThree) {
  const Outcome r = run("design check " + kRoot + "/models/gains/reduced_box.yaml --json");
  EXPECT_EQ(r.code, kFailed) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("not certified: formation, avoidance, gathering"), std::string::npos) << r.err;
  const json j = json::parse(r.out);  // the report is printed in full
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_EQ(j["laws"].size(), 4u);
}

// A stored bound smaller than what the runs reach: an exceedance, exit 3.
TEST(CliInput, DesignVerifyExceedanceIsExitThree) {
  std::ifstream in(kRoot + "/models/gains/reduced_box.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string edited =
      std::regex_replace(text, std::regex(R"(\n        y1: 0\.0[0-9]*)"), "\n        y1: 1e-9", std::regex_constants::format_first_only);
  ASSERT_NE(edited, text);
  const fs::path g = shoal::test::cli_scratch("tiny_bound.yaml");
  std::ofstream(g) << edited;
  const Outcome r = run("design verify " + g.string() + " --vehicle " + kRoot + "/models/vehicles/paper_auv.yaml --uncertainty " +
                        kRoot + "/models/uncertainty/paper_auv_reduced.yaml --law path_following --runs 5 --json");
  EXPECT_EQ(r.code, kFailed) << r.err;
  EXPECT_NE(r.err.find("design verify"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("path_following"), std::string::npos) << r.err;
  const json j = json::parse(r.out);
  EXPECT_FALSE(j["passed"].get<bool>());
  EXPECT_GT(j["laws"][0]["exceedances"].get<int>(), 0);
}

// ---- no placeholders ---------------------------------------------------------------

// A 50 m lane is run in 33 s, before the 100 s transient: no steady-state sample.
TEST(CliInput, FiguresWithNoValueAreNullAndNotApplicable) {
  const Outcome r = run("follow --line 50 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* k : {"y1", "psi", "du", "s1"}) {
    EXPECT_TRUE(j[k]["max_abs"].is_null()) << k;
    EXPECT_TRUE(j[k]["rms"].is_null()) << k;
    EXPECT_EQ(j[k]["samples"], 0) << k;
  }
  const Outcome text = run("follow --line 50");
  EXPECT_NE(text.out.find("y1 n/a m, psi n/a deg"), std::string::npos) << text.out;
  for (const std::string& out : {r.out, text.out}) {
    EXPECT_EQ(out.find("e+300"), std::string::npos);
    EXPECT_EQ(out.find("1e300"), std::string::npos);
  }
  const Outcome f = run("formation --line 20 --duration 2 --json");
  const json fj = json::parse(f.out);
  EXPECT_TRUE(fj["leader"]["y1"]["max_abs"].is_null());
  EXPECT_TRUE(fj["followers"][0]["ds"]["max_abs"].is_null());
  EXPECT_TRUE(fj["followers"][0]["min_distance"].is_number());  // measured from the first period
  EXPECT_EQ(f.out.find("e+300"), std::string::npos) << f.out;
  const Outcome v = run("vehicle step --vehicle " + kRoot + "/models/vehicles/paper_auv.yaml -F 0 -G 0 -T 0");
  ASSERT_EQ(v.code, 0) << v.err;
  const json vj = json::parse(v.out);
  EXPECT_EQ(vj["integrator"]["substeps"], 0);
  EXPECT_TRUE(vj["integrator"]["substep"].is_null());
}

// ---- units ----------------------------------------------------------------------------

// Headings on the command line are degrees: a start heading of 90 deg runs along +y.
TEST(CliInput, VehicleStepStateHeadingIsInDegrees) {
  const std::string v = "vehicle step --vehicle " + kRoot + "/models/vehicles/paper_auv.yaml -F 0 -G 0 -T 10 --state ";
  const json east = json::parse(run(v + "0,0,0,1.5,0,0").out);
  const Outcome r = run(v + "0,0,90,1.5,0,0");
  ASSERT_EQ(r.code, 0) << r.err;
  const json north = json::parse(r.out);
  EXPECT_NEAR(north["initial"]["psi"].get<double>(), M_PI / 2, 1e-15);
  EXPECT_NEAR(north["initial"]["psi_deg"].get<double>(), 90, 1e-12);
  EXPECT_NEAR(north["final"]["y"].get<double>(), east["final"]["x"].get<double>(), 1e-9);
  EXPECT_NEAR(north["final"]["x"].get<double>(), 0, 1e-9);
  // The yaw rate in deg/s: 10 deg/s is 0.1745 rad/s.
  const json turning = json::parse(run(v + "0,0,0,1.5,0,10").out);
  EXPECT_NEAR(turning["initial"]["r"].get<double>(), 10 * M_PI / 180, 1e-15);
}

// A day of simulated time is integrated in sub-steps of at most --substep.
TEST(CliInput, VehicleStepIntegratesLongDurationsInSubsteps) {
  const Outcome r = run("vehicle step --vehicle " + kRoot + "/models/vehicles/paper_auv.yaml -F 100 -G 0 -T 86400 --state 0,0,0,1.5,0,0");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["integrator"]["substeps"], 4320000);
  EXPECT_LE(j["integrator"]["substep"].get<double>(), 0.02 * (1 + 1e-12));
  // Terminal speed of a constant force against quadratic drag: sqrt(F / -X_uu).
  EXPECT_NEAR(j["final"]["u"].get<double>(), std::sqrt(100 / 30.3), 1e-9);
}

TEST(CliInput, HelpShowsUnitsAndDefaults) {
  struct Case {
    std::string command;
    std::vector<std::string> must_show;
  } cases[] = {
      {"follow", {"--duration S", "[1, 86400] s", "path at the gains' nominal speed + 60 s", "--transient S=100",
                  "--spacing M=20", "--heading DEG=0", "[-360, 360] deg", "x,y,psi,u,v,r in m, m, deg, m/s, m/s, deg/s",
                  "--max-y1 M=5", "--seed N=1", "--vehicle FILE=models/vehicles/paper_auv.yaml", "Exit codes: 0", "3 "}},
      {"formation", {"--min-separation M=3", "--followers N=2", "--gather-from M=0", "[0, 100] m", "Exit codes: 0"}},
      {"vehicle step", {"--substep S=0.02", "[0.001, 0.2] s", "[-10000, 10000] N", "[0, 86400] s", "m, m, deg, m/s, m/s, deg/s"}},
      {"design verify", {"--runs N=200", "--duration S=300", "--settle S=150", "--seed N=1", "3 a bound was exceeded"}},
      {"design check", {"3 not certified"}},
      {"design synth", {"--evaluations N=400", "--start FILE=models/gains/hand_tuned.yaml"}},
      {"des synth", {"--max-states N=4294967294", "--name TEXT=supervisor"}},
  };
  for (const auto& c : cases) {
    const Outcome r = run(c.command + " --help");
    EXPECT_EQ(r.code, 0) << c.command;
    for (const auto& s : c.must_show) EXPECT_NE(r.out.find(s), std::string::npos) << c.command << ": '" << s << "'\n" << r.out;
  }
}

}  // namespace
