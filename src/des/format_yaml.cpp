#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "des/builder.h"
#include "des/formats.h"
#include "common/input_error.h"

namespace shoal::des {

namespace {

int line_of(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string scalar(const YAML::Node& n, const std::string& file, const std::string& what) {
  if (!n.IsScalar()) throw InputError(file, line_of(n), fmt::format("{} must be a plain name", what));
  return n.Scalar();
}

std::vector<YAML::Node> sequence(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (!n.IsSequence()) throw InputError(file, line_of(n), fmt::format("'{}' must be a list", key));
  return {n.begin(), n.end()};
}

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string t; in >> t;) w.push_back(t);
  return w;
}

// Plain only when made of characters no YAML parser reads as syntax; yaml-cpp
// trips over some that the spec allows (e.g. "a?" inside a flow list).
bool needs_quotes(const std::string& s) {
  if (s.empty() || s.front() == '-' || s.front() == '.') return true;
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    const bool plain = std::isalnum(c) || c == '_' || c == '.' || c == '-' || c == '(' || c == ')' || c == '/' ||
                       c == '+';
    if (!plain) return true;
  }
  const std::string lower = [&] {
    std::string l(s);
    std::transform(l.begin(), l.end(), l.begin(), [](unsigned char c) { return std::tolower(c); });
    return l;
  }();
  return lower == "true" || lower == "false" || lower == "yes" || lower == "no" || lower == "null" ||
         lower == "~" || lower == "on" || lower == "off";
}

// Double-quoted YAML; every non-ASCII code point is written as a \u or \U
// escape, because YAML forbids some (C1 controls, U+FFFE, ...) as raw text
// and the escapes read back to exactly the same UTF-8 (names are valid
// UTF-8: the builder checks).
std::string quoted(const std::string& s) {
  if (!needs_quotes(s)) return s;
  std::string out = "\"";
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if (c == '"' || c == '\\') out += '\\';
      if (c < 0x20 || c == 0x7f) {
        out += fmt::format("\\x{:02x}", c);
      } else {
        out += static_cast<char>(c);
      }
      ++i;
      continue;
    }
    const int len = (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : 4;
    std::uint32_t cp = c & (len == 2 ? 0x1f : len == 3 ? 0x0f : 0x07);
    for (int k = 1; k < len && i + k < s.size(); ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3f);
    out += cp > 0xffff ? fmt::format("\\U{:08x}", cp) : fmt::format("\\u{:04x}", cp);
    i += static_cast<std::size_t>(len);
  }
  return out + "\"";
}

bool has_space(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); }) || s.empty();
}

}  // namespace

Automaton parse_yaml(std::string_view text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, fmt::format("YAML syntax error: {}", e.msg));
  }
  if (!root.IsMap()) throw InputError(file, line_of(root), "expected a mapping with name, states, events, ...");
  static const std::set<std::string> known = {"name", "states", "initial", "marked", "events", "transitions"};
  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    if (!known.count(key)) {
      throw InputError(file, line_of(kv.first),
                       fmt::format("unknown key '{}' (expected name, states, initial, marked, events, transitions)", key));
    }
  }
  for (const char* required : {"states", "events"}) {
    if (!root[required]) throw InputError(file, 0, fmt::format("missing key '{}'", required));
  }
  // Only an explicitly empty generator (states: []) may go without an initial state.
  const bool empty_generator = root["states"].IsSequence() && root["states"].size() == 0;
  if (!root["initial"] && !empty_generator) throw InputError(file, 0, "missing key 'initial' (no initial state)");
  std::string name = root["name"] ? scalar(root["name"], file, "'name'") : std::string();
  AutomatonBuilder b(name, file);

  const YAML::Node events = root["events"];
  if (!events.IsMap()) throw InputError(file, line_of(events), "'events' must map each event to controllable or uncontrollable");
  for (const auto& kv : events) {
    const std::string ev = scalar(kv.first, file, "an event name");
    const std::string kind = kv.second.IsScalar() ? kv.second.Scalar() : "";
    if (kind != "controllable" && kind != "uncontrollable") {
      throw InputError(file, line_of(kv.second),
                       fmt::format("event '{}': expected 'controllable' or 'uncontrollable', got '{}'", ev, kind));
    }
    b.add_event(ev, kind == "controllable", line_of(kv.first));
  }
  for (const auto& s : sequence(root["states"], file, "states")) b.add_state(scalar(s, file, "a state name"), line_of(s));
  if (const YAML::Node init = root["initial"]) {
    b.set_initial(b.state(scalar(init, file, "'initial'"), line_of(init)), line_of(init));
  }
  if (root["marked"]) {
    for (const auto& s : sequence(root["marked"], file, "marked")) {
      b.set_marked(b.state(scalar(s, file, "a marked state"), line_of(s)));
    }
  }
  if (root["transitions"] && !root["transitions"].IsNull()) {
    for (const auto& t : sequence(root["transitions"], file, "transitions")) {
      std::vector<std::string> w;
      if (t.IsScalar()) {
        w = split_words(t.Scalar());
      } else if (t.IsSequence()) {
        for (const auto& x : t) w.push_back(scalar(x, file, "a transition part"));
      }
      if (w.size() != 3) {
        throw InputError(file, line_of(t), "a transition must be 'FROM EVENT TO' (three names)");
      }
      const int line = line_of(t);
      b.add_transition(b.state(w[0], line), b.event(w[1], line), b.state(w[2], line), line);
    }
  }
  return b.build(empty_generator);
}

std::string write_yaml(const Automaton& a) {
  std::string out;
  if (!a.name().empty()) out += fmt::format("name: {}\n", quoted(a.name()));
  out += "states: [";
  for (StateId s = 0; s < a.num_states(); ++s) out += (s ? ", " : "") + quoted(a.state_name(s));
  out += "]\n";
  if (!a.empty()) out += fmt::format("initial: {}\n", quoted(a.state_name(a.initial())));
  out += "marked: [";
  bool first = true;
  for (StateId s = 0; s < a.num_states(); ++s) {
    if (!a.marked(s)) continue;
    out += (first ? "" : ", ") + quoted(a.state_name(s));
    first = false;
  }
  out += a.num_events() ? "]\nevents:\n" : "]\nevents: {}\n";
  for (EventId e = 0; e < a.num_events(); ++e) {
    // YAML limits an implicit key to 1024 characters: a longer name is
    // written as an explicit key ("? name" then ": value").
    const std::string key = quoted(a.events().name(e));
    const char* status = a.events().controllable(e) ? "controllable" : "uncontrollable";
    out += key.size() > 1000 ? fmt::format("  ? {}\n  : {}\n", key, status) : fmt::format("  {}: {}\n", key, status);
  }
  out += "transitions:\n";
  for (const Transition& t : a.transitions()) {
    const std::string& from = a.state_name(t.source);
    const std::string& ev = a.events().name(t.event);
    const std::string to = a.state_name(t.target);
    if (has_space(from) || has_space(ev) || has_space(to) || needs_quotes(from) || needs_quotes(ev) ||
        needs_quotes(to)) {
      out += fmt::format("  - [{}, {}, {}]\n", quoted(from), quoted(ev), quoted(to));
    } else {
      out += fmt::format("  - {} {} {}\n", from, ev, to);
    }
  }
  return out;
}

}  // namespace shoal::des
