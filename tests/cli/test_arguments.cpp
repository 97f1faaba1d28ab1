// The command-line value parsers (cli/arguments.h) as functions: what they
// accept, what they refuse, and that every refusal is one InputError naming
// the option, the admissible range and its unit.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "cli/arguments.h"
#include "common/input_error.h"

namespace {

namespace fs = std::filesystem;
using shoal::InputError;
using shoal::cli::Range;

// The message of the InputError `f` throws; fails the test when it throws none.
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

TEST(CliArguments, NumbersInsideTheirRangeAreAccepted) {
  const Range r = Range::closed(0, 86400);
  EXPECT_EQ(shoal::cli::parse_number("--duration", "300", r, "s"), 300);
  EXPECT_EQ(shoal::cli::parse_number("--duration", "+1.5", r, "s"), 1.5);
  EXPECT_EQ(shoal::cli::parse_number("--duration", "1e3", r, "s"), 1000);
  EXPECT_EQ(shoal::cli::parse_number("--duration", "0", r, "s"), 0);       // closed ends belong to it
  EXPECT_EQ(shoal::cli::parse_number("--duration", "86400", r, "s"), 86400);
  EXPECT_EQ(shoal::cli::parse_number("--heading", "-360", Range::closed(-360, 360), "deg"), -360);
}

TEST(CliArguments, ARefusedNumberNamesTheOptionTheRangeAndTheUnit) {
  const Range r = Range::closed(1, 100000);
  const std::string m = refusal([&] { shoal::cli::parse_number("--line", "-5", r, "m"); });
  EXPECT_EQ(m, "--line: must be in [1, 100000] m, got -5");
  // The user's complaint: the largest double in the message.
  EXPECT_EQ(refusal([&] { shoal::cli::parse_number("--line", "1e308", r, "m"); }).find("1.79769"), std::string::npos);
  EXPECT_EQ(refusal([&] { shoal::cli::parse_number("--line", "fast", r, "m"); }),
            "--line: expected a number in [1, 100000] m, got 'fast'");
}

TEST(CliArguments, NonNumbersAndNonFiniteValuesAreRefused) {
  const Range all;  // (-inf, inf)
  for (const char* text : {"", " 1", "1 ", "0x10", "inf", "-inf", "nan", "1e400", "-1e400", "+-5", "++5", "--5",
                           "1,5", "1.5.2", "e5", "1e", "5m"}) {
    const std::string m = refusal([&] { shoal::cli::parse_number("--x", text, all, "m"); });
    EXPECT_EQ(m.rfind("--x: ", 0), 0u) << text << ": " << m;
  }
}

TEST(CliArguments, OpenEndsAreOutside) {
  const Range r = Range::positive_up_to(5);  // (0, 5]
  EXPECT_EQ(r.text(), "(0, 5]");
  EXPECT_NE(refusal([&] { shoal::cli::parse_number("--max-y1", "0", r, "m"); }).find("(0, 5] m"), std::string::npos);
  EXPECT_EQ(shoal::cli::parse_number("--max-y1", "5", r, "m"), 5);
  EXPECT_EQ(Range().text(), "(-inf, inf)");
  EXPECT_EQ(Range::closed(-1e7, 1e7).text(), "[-1e+07, 1e+07]");
}

TEST(CliArguments, ALongInputIsShortenedInTheMessage) {
  const std::string text(100000, '7');
  const std::string m = refusal([&] { shoal::cli::parse_number("--line", text, Range::closed(1, 100000), "m"); });
  EXPECT_LT(m.size(), 120u) << m;
  EXPECT_NE(m.find("..."), std::string::npos) << m;
}

TEST(CliArguments, SeedsAreWholeNumbersThatFit) {
  EXPECT_EQ(shoal::cli::parse_seed("--seed", "0"), 0u);
  EXPECT_EQ(shoal::cli::parse_seed("--seed", "18446744073709551615"), std::numeric_limits<std::uint64_t>::max());
  for (const char* text : {"-1", "18446744073709551616", "1.5", "", "+1", " 1", "1e3", "seven"}) {
    const std::string m = refusal([&] { shoal::cli::parse_seed("--seed", text); });
    EXPECT_NE(m.find("--seed: expected a whole number in [0, 18446744073709551615]"), std::string::npos) << text << m;
  }
}

TEST(CliArguments, IntegersInsideTheirBounds) {
  EXPECT_EQ(shoal::cli::parse_integer("--followers", "1", 1, 50), 1);
  EXPECT_EQ(shoal::cli::parse_integer("--followers", "50", 1, 50), 50);
  for (const char* text : {"0", "51", "2.5", "", "-1", "99999999999999999999"}) {
    EXPECT_NE(refusal([&] { shoal::cli::parse_integer("--followers", text, 1, 50); }).find("--followers: expected a whole number in [1, 50]"),
              std::string::npos)
        << text;
  }
}

TEST(CliArguments, ListsNameTheComponentThatIsOutOfRange) {
  const std::vector<shoal::cli::Component> state{{"x", Range::closed(-10, 10), "m"}, {"psi", Range::closed(-360, 360), "deg"}};
  const auto v = shoal::cli::parse_list("--state", "1,90", state);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[1], 90);
  EXPECT_EQ(refusal([&] { shoal::cli::parse_list("--state", "1,400", state); }),
            "--state psi: must be in [-360, 360] deg, got 400");
  EXPECT_EQ(refusal([&] { shoal::cli::parse_list("--state", "1", state); }),
            "--state: expected 2 comma-separated numbers x,psi, got 1 in '1'");
  EXPECT_NE(refusal([&] { shoal::cli::parse_list("--state", "1,", state); }).find("--state psi"), std::string::npos);
}

