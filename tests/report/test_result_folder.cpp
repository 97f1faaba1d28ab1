// ResultFolder: nothing is deleted that shoal did not create; a result
// appears whole or not at all.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/input_error.h"
#include "report/result_folder.h"

namespace {

namespace fs = std::filesystem;
using shoal::report::ResultFolder;

fs::path fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("shoal_result_folder_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// The message of the InputError `f` throws ("" if none).
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const shoal::InputError& e) {
    return e.what();
  }
  return "";
}

int entries(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(ResultFolder, WritesANewFolderWithTheMarkerAndNothingBeside) {
  const fs::path root = fresh("new");
  {
    ResultFolder f(root / "res", "--out", false);
    put(f.staging() / "a.txt", "A");
    EXPECT_FALSE(fs::exists(root / "res"));  // nothing in place before commit
    f.commit();
  }
  EXPECT_EQ(read(root / "res" / "a.txt"), "A");
  EXPECT_TRUE(ResultFolder::is_result_folder(root / "res"));
  EXPECT_EQ(entries(root), 1);  // no temporary sibling left
}

TEST(ResultFolder, AnUncommittedRunLeavesTheOldResultAndNoTrace) {
  const fs::path root = fresh("interrupted");
  {
    ResultFolder f(root / "res", "--out", false);
    put(f.staging() / "a.txt", "old");
    f.commit();
  }
  {
    ResultFolder f(root / "res", "--out", true);
    put(f.staging() / "a.txt", "new, half written");
    // no commit: the run stops here (an exception, a failed write)
  }
  EXPECT_EQ(read(root / "res" / "a.txt"), "old");
  EXPECT_EQ(entries(root), 1);
}

TEST(ResultFolder, ForceReplacesOnlyAnEarlierResultWhole) {
  const fs::path root = fresh("force");
  {
    ResultFolder f(root / "res", "--out", false);
    put(f.staging() / "old_only.txt", "x");
    f.commit();
  }
  const std::string without = refusal([&] { ResultFolder f(root / "res", "--out", false); });
  EXPECT_NE(without.find("holds an earlier shoal result"), std::string::npos) << without;
  EXPECT_NE(without.find("--force"), std::string::npos) << without;
  {
    ResultFolder f(root / "res", "--out", true);
    put(f.staging() / "new.txt", "y");
    f.commit();
  }
  EXPECT_FALSE(fs::exists(root / "res" / "old_only.txt"));  // replaced, not merged
  EXPECT_EQ(read(root / "res" / "new.txt"), "y");
  EXPECT_EQ(entries(root), 1);
}

TEST(ResultFolder, RefusesEverythingShoalDidNotCreate) {
  const fs::path root = fresh("refuse");
  fs::create_directories(root / "mine");
  put(root / "mine" / "thesis.tex", "years of work");
  put(root / "file.txt", "data");
  fs::create_symlink(root / "mine", root / "link");
  for (const bool force : {false, true}) {
    for (const char* name : {"mine", "mine/", "file.txt", "link"}) {
      SCOPED_TRACE(std::string(name) + (force ? " --force" : ""));
      const std::string why = refusal([&] { ResultFolder f(root / name, "--out", force); });
      EXPECT_NE(why.find("--out: "), std::string::npos) << why;
      EXPECT_NE(why.find("--force"), std::string::npos) << why;
    }
  }
  // A marker written by someone else's hand is not enough: its text must match.
  put(root / "mine" / ResultFolder::kMarker, "not shoal's\n");
  EXPECT_NE(refusal([&] { ResultFolder f(root / "mine", "--out", true); }), "");
  EXPECT_EQ(read(root / "mine" / "thesis.tex"), "years of work");
  EXPECT_EQ(read(root / "file.txt"), "data");
  EXPECT_TRUE(fs::is_symlink(root / "link"));
}

TEST(ResultFolder, RefusesTheWorkingFolderItsParentsAndTheRoot) {
  const fs::path root = fresh("cwd");
  put(root / "keep.txt", "k");
  const fs::path before = fs::current_path();
  fs::current_path(root);
  for (const char* p : {".", "./", "..", "/", ""}) {
    SCOPED_TRACE(p);
    EXPECT_NE(refusal([&] { ResultFolder f(p, "--out", true); }), "");
  }
  fs::current_path(before);
  EXPECT_EQ(read(root / "keep.txt"), "k");
}

TEST(ResultFolder, AnEmptyFolderMayReceiveAResult) {
  const fs::path root = fresh("empty");
  fs::create_directories(root / "res");
  ResultFolder f(root / "res/", "--out", false);
  put(f.staging() / "a.txt", "A");
  f.commit();
  EXPECT_EQ(read(root / "res" / "a.txt"), "A");
  EXPECT_EQ(entries(root), 1);
}

TEST(ResultFolder, TheTargetIsCheckedAgainAtCommit) {
  const fs::path root = fresh("race");
  ResultFolder f(root / "res", "--out", true);
  put(f.staging() / "a.txt", "A");
  fs::create_directories(root / "res");
  put(root / "res" / "theirs.txt", "T");  // appeared while the run took place
  EXPECT_NE(refusal([&] { f.commit(); }), "");
  EXPECT_EQ(read(root / "res" / "theirs.txt"), "T");
}

TEST(ResultFolder, FolderNamesStayOneFolderDeep) {
  EXPECT_EQ(shoal::report::folder_name("paper_sec4"), "paper_sec4");
  EXPECT_EQ(shoal::report::folder_name("../../x"), "______x");
  EXPECT_EQ(shoal::report::folder_name("/etc"), "_etc");
  EXPECT_EQ(shoal::report::folder_name(""), "scenario");
  EXPECT_EQ(shoal::report::folder_name(std::string(500, 'a')).size(), 80u);
  for (const char* n : {"..", ".", "a/b", "a\\b", "~", "x y"}) {
    const std::string f = shoal::report::folder_name(n);
    EXPECT_EQ(f.find_first_of("./\\ "), std::string::npos) << n;
  }
}

}  // namespace

namespace {

TEST(ResultFolder, AFileTheUserAddedToAResultIsNeverDeleted) {
  const fs::path root = fresh("added");
  {
    ResultFolder f(root / "res", "--out", false);
    put(f.staging() / "a.txt", "A");
    f.commit();
  }
  put(root / "res" / "notes.ipynb", "the user's");
  const std::string why = refusal([&] { ResultFolder f(root / "res", "--out", true); });
  EXPECT_NE(why.find("'notes.ipynb'"), std::string::npos) << why;
  EXPECT_EQ(read(root / "res" / "notes.ipynb"), "the user's");
  EXPECT_EQ(ResultFolder::foreign_entries(root / "res"), std::vector<std::string>{"notes.ipynb"});
}

TEST(ResultFolder, AReplacedFolderKeepsItsPermissions) {
  const fs::path root = fresh("perms");
  fs::create_directories(root / "private");
  fs::permissions(root / "private", fs::perms::owner_all);
  {
    ResultFolder f(root / "private", "--out", false);
    put(f.staging() / "a.txt", "A");
    f.commit();
  }
  EXPECT_EQ(fs::status(root / "private").permissions() & fs::perms::all, fs::perms::owner_all);
}

TEST(ResultFolder, FoldersCreatedForAResultThatNeverCameAreRemoved) {
  const fs::path root = fresh("parents");
  {
    ResultFolder f(root / "a" / "b" / "res", "--out", false);
    put(f.staging() / "x.txt", "x");
  }
  EXPECT_FALSE(fs::exists(root / "a"));
}

}  // namespace
