#include "report/result_folder.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <stdlib.h>

#include <fmt/format.h>

#include "common/input_error.h"

namespace shoal::report {

namespace fs = std::filesystem;

namespace {

// The absolute, normal form without a trailing separator ("dir/" -> "dir").
fs::path normal_target(const fs::path& p) {
  fs::path a = fs::absolute(p).lexically_normal();
  if (!a.has_filename() && a.has_relative_path()) a = a.parent_path();
  return a;
}

bool is_within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

bool empty_folder(const fs::path& p) {
  std::error_code ec;
  return fs::is_empty(p, ec) && !ec;
}

// Linux's renameat2 (glibc >= 2.28): swap two paths atomically, or move
// without replacing. Falls back to rename where the file system lacks it.
int rename2(const fs::path& from, const fs::path& to, unsigned flags) {
  return ::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), flags);
}

}  // namespace

bool ResultFolder::is_result_folder(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(p, ec))) return false;
  const fs::path marker = p / kMarker;
  if (!fs::is_regular_file(fs::symlink_status(marker, ec))) return false;
  std::ifstream in(marker);
  std::string first;
  std::getline(in, first);
  return first == kMarkerText;
}

// The entries of a result folder that shoal did not write: everything but
// the marker and the files the marker lists (written at commit).
std::vector<std::string> ResultFolder::foreign_entries(const fs::path& p) {
  std::vector<std::string> listed{kMarker};
  std::ifstream in(p / kMarker);
  std::string line;
  std::getline(in, line);  // the marker text
  bool any = false;
  while (std::getline(in, line)) {
    listed.push_back(line);
    any = true;
  }
  // A marker of the first builds (2026-12-20) lists nothing: the six files
  // every `shoal run` wrote then.
  if (!any) {
    for (const char* f : {"trajectories.csv", "events.csv", "scenario.yaml", "summary.json", "figure.svg", "figure.png"}) {
      listed.push_back(f);
    }
  }
  std::vector<std::string> foreign;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(p, ec)) {
    const std::string name = e.path().filename().string();
    if (std::find(listed.begin(), listed.end(), name) == listed.end()) foreign.push_back(name);
  }
  return foreign;
}

ResultFolder::ResultFolder(const fs::path& target, std::string option, bool replace_result)
    : option_(std::move(option)), replace_result_(replace_result) {
  if (target.empty()) throw InputError("", 0, fmt::format("{}: empty path", option_));
  target_ = normal_target(target);
  given_ = target.string();
  check();
}

ResultFolder::~ResultFolder() {
  if (committed_) return;
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) fs::remove(*it, ec);  // only if empty
}

void ResultFolder::check() const {
  const std::string shown =
      given_ == target_.string() ? fmt::format("'{}'", given_) : fmt::format("'{}' ({})", given_, target_.string());
  auto refuse = [&](const std::string& why) { throw InputError("", 0, fmt::format("{}: {} {}", option_, shown, why)); };
  std::error_code ec;
  if (!target_.has_relative_path()) refuse("is the file system's root; shoal writes a result only into a new folder");
  // The working folder, and the target, as the kernel resolves them
  // (symbolic links followed): a textual comparison misses a link.
  const fs::path cwd = fs::current_path(ec);
  const fs::path resolved = fs::weakly_canonical(target_, ec);
  if (!cwd.empty() && (is_within(cwd.lexically_normal(), target_) || (!ec && is_within(cwd, resolved)))) {
    refuse("is the working folder or contains it; choose a new path (--force replaces only shoal's own result folders)");
  }
  const fs::file_status st = fs::symlink_status(target_, ec);
  if (!fs::exists(st)) return;
  if (fs::is_symlink(st)) refuse("is a symbolic link; shoal will not replace it (--force replaces only shoal's own result folders)");
  if (!fs::is_directory(st)) {
    refuse(fmt::format("exists and is {}, not a folder; shoal will not replace it (--force replaces only shoal's own "
                       "result folders)",
                       fs::is_regular_file(st) ? "a file" : "a special file"));
  }
  if (empty_folder(target_)) return;
  if (!is_result_folder(target_)) {
    refuse(fmt::format("exists, is not empty and is not a shoal result folder (no {}); shoal will not replace it, "
                       "even with --force: choose a new path",
                       kMarker));
  }
  if (!replace_result_) refuse("holds an earlier shoal result; add --force to replace it, or choose a new path");
  const std::vector<std::string> foreign = foreign_entries(target_);
  if (!foreign.empty()) {
    refuse(fmt::format("holds an earlier shoal result and {} file(s) shoal did not write ('{}'{}); shoal will not "
                       "replace it, even with --force: move them out or choose a new path",
                       foreign.size(), foreign.front(), foreign.size() > 1 ? ", ..." : ""));
  }
}

