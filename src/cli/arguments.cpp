#include "cli/arguments.h"

#include <charconv>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "common/input_error.h"

#ifndef SHOAL_SOURCE_DIR
#define SHOAL_SOURCE_DIR "."
#endif

namespace shoal::cli {

namespace {

[[noreturn]] void fail(std::string_view option, const std::string& problem) {
  throw InputError("", 0, fmt::format("{}: {}", option, problem));
}

// What the user typed, shortened so that a megabyte of input does not become
// a megabyte of message.
std::string shown(std::string_view text) {
  if (text.size() <= 40) return std::string(text);
  return std::string(text.substr(0, 37)) + "...";
}

std::string bound_text(double v) {
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  return fmt::format("{:g}", v);
}

}  // namespace

bool Range::contains(double v) const {
  const bool above_lo = lo_open ? v > lo : v >= lo;
  const bool below_hi = hi_open ? v < hi : v <= hi;
  return above_lo && below_hi;
}

std::string Range::text() const {
  return fmt::format("{}{}, {}{}", lo_open || std::isinf(lo) ? '(' : '[', bound_text(lo), bound_text(hi),
                     hi_open || std::isinf(hi) ? ')' : ']');
}

std::string admissible(const Range& range, std::string_view unit) {
  return fmt::format("{}{}{}", range.text(), unit.empty() ? "" : " ", unit);
}

double parse_number(std::string_view option, std::string_view text, const Range& range, std::string_view unit) {
  std::string_view s = text;
  // One optional sign: "+5" is 5, "+-5" and "++5" are not numbers.
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && (s.front() == '+' || s.front() == '-')) s = {};
  }
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  const std::string where = admissible(range, unit);
  if (s.empty() || end != s.data() + s.size() || (ec != std::errc() && ec != std::errc::result_out_of_range)) {
    fail(option, fmt::format("expected a number in {}, got '{}'", where, shown(text)));
  }
  if (ec == std::errc::result_out_of_range || !std::isfinite(v) || !range.contains(v)) {
    fail(option, fmt::format("must be in {}, got {}", where, shown(text)));
  }
  return v;
}

std::uint64_t parse_seed(std::string_view option, std::string_view text) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    fail(option, fmt::format("expected a whole number in [0, 18446744073709551615], got '{}'", shown(text)));
  }
  return v;
}

long long parse_integer(std::string_view option, std::string_view text, long long lo, long long hi) {
  long long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v < lo || v > hi) {
    fail(option, fmt::format("expected a whole number in [{}, {}], got '{}'", lo, hi, shown(text)));
  }
  return v;
}

std::vector<double> parse_list(std::string_view option, std::string_view text, const std::vector<Component>& components) {
  std::vector<std::string_view> items;
  for (std::size_t start = 0;;) {
    const std::size_t comma = text.find(',', start);
    items.push_back(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (items.size() != components.size()) {
    std::string names;
    for (const auto& c : components) names += (names.empty() ? "" : ",") + std::string(c.name);
    fail(option, fmt::format("expected {} comma-separated numbers {}, got {} in '{}'", components.size(), names,
                             items.size(), shown(text)));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string name = fmt::format("{} {}", option, components[i].name);
    out.push_back(parse_number(name, items[i], components[i].range, components[i].unit));
  }
  return out;
}

namespace {

// The working folder, for messages: where a relative path was looked for first.
std::filesystem::path working_folder() {
  std::error_code ec;
  std::filesystem::path here = std::filesystem::current_path(ec);
  return ec ? std::filesystem::path(".") : here;
}

// "; the working folder is /tmp/x" for a relative path, else nothing.
std::string in_working_folder(const std::string& path) {
  if (std::filesystem::path(path).is_absolute()) return "";
  return fmt::format("; the working folder is {}", working_folder().string());
}

}  // namespace

vehicle::State parse_state(std::string_view option, std::string_view text, double max_speed) {
  const auto v = parse_list(option, text,
                            {{"x", kCoordinateRange, "m"},
                             {"y", kCoordinateRange, "m"},
                             {"psi", kHeadingRange, "deg"},
                             {"u", Range::closed(0, max_speed), "m/s"},
                             {"v", Range::closed(-max_speed, max_speed), "m/s"},
                             {"r", kRateRange, "deg/s"}});
  return {v[0], v[1], v[2] * M_PI / 180, v[3], v[4], v[5] * M_PI / 180};
}

std::string state_help(std::string_view default_text) {
  return fmt::format("initial state x,y,psi,u,v,r in m, m, deg, m/s, m/s, deg/s: x, y in {} m, psi in {} deg, u in [0, "
                     "the vehicle's max_speed] m/s, v in [-max_speed, max_speed] m/s, r in {} deg/s (default: {})",
                     kCoordinateRange.text(), kHeadingRange.text(), kRateRange.text(), default_text);
}

scenario::Resolved resolve_input(std::string_view option, const std::string& path) {
  if (path.empty()) fail(option, "empty path");
  const scenario::ResourceResolver resolver = scenario::ResourceResolver::standard();
  if (auto r = resolver.resolve(path, std::filesystem::path())) return *r;
  // The search list as the scenario reader prints it, and the working folder
  // spelled out, so that the message says where "models/x.yaml" was looked for.
  fail(option, fmt::format("cannot find '{}' (looked in: {}{})", path, resolver.search_list(path, std::filesystem::path()),
                           in_working_folder(path)));
}

std::string resolve_input_path(std::string_view option, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) fail(option, "empty path");
  std::error_code ec;
  const fs::path p(path);
  std::vector<fs::path> where{p};
  if (p.is_relative()) where.push_back(fs::path(SHOAL_SOURCE_DIR) / p);
  for (const auto& w : where) {
    if (fs::is_regular_file(w, ec)) return w.string();
  }
  std::string list;
  for (const auto& w : where) list += (list.empty() ? "" : ", ") + w.string();
  fail(option, fmt::format("cannot find the file '{}' (looked in: {}{})", path, list, in_working_folder(path)));
}

void check_output_path(std::string_view option, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) fail(option, "empty path: name the file to write");
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) fail(option, fmt::format("'{}' is a folder; name the file to write", shown(path)));
  if (p.filename().empty() || p.filename() == "." || p.filename() == "..") {
    fail(option, fmt::format("'{}' names no file", shown(path)));
  }
  const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (!fs::is_directory(folder, ec)) {
    fail(option, fmt::format("the folder '{}' does not exist (nothing written)", folder.string()));
  }
}

}  // namespace shoal::cli
