#include "des/builder.h"

#include <algorithm>

#include <fmt/format.h>

#include "common/input_error.h"

namespace shoal::des {

namespace {

// Names must be printable UTF-8 (well-formed: no overlong forms, no
// surrogates, nothing above U+10FFFF), so that every format can write them back.
std::string name_problem(std::string_view name) {
  if (name.empty()) return "empty";
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(name[i]); };
  for (std::size_t i = 0; i < name.size();) {
    const unsigned char c = byte(i);
    if (c < 0x20 || c == 0x7f) return "contains a control character";
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xbf;  // allowed range of the second byte
    if (c >= 0xc2 && c <= 0xdf) {
      len = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      len = 3;
      if (c == 0xe0) lo = 0xa0;
      if (c == 0xed) hi = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      len = 4;
      if (c == 0xf0) lo = 0x90;
      if (c == 0xf4) hi = 0x8f;
    } else {
      return "is not valid UTF-8";
    }
    if (i + len > name.size() || byte(i + 1) < lo || byte(i + 1) > hi) return "is not valid UTF-8";
    for (std::size_t k = 2; k < len; ++k) {
      if ((byte(i + k) >> 6) != 0x2) return "is not valid UTF-8";
    }
    i += len;
  }
  return {};
}

}  // namespace

AutomatonBuilder::AutomatonBuilder(std::string name, std::string file)
    : name_(std::move(name)), file_(std::move(file)) {}

EventId AutomatonBuilder::add_event(std::string_view name, bool controllable, int line) {
  if (auto p = name_problem(name); !p.empty()) throw InputError(file_, line, "event name " + p);
  if (events_.find(name)) throw InputError(file_, line, fmt::format("event '{}' declared twice", name));
  return events_.add(std::string(name), controllable);
}

StateId AutomatonBuilder::add_state(std::string_view name, int line) {
  if (auto p = name_problem(name); !p.empty()) throw InputError(file_, line, "state name " + p);
  auto [it, inserted] = state_index_.emplace(std::string(name), static_cast<StateId>(state_names_.size()));
  if (!inserted) throw InputError(file_, line, fmt::format("state '{}' declared twice", name));
  state_names_.emplace_back(name);
  marked_.push_back(0);
  return it->second;
}

bool AutomatonBuilder::has_state(std::string_view name) const {
  return state_index_.count(std::string(name)) != 0;
}

EventId AutomatonBuilder::event(std::string_view name, int line) const {
  auto e = events_.find(name);
  if (!e) throw InputError(file_, line, fmt::format("unknown event '{}' (not in the alphabet)", name));
  return *e;
}

StateId AutomatonBuilder::state(std::string_view name, int line) const {
  auto it = state_index_.find(std::string(name));
  if (it == state_index_.end()) throw InputError(file_, line, fmt::format("undeclared state '{}'", name));
  return it->second;
}

StateId AutomatonBuilder::state_or_add(std::string_view name, int line) {
  auto it = state_index_.find(std::string(name));
  if (it != state_index_.end()) return it->second;
  return add_state(name, line);
}

void AutomatonBuilder::set_initial(StateId s, int line) {
  if (initial_ != kNoState && initial_ != s) {
    throw InputError(file_, line,
                     fmt::format("second initial state '{}' (first: '{}' on line {}); a generator has one",
                                 state_names_[s], state_names_[initial_], initial_line_));
  }
  initial_ = s;
  initial_line_ = line;
}

void AutomatonBuilder::set_marked(StateId s) { marked_[s] = 1; }

void AutomatonBuilder::add_transition(StateId source, EventId event, StateId target, int line) {
  transitions_.push_back({source, event, target, line});
}

Automaton AutomatonBuilder::build(bool allow_empty) {
  if (auto p = name_problem(name_); !name_.empty() && !p.empty()) throw InputError(file_, 0, "automaton name " + p);
  if (initial_ == kNoState && !(allow_empty && state_names_.empty())) {
    throw InputError(file_, 0, "no initial state");
  }
  std::stable_sort(transitions_.begin(), transitions_.end(), [](const auto& a, const auto& b) {
    return a.source != b.source ? a.source < b.source : a.event < b.event;
  });
  const std::size_t n = state_names_.size();
  std::vector<std::uint64_t> begin(n + 1, 0);
  std::vector<EventId> events;
  std::vector<StateId> targets;
  events.reserve(transitions_.size());
  targets.reserve(transitions_.size());
  for (std::size_t i = 0; i < transitions_.size(); ++i) {
    const auto& t = transitions_[i];
    if (i > 0 && transitions_[i - 1].source == t.source && transitions_[i - 1].event == t.event) {
      const auto& p = transitions_[i - 1];
      if (p.target == t.target) continue;  // a repeated line adds nothing
      int first = std::min(p.line, t.line), second = std::max(p.line, t.line);
      throw InputError(file_, second,
                       fmt::format("nondeterministic: state '{}' has two transitions on event '{}' "
                                   "(lines {} and {}, to '{}' and '{}')",
                                   state_names_[t.source], events_.name(t.event), first, second,
                                   state_names_[p.target], state_names_[t.target]));
    }
    ++begin[t.source + 1];
    events.push_back(t.event);
    targets.push_back(t.target);
  }
  for (std::size_t s = 0; s < n; ++s) begin[s + 1] += begin[s];
  Automaton a = make_automaton(name_, std::move(events_), std::move(state_names_), std::move(marked_),
                               initial_, std::move(begin), std::move(events), std::move(targets));
  a.set_source(file_);
  return a;
}

}  // namespace shoal::des