const fs::path& ResultFolder::staging() {
  if (!staging_.empty()) return staging_;
  std::error_code ec;
  const fs::path parent = target_.parent_path();
  // The folders created for it, deepest last: removed again (if still empty)
  // when no result is committed.
  for (fs::path p = parent; !p.empty() && !fs::exists(fs::symlink_status(p, ec)); p = p.parent_path()) {
    created_.insert(created_.begin(), p);
    if (p == p.parent_path()) break;
  }
  fs::create_directories(parent, ec);
  if (ec) throw InputError("", 0, fmt::format("{}: cannot create the folder '{}': {}", option_, parent.string(), ec.message()));
  std::string templ = (parent / fmt::format(".{}.shoal-tmp-XXXXXX", target_.filename().string())).string();
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) {
    throw InputError("", 0, fmt::format("{}: cannot create a folder beside '{}': {}", option_, target_.string(),
                                        std::strerror(errno)));
  }
  staging_ = fs::path(buf.data());
  // mkdtemp makes the folder private (0700); a result folder gets the usual
  // permissions, as mkdir would give it.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  fs::permissions(staging_, static_cast<fs::perms>(0777 & ~mask), ec);
  // A folder being replaced keeps its own permissions (a private folder stays private).
  const fs::file_status old = fs::status(target_, ec);
  if (!ec && fs::is_directory(old)) fs::permissions(staging_, old.permissions(), ec);
  std::ofstream marker(staging_ / kMarker);
  marker << kMarkerText << "\n";
  if (!marker) throw InputError("", 0, fmt::format("{}: cannot write in '{}'", option_, staging_.string()));
  return staging_;
}

void ResultFolder::commit() {
  staging();
  check();  // again: the target may have changed while the run took place
  std::error_code ec;
  {
    // The marker lists what shoal wrote: a later replacement removes only that.
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(staging_, ec)) {
      if (e.path().filename() != kMarker) names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    std::ofstream marker(staging_ / kMarker, std::ios::trunc);
    marker << kMarkerText << "\n";
    for (const auto& n : names) marker << n << "\n";
    if (!marker) throw InputError("", 0, fmt::format("{}: cannot write in '{}'", option_, staging_.string()));
  }
  // A failure from here on is not bad input: the finished result is kept in
  // the staging folder, and the message says where.
  const auto failed = [&](const std::string& why) {
    committed_ = true;  // keep the staging folder
    throw std::runtime_error(fmt::format("cannot move the result into '{}': {}; the result is kept in '{}'",
                                         target_.string(), why, staging_.string()));
  };
  const bool exists = fs::exists(fs::symlink_status(target_, ec));
  if (!exists) {
    if (rename2(staging_, target_, RENAME_NOREPLACE) != 0) {
      if (errno != EINVAL && errno != ENOSYS) failed(std::strerror(errno));
      fs::rename(staging_, target_, ec);  // no renameat2 here: rename, which fails on a non-empty folder
      if (ec) failed(ec.message());
    }
  } else if (rename2(staging_, target_, RENAME_EXCHANGE) == 0) {
    // The old result (or empty folder) is now at the staging path.
  } else {
    // No atomic exchange: move the old one aside, the new one in.
    const fs::path aside = fs::path(staging_.string() + "-old");
    fs::rename(target_, aside, ec);
    if (ec) failed(ec.message());
    fs::rename(staging_, target_, ec);
    if (ec) {
      std::error_code back;
      fs::rename(aside, target_, back);  // the old result back in place
      failed(ec.message());
    }
    staging_ = aside;
  }
  committed_ = true;
  // What is at the staging path now is the replaced folder: shoal's own result
  // or an empty folder (check() said so); anything else is left alone.
  if (empty_folder(staging_) || (is_result_folder(staging_) && foreign_entries(staging_).empty())) {
    fs::remove_all(staging_, ec);
  }
}

std::string folder_name(std::string_view name) {
  std::string out;
  for (char ch : name) {
    const bool keep = std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
    out += keep ? ch : '_';
    if (out.size() == 80) break;
  }
  return out.empty() ? std::string("scenario") : out;
}

}  // namespace shoal::report
