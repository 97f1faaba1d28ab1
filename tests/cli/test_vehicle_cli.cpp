// `shoal vehicle step` as users meet it: JSON with the final state, exit 2 and
// one message for bad input.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_util.h"

namespace {

namespace fs = std::filesystem;

using shoal::test::Outcome;

fs::path scratch_dir() { return shoal::test::cli_scratch(); }
Outcome shoal(const std::string& args) { return shoal::test::run_shoal(args); }

const std::string kVehicle = std::string(SHOAL_SOURCE_DIR) + "/models/vehicles/paper_auv.yaml";

// The number `key` of the "final" object of the output, parsed as JSON.
double final_value(const std::string& out, const std::string& key) {
  return nlohmann::json::parse(out).at("final").at(key).get<double>();
}

TEST(VehicleCli, StepPrintsTheFinalStateAsJson) {
  // Zero input from 1.5 m/s on a straight line: u(t) = u0 / (1 + k u0 t),
  // k = -X_uu / m_u = 30.3 / 2434, checkable by hand.
  const Outcome r = shoal("vehicle step --vehicle " + kVehicle + " --force 0 --torque 0 --duration 10 --state 0,0,0,1.5,0,0");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const double k = 30.3 / 2434, u0 = 1.5;
  EXPECT_NEAR(final_value(r.out, "u"), u0 / (1 + k * u0 * 10), 1e-9) << r.out;
  EXPECT_NEAR(final_value(r.out, "x"), std::log(1 + k * u0 * 10) / k, 1e-8) << r.out;
  EXPECT_EQ(final_value(r.out, "v"), 0);
  EXPECT_EQ(j["vehicle"]["stand_in"], true);
  EXPECT_EQ(j["input"]["torque"], 0.0);  // inputs echoed
  EXPECT_EQ(j["input"]["duration"], 10.0);
  EXPECT_EQ(j["integrator"]["substeps"], 500);
}

TEST(VehicleCli, UniformCurrentOption) {
  const Outcome r = shoal("vehicle step --vehicle " + kVehicle + " -F 0 -G 0 -T 100 --current 0.5,0 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const double k = 30.3 / 2434, vc = 0.5;
  EXPECT_NEAR(final_value(r.out, "u"), vc - vc / (1 + k * vc * 100), 1e-9) << r.out;
}

TEST(VehicleCli, BadInputIsOneMessageAndExitTwo) {
  const fs::path bad = scratch_dir() / "bad_vehicle.yaml";
  {
    std::ifstream in(kVehicle);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const std::size_t at = text.find("\nm: 2200");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 8, "\nm: -1  ");
    std::ofstream(bad) << text;
  }
  struct Case {
    std::string args, must_mention;
  } cases[] = {
      {"--vehicle " + bad.string() + " -F 0 -G 0 -T 1", bad.string() + ":13: mass m = -1"},
      {"--vehicle " + kVehicle + " -F 0 -G 0 -T 1 --state 1,2,3", "--state"},
      {"--vehicle " + kVehicle + " -F 0 -G 0 -T 1 --state 1,2,3,4,5,six", "--state"},
      {"--vehicle " + kVehicle + " -F 0 -G 0 -T -1", "--duration"},
      {"--vehicle " + kVehicle + " -F 0 -G 0 -T 1 --current 1", "--current"},
      {"--vehicle " + kVehicle + " -F 0 -T 1", "--torque"},
  };
  for (const auto& c : cases) {
    const Outcome r = shoal("vehicle step " + c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find(c.must_mention), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
