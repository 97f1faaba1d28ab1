// `shoal design check|verify` as users meet them: a certificate that holds
// passes, a destabilizing gain set is refused with rho(M) >= 1 reported and
// exit 3 (not certified), bad input is one message and exit 2.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_util.h"

namespace {

using shoal::test::run_shoal;

const std::string kRoot = SHOAL_SOURCE_DIR;
// The reduced box's gains: path following certified, the others hand-tuned.
const std::string kShipped = kRoot + "/models/gains/reduced_box.yaml";

TEST(DesignCli, ReducedBoxPathFollowingCertificateRechecks) {
  const auto r = run_shoal("design check " + kShipped + " --json");
  // The other three laws do not certify yet (docs/design.md): exit 3.
  EXPECT_EQ(r.code, 3) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["laws"][0]["law"], "path_following") << r.out;
  EXPECT_TRUE(j["laws"][0]["valid"].get<bool>()) << r.out;
  EXPECT_TRUE(j["laws"][0]["ok"].get<bool>()) << r.out;
  EXPECT_LT(j["laws"][0]["rho"].get<double>(), 1.0);
  EXPECT_GT(j["laws"][0]["bounds"]["y1"].get<double>(), 0.0);
}

TEST(DesignCli, DestabilizingGainsAreRefusedWithRhoReported) {
  std::ifstream in(kRoot + "/models/gains/hand_tuned.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  // k1 > 0 pushes the vehicle away from its target.
  text = std::regex_replace(text, std::regex(R"(\n  k1: -219)"), "\n  k1: 400");
  const auto path = shoal::test::cli_scratch("destabilizing.yaml");
  std::ofstream(path) << text;
  const auto r = run_shoal("design check " + path.string() + " --uncertainty " + kRoot +
                           "/models/uncertainty/paper_auv_reduced.yaml");
  EXPECT_EQ(r.code, 3) << r.err;
  const std::smatch m = [&] {
    std::smatch s;
    std::regex_search(r.out, s, std::regex(R"(path_following\s+NOT certified\s+rho\(M\) ([0-9.]+))"));
    return s;
  }();
  ASSERT_EQ(m.size(), 2u) << r.out;
  EXPECT_GE(std::stod(m[1].str()), 1.0) << r.out;
  EXPECT_NE(r.out.find(">= 1: no robust dissipativity"), std::string::npos) << r.out;
}

TEST(DesignCli, BadUncertaintyFileIsOneMessageAndExitTwo) {
  std::ifstream in(kRoot + "/models/uncertainty/paper_auv_reduced.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text = std::regex_replace(text, std::regex(R"(\n  N_ur: [0-9.]+)"), "\n  N_ur: fast");
  const auto path = shoal::test::cli_scratch("bad_box.yaml");
  std::ofstream(path) << text;
  const auto r = run_shoal("design check " + kRoot + "/models/gains/hand_tuned.yaml --uncertainty " + path.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("coefficients.N_ur"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad_box.yaml"), std::string::npos) << r.err;
}

TEST(DesignCli, VerifyPathFollowingFindsNoErrorAboveItsBound) {
  const auto r = run_shoal("design verify " + kShipped + " --law path_following --runs 200 --json");
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["laws"].size(), 1u);
  EXPECT_TRUE(j["laws"][0]["passed"].get<bool>()) << r.out;
  EXPECT_EQ(j["laws"][0]["exceedances"].get<int>(), 0) << r.out;
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  for (const auto& v : j["laws"][0]["variables"]) EXPECT_LE(v["observed"].get<double>(), v["certified"].get<double>());
}

// From the edge of the start set the errors stay inside the transient
// bounds at every sample, and inside the window bounds from the
// certificate's entry time on (the shipped certificate is a window one).
TEST(DesignCli, VerifyPathFollowingHoldsFromTheEdgeOfTheSet) {
  const auto r = run_shoal("design verify " + kShipped + " --law path_following --runs 100 --settle 0 --json");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& law = j["laws"][0];
  ASSERT_EQ(law["variables"].size(), 12u);  // s1 du y1 psi dr v, in steady state and from t = 0
  EXPECT_GT(law["settle"].get<double>(), 0.0);  // raised to the entry time
  for (const auto& v : law["variables"]) {
    EXPECT_LE(v["observed"].get<double>(), v["certified"].get<double>()) << v["name"];
    // From the edge, the largest error is a sizeable part of the transient bound.
    if (v["name"].get<std::string>().find("from t=0") != std::string::npos) {
      EXPECT_GT(v["observed"].get<double>(), 0.3 * v["certified"].get<double>()) << v["name"];
    }
  }
}

// The gains `shoal run` uses (scenarios/*.yaml name this file), written by
// `synth` on models/uncertainty/paper_auv_small.yaml: all four laws are
// certified there.
const std::string kSmallBox = kRoot + "/models/gains/mission.yaml";

std::string small_box_text() {
  std::ifstream in(kSmallBox);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// `design check` of an edited copy of the small box's gains file, against
// the vehicle and box it was written for.
shoal::test::Outcome check_edited_small_box(const std::string& edited, const std::string& name) {
  const auto path = shoal::test::cli_scratch(name);
  std::ofstream(path) << edited;
  return run_shoal("design check " + path.string() + " --vehicle " + kRoot + "/models/vehicles/paper_auv.yaml --uncertainty " +
                   kRoot + "/models/uncertainty/paper_auv_small.yaml");
}

TEST(DesignCli, MissionCertificatesRecheck) {
  const auto r = run_shoal("design check " + kSmallBox + " --json");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["laws"].size(), 4u) << r.out;
  for (int i : {0, 1, 2, 3}) {
    EXPECT_TRUE(j["laws"][i]["valid"].get<bool>()) << j["laws"][i]["law"];
    EXPECT_TRUE(j["laws"][i]["ok"].get<bool>()) << j["laws"][i]["law"];
  }
  EXPECT_EQ(j["laws"][1]["law"], "formation");
  EXPECT_GT(j["laws"][1]["bounds"]["ds"].get<double>(), 0.0);
  // Entered from a share of the stated start shape (formation_start, ds
  // 0.2 m), not from a fraction of its own window bound.
  const double share = j["laws"][1]["start_share"].get<double>();
  EXPECT_GT(share, 0.0);
  EXPECT_LE(share, 1.0);
  EXPECT_NEAR(j["laws"][1]["start"]["ds"].get<double>(), share * 0.2, 1e-9);
  EXPECT_EQ(j["laws"][2]["law"], "avoidance");
  EXPECT_GT(j["laws"][2]["bounds"]["ds"].get<double>(), 0.0);
  EXPECT_EQ(j["laws"][3]["law"], "gathering");
  // Its window set inside the handover set (1.5 m from the slot), reached
  // from the stated initial offset (2 m along, 2 m across) within its periods.
  EXPECT_LT(std::hypot(j["laws"][3]["bounds"]["a"].get<double>(), j["laws"][3]["bounds"]["c"].get<double>()), 1.5);
  EXPECT_GT(j["laws"][3]["periods"].get<int>(), 0);
}

// The certificate echoes formation keeping's start shape with the rest of
// the box: checked against a box whose shape differs, it fails.
TEST(DesignCli, AStartShapeOtherThanTheCertificatesDoesNotCheck) {
  std::ifstream in(kRoot + "/models/uncertainty/paper_auv_small.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string edited = std::regex_replace(text, std::regex(R"(\n  ds: 0\.2\n)"), "\n  ds: 0.3\n");
  ASSERT_NE(edited, text);
  const auto path = shoal::test::cli_scratch("other_start_shape.yaml");
  std::ofstream(path) << edited;
  const auto r = run_shoal("design check " + kSmallBox + " --vehicle " + kRoot + "/models/vehicles/paper_auv.yaml --uncertainty " +
                           path.string());
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("the box echoed in the certificate differs"), std::string::npos) << r.out;
}

// A sector bound makes the input gain vary from period to period, so a
// certificate cut into pieces of that gain (a union that holds only while
// the gain stays in one piece) is refused, however the file is edited.
TEST(DesignCli, SectorBoundCertificateCutIntoGainPiecesIsRefused) {
  const std::string text = small_box_text();
  std::string edited = std::regex_replace(text, std::regex(R"((\n    formation:\n(?:      .*\n)*?)      subdivisions: 1\n      cuts: \[1, 1\])"),
                                          "$1      subdivisions: 4\n      cuts: [4, 4]");
  ASSERT_NE(edited, text);
  const std::string before = edited;
  edited = std::regex_replace(edited, std::regex(R"((\n    formation:\n(?:      .*\n|        .*\n)*?      torque_share: [0-9.e-]+\n))"),
                              "$1      sector: [1.01, 1.01]\n");
  ASSERT_NE(edited, before);
  const auto r = check_edited_small_box(edited, "sector_cut.yaml");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.out.find("FAIL formation"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the stored cuts are not the model's"), std::string::npos) << r.out;
}

// `design verify` of one small-box law with 200 runs: exit 0, passed, the
// expected number of variables, each observed above zero and at most its
// bound. Returns the law's JSON for the test's own checks.
nlohmann::json verify_small_box_law(const std::string& law_name, std::size_t variables) {
  const auto r = run_shoal("design verify " + kSmallBox + " --law " + law_name + " --runs 200 --json");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const nlohmann::json law = j["laws"][0];
  EXPECT_TRUE(law["passed"].get<bool>()) << r.out;
  EXPECT_EQ(law["variables"].size(), variables) << r.out;
  for (const auto& v : law["variables"]) {
    EXPECT_LE(v["observed"].get<double>(), v["certified"].get<double>()) << v["name"];
    EXPECT_GT(v["observed"].get<double>(), 0.0) << v["name"];
  }
  return law;
}

// Formation keeping has the sway in its model too (design/formation_model.cpp):
// no error above its bound in steady state (from the entry time) or from t = 0.
TEST(DesignCli, VerifyFormationFindsNoErrorAboveItsBound) {
  verify_small_box_law("formation", 12);  // ds dV dtheta dpsi r v, in steady state and from t = 0
}

// Avoidance in formation, like path following, has the sway in its model:
// no error above its bound, in steady state and from t = 0.
TEST(DesignCli, VerifyAvoidanceFindsNoErrorAboveItsBound) {
  verify_small_box_law("avoidance", 14);  // s1 du ds y1 psi dr v, in steady state and from t = 0
}

// A gathering certificate edited into a plain one (its bounds would then
// hold from t = 0, from the stated start) is refused: the recomputation is a
// window certificate, and the forms must match.
TEST(DesignCli, GatheringCertificateEditedOutOfItsWindowFormIsRefused) {
  const std::string text = small_box_text();
  const std::string edited = std::regex_replace(
      text, std::regex(R"((\n      admissible_periods: [0-9]+\n)      window: true\n      transient:\n(?:        .*\n)+)"),
      "$1      window: false\n");
  ASSERT_NE(edited, text);
  const auto r = check_edited_small_box(edited, "gathering_not_window.yaml");
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL gathering"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not a window certificate"), std::string::npos) << r.out;
}

// synth --set replaces a value of the start file before the search; an
// override naming no value of the file is one message naming it, exit 2,
// and no file written.
TEST(DesignCli, SynthOverrideOfAnUnknownKeyIsRefused) {
  const auto out = shoal::test::cli_scratch("override.yaml");
  std::filesystem::remove(out);
  const auto r = run_shoal("design synth --uncertainty " + kRoot +
                           "/models/uncertainty/paper_auv_small.yaml --set gathering.keep_clearance=8 --out " +
                           out.string() + " --evaluations 10");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("gathering.keep_clearance"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Gathering from the edge of its initial set (2 m along, 2 m across the
// slot): its states within their transient bounds at every sample and
// within the window bounds after the entry time, and every run inside the
// admissible set within the certified number of periods.
TEST(DesignCli, VerifyGatheringFindsNoErrorAboveItsBound) {
  const nlohmann::json law = verify_small_box_law("gathering", 13);  // a c dV dpsi r v, in steady state and from t = 0; periods
  // The runs start on the edge of the initial set: the offsets from t = 0 are its size.
  ASSERT_GT(law["variables"].size(), 6u);
  EXPECT_NEAR(law["variables"][6]["observed"].get<double>(), 2.0, 1e-6);
}

}  // namespace

namespace {

// A certificate edited by hand is caught: a bound made smaller than the
// recomputation gives, or a box that is not the one it was made for.
TEST(DesignCli, AnEditedCertificateDoesNotCheck) {
  std::ifstream in(kShipped);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string flags = " --vehicle " + kRoot + "/models/vehicles/paper_auv.yaml --uncertainty " + kRoot +
                            "/models/uncertainty/paper_auv_reduced.yaml";
  {
    const auto path = shoal::test::cli_scratch("unchanged.yaml");
    std::ofstream(path) << text;
    const auto r = run_shoal("design check " + path.string() + flags + " --json");
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["laws"][0]["ok"].get<bool>()) << r.out;  // the copy itself checks
  }
  {
    const std::string edited =
        std::regex_replace(text, std::regex(R"(\n        y1: 0\.0[0-9]*)"), "\n        y1: 0.001", std::regex_constants::format_first_only);
    ASSERT_NE(edited, text);
    const auto path = shoal::test::cli_scratch("smaller_bound.yaml");
    std::ofstream(path) << edited;
    const auto r = run_shoal("design check " + path.string() + flags);
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.out.find("FAIL path_following"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("bound on y1"), std::string::npos) << r.out;
  }
  {
    // The same file checked against the example box (not the one it echoes).
    const auto path = shoal::test::cli_scratch("unchanged.yaml");
    const auto r = run_shoal("design check " + path.string() + " --vehicle " + kRoot +
                             "/models/vehicles/paper_auv.yaml --uncertainty " + kRoot +
                             "/models/uncertainty/paper_auv.yaml");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.out.find("differs from the uncertainty file"), std::string::npos) << r.out;
  }
}

}  // namespace