// Runs `f` with the working folder set to a fresh empty folder, then restores it.
template <class F>
void in_empty_folder(const std::string& name, F&& f) {
  const fs::path before = fs::current_path();
  const fs::path dir = fs::temp_directory_path() / ("shoal_args_" + name + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::current_path(dir);
  try {
    f(dir);
  } catch (...) {
    fs::current_path(before);
    fs::remove_all(dir);
    throw;
  }
  fs::current_path(before);
  fs::remove_all(dir);
}

TEST(CliArguments, RelativeInputsAreFoundInTheWorkingFolderThenTheProject) {
  in_empty_folder("resolve", [](const fs::path& dir) {
    // Not in the working folder: the project's copy.
    const auto r = shoal::cli::resolve_input("--vehicle", "models/vehicles/paper_auv.yaml");
    EXPECT_EQ(fs::path(r.location), fs::path(SHOAL_SOURCE_DIR) / "models/vehicles/paper_auv.yaml");
    EXPECT_NE(r.text.find("max_speed"), std::string::npos);
    EXPECT_EQ(fs::path(shoal::cli::resolve_input_path("gains", "models/gains/mission.yaml")),
              fs::path(SHOAL_SOURCE_DIR) / "models/gains/mission.yaml");
    // In the working folder: that one first.
    fs::create_directories(dir / "models/vehicles");
    std::ofstream(dir / "models/vehicles/paper_auv.yaml") << "local copy\n";
    EXPECT_EQ(shoal::cli::resolve_input("--vehicle", "models/vehicles/paper_auv.yaml").text, "local copy\n");
    EXPECT_EQ(shoal::cli::resolve_input_path("--vehicle", "models/vehicles/paper_auv.yaml"), "models/vehicles/paper_auv.yaml");
  });
}

TEST(CliArguments, AMissingInputSaysWhereItLooked) {
  in_empty_folder("missing", [](const fs::path& dir) {
    const std::string m = refusal([] { shoal::cli::resolve_input("--vehicle", "models/vehicles/nope.yaml"); });
    // The scenario reader's search list, then the working folder named.
    const std::string listed = "--vehicle: cannot find 'models/vehicles/nope.yaml' (looked in: models/vehicles/nope.yaml, " +
                               (fs::path(SHOAL_SOURCE_DIR) / "models/vehicles/nope.yaml").string() +
                               ", the built-in copies; the working folder is " + fs::canonical(dir).string() + ")";
    EXPECT_EQ(m, listed);
    const std::string p = refusal([] { shoal::cli::resolve_input_path("gains", "g.yaml"); });
    EXPECT_EQ(p, "gains: cannot find the file 'g.yaml' (looked in: g.yaml, " + (fs::path(SHOAL_SOURCE_DIR) / "g.yaml").string() +
                     "; the working folder is " + fs::canonical(dir).string() + ")");
    // An absolute path is looked for only there.
    const std::string a = refusal([&] { shoal::cli::resolve_input_path("gains", (dir / "g.yaml").string()); });
    EXPECT_EQ(a, "gains: cannot find the file '" + (dir / "g.yaml").string() + "' (looked in: " + (dir / "g.yaml").string() + ")");
    EXPECT_NE(refusal([] { shoal::cli::resolve_input("--path", ""); }).find("--path: empty path"), std::string::npos);
  });
}

TEST(CliArguments, OutputPathsMustNameAFileInAFolderThatExists) {
  in_empty_folder("output", [](const fs::path& dir) {
    EXPECT_NE(refusal([] { shoal::cli::check_output_path("--csv", ""); }).find("--csv: empty path"), std::string::npos);
    EXPECT_NE(refusal([&] { shoal::cli::check_output_path("--csv", dir.string()); }).find("is a folder"), std::string::npos);
    EXPECT_NE(refusal([] { shoal::cli::check_output_path("--csv", "no_such_folder/x.csv"); }).find("does not exist"),
              std::string::npos);
    EXPECT_NO_THROW(shoal::cli::check_output_path("--csv", "x.csv"));
    EXPECT_NO_THROW(shoal::cli::check_output_path("--csv", (dir / "x.csv").string()));
    EXPECT_FALSE(fs::exists(dir / "x.csv"));  // checked, not created
  });
}

}  // namespace
