#pragma once
// A result folder that never costs the user data (the rules of `cp`, `rsync`
// and `git` users expect): shoal writes into a fresh temporary sibling that
// carries its marker file, and moves it into place only when every file is
// written. It replaces nothing but an empty folder or, when asked, a folder
// that carries its marker: a file, a device, a link, a folder of the user's,
// the working folder or one of its parents are refused, --force or not.
// An interrupted run leaves the old result (or none) in place, and at worst
// a temporary sibling named ".NAME.shoal-tmp-XXXXXX".
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace shoal::report {

class ResultFolder {
 public:
  // The marker file every result folder holds; its first line is kMarkerText.
  static constexpr const char* kMarker = ".shoal-result";
  static constexpr const char* kMarkerText = "shoal result folder";

  // Checks that `target` may receive a result (shoal::InputError naming
  // `option` and --force otherwise). replace_result: an earlier shoal result
  // there may be replaced (--force, or the default path under out/).
  ResultFolder(const std::filesystem::path& target, std::string option, bool replace_result);
  ~ResultFolder();  // removes the temporary folder unless committed
  ResultFolder(const ResultFolder&) = delete;
  ResultFolder& operator=(const ResultFolder&) = delete;

  // The folder to write into: the temporary sibling, created (with the
  // marker) on the first call.
  const std::filesystem::path& staging();
  // Checks the target again, lists the files written in the marker, and
  // moves the staging folder into place (an atomic exchange where the file
  // system allows it). If the move fails, std::runtime_error (exit 1) names
  // the staging folder, which is kept with the finished result.
  void commit();

  const std::filesystem::path& target() const { return target_; }
  static bool is_result_folder(const std::filesystem::path& p);
  // Entries of a result folder other than the marker and the files it lists.
  static std::vector<std::string> foreign_entries(const std::filesystem::path& p);

 private:
  void check() const;

  std::filesystem::path target_, staging_;
  std::string given_;  // as the user wrote it, for messages
  std::vector<std::filesystem::path> created_;  // parent folders staging() created, outermost first
  std::string option_;
  bool replace_result_;
  bool committed_ = false;
};

// A scenario name as one folder name: letters, digits, '_' and '-' kept,
// everything else (dots, slashes, spaces) becomes '_'; never empty, at most
// 80 characters. "../../x" -> "______x".
std::string folder_name(std::string_view name);

}  // namespace shoal::report
