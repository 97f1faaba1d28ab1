#pragma once
// Strict reading of YAML mappings for data files (gains, uncertainty boxes,
// certificates): unknown keys, missing keys and out-of-range numbers are one
// shoal::InputError naming the file, the line and the key path.
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "common/input_error.h"

namespace shoal {

// Walks a YAML mapping, refusing unknown keys and naming key paths in errors.
class KeyReader {
 public:
  KeyReader(std::string file, YAML::Node node, std::string path)
      : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)) {
    if (!node_.IsMap()) fail(node_, "must be a mapping");
  }

  KeyReader child(const std::string& key) {
    seen_.insert(key);
    const YAML::Node n = node_[key];
    if (!n) fail(node_, fmt::format("missing key '{}'", join(key)));
    return KeyReader(file_, n, join(key));
  }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  double number(const std::string& key, double lo = -INFINITY, double hi = INFINITY) {
    seen_.insert(key);
    const YAML::Node n = node_[key];
    if (!n) fail(node_, fmt::format("missing key '{}'", join(key)));
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, fmt::format("'{}' must be a number", join(key)));
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      fail(n, fmt::format("'{}' = {} is out of range [{}, {}]", join(key), v, lo, hi));
    }
    return v;
  }
  double number_or(const std::string& key, double fallback, double lo = -INFINITY, double hi = INFINITY) {
    return has(key) ? number(key, lo, hi) : (seen_.insert(key), fallback);
  }
  bool flag(const std::string& key) {
    seen_.insert(key);
    const YAML::Node n = node_[key];
    if (!n) fail(node_, fmt::format("missing key '{}'", join(key)));
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, fmt::format("'{}' must be true or false", join(key)));
    }
  }
  std::vector<double> numbers(const std::string& key, std::size_t count) {
    seen_.insert(key);
    const YAML::Node n = node_[key];
    if (!n || !n.IsSequence() || n.size() != count) {
      fail(n ? n : node_, fmt::format("'{}' must be a list of {} numbers", join(key), count));
    }
    std::vector<double> out;
    for (const auto& x : n) {
      try {
        out.push_back(x.as<double>());
      } catch (const YAML::Exception&) {
        fail(x, fmt::format("'{}' must hold numbers", join(key)));
      }
    }
    return out;
  }
  // Call after reading: any key not read is unknown.
  void done() const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!seen_.count(k)) fail(kv.first, fmt::format("unknown key '{}'", join(k)));
    }
  }

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  std::string path_of(const std::string& key) const { return join(key); }
  void mark_read(const std::string& key) { seen_.insert(key); }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    throw InputError(file_, n.Mark().line >= 0 ? n.Mark().line + 1 : 0, what);
  }
 private:
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  std::string file_;
  YAML::Node node_;
  std::string path_;
  std::set<std::string> seen_;
};


// Parses text as YAML; a syntax error is an InputError naming the line.
inline YAML::Node load_yaml_text(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, fmt::format("YAML syntax error: {}", e.msg));
  }
}

// The whole file as text; a file that cannot be opened is an InputError.
std::string read_text_file(const std::string& path, const std::string& what);

}  // namespace shoal
