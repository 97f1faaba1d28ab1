// DESUMA / UMDES .fsm.
//
//   3                      number of states
//                          (blank lines are free)
//   A<TAB>0<TAB>2          state name, marked 0|1, number of transitions
//   a<TAB>B<TAB>c<TAB>o    event, target, c|uc (controllable), o|uo (observable)
//   b<TAB>C<TAB>uc<TAB>o
//   ...
// The first state listed is the initial state. DESUMA and DESops separate
// fields by tabs (so names may hold spaces); hand-written UMDES files use
// spaces, so a line without a tab is split at any whitespace.
//
// What .fsm cannot say: events are declared only by their use, in order of
// first appearance; the initial state is the first state; observability is
// per transition (shoal keeps no observability, so o|uo is checked, then
// dropped). write_fsm therefore lists the initial state first, then the
// other states in order, and orders each state's transitions so that the
// reader numbers the events as we do whenever the file allows it: an automaton
// whose initial state is state 0 and whose events first occur in
// declaration order reads back identical, any other reads back with the
// same names, transitions, marking and controllability, renumbered.
#include <algorithm>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <unordered_map>

#include <fmt/format.h>

#include "des/builder.h"
#include "des/formats.h"
#include "common/input_error.h"

namespace shoal::des {

namespace {

struct Line {
  int number;
  std::vector<std::string_view> fields;
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  const bool tabs = line.find('\t') != std::string_view::npos;
  std::size_t i = 0;
  while (i <= line.size()) {
    std::size_t j = i;
    if (tabs) {
      j = line.find('\t', i);
      if (j == std::string_view::npos) j = line.size();
    } else {
      while (j < line.size() && !is_space(line[j])) ++j;
    }
    const std::string_view field = trim(line.substr(i, j - i));
    if (!field.empty()) out.push_back(field);
    i = j + 1;
  }
  return out;
}

// Non-blank lines with their numbers, split into fields.
std::vector<Line> lines_of(std::string_view text) {
  std::vector<Line> out;
  int number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    ++number;
    auto fields = split(text.substr(pos, end - pos));
    if (!fields.empty()) out.push_back({number, std::move(fields)});
    pos = end + 1;
  }
  return out;
}

std::string joined(const std::vector<std::string_view>& fields) {
  std::string s;
  for (auto f : fields) {
    if (!s.empty()) s += ' ';
    s += f;
  }
  return s;
}

bool parse_count(std::string_view s, std::uint64_t& value) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc() && p == s.data() + s.size();
}

struct StateBlock {
  std::string_view name;
  bool marked;
  int line;
  std::size_t first_transition, end_transition;  // into the transition lines
};

}  // namespace

Automaton parse_fsm(std::string_view text, const std::string& file) {
  const std::vector<Line> lines = lines_of(text);
  if (lines.empty()) throw InputError(file, 1, "empty file: expected the number of states on the first line");
  std::uint64_t declared = 0;
  if (lines[0].fields.size() != 1 || !parse_count(lines[0].fields[0], declared)) {
    throw InputError(file, lines[0].number,
                     fmt::format("expected the number of states, found '{}'", joined(lines[0].fields)));
  }

  // First pass: the state blocks, so that targets may name later states.
  std::vector<StateBlock> blocks;
  std::vector<const Line*> transitions;
  std::size_t i = 1;
  while (i < lines.size()) {
    const Line& l = lines[i];
    std::uint64_t count = 0;
    if (l.fields.size() != 3 || (l.fields[1] != "0" && l.fields[1] != "1") || !parse_count(l.fields[2], count)) {
      const std::string after =
          blocks.empty() ? std::string()
                         : fmt::format(" (does state '{}' list more transitions than its count says?)", blocks.back().name);
      throw InputError(file, l.number,
                       fmt::format("expected a state line 'NAME MARKED(0|1) NUMBER-OF-TRANSITIONS', found '{}'{}",
                                   joined(l.fields), after));
    }
    if (blocks.size() == declared) {
      throw InputError(file, l.number, fmt::format("state '{}' is one more than the {} declared on line {}",
                                                   l.fields[0], declared, lines[0].number));
    }
    StateBlock block{l.fields[0], l.fields[1] == "1", l.number, transitions.size(), 0};
    ++i;
    // Each step consumes a line, so a huge count only runs into the end of the file.
    for (std::uint64_t k = 0; k < count; ++k, ++i) {
      if (i >= lines.size()) {
        throw InputError(file, l.number,
                         fmt::format("state '{}' announces {} transitions but the file ends after {}", l.fields[0],
                                     count, k));
      }
      const Line& t = lines[i];
      if (t.fields.size() != 4) {
        throw InputError(file, t.number,
                         fmt::format("expected transition {} of {} of state '{}' as 'EVENT TARGET c|uc o|uo', found '{}'",
                                     k + 1, count, l.fields[0], joined(t.fields)));
      }
      transitions.push_back(&t);
    }
    block.end_transition = transitions.size();
    blocks.push_back(block);
  }
  if (blocks.size() != declared) {
    throw InputError(file, lines[0].number,
                     fmt::format("{} states declared but {} listed{}", declared, blocks.size(),
                                 blocks.empty() ? " (no initial state: the first state listed is the initial one)" : ""));
  }

  // .fsm has no field for a name; the file's own name is the natural one.
  AutomatonBuilder b(std::filesystem::path(file).stem().string(), file);
  for (const StateBlock& s : blocks) {
    const StateId id = b.add_state(s.name, s.line);
    if (s.marked) b.set_marked(id);
  }
  if (!blocks.empty()) b.set_initial(0, blocks.front().line);

  std::unordered_map<std::string_view, std::pair<bool, int>> first_use;  // controllable, line
  for (std::size_t s = 0; s < blocks.size(); ++s) {
    for (std::size_t k = blocks[s].first_transition; k < blocks[s].end_transition; ++k) {
      const Line& t = *transitions[k];
      const std::string_view ev = t.fields[0], ctrl = t.fields[2], obs = t.fields[3];
      if (ctrl != "c" && ctrl != "uc") {
        throw InputError(file, t.number, fmt::format("event '{}': expected c or uc, found '{}'", ev, ctrl));
      }
      if (obs != "o" && obs != "uo") {
        throw InputError(file, t.number, fmt::format("event '{}': expected o or uo, found '{}'", ev, obs));
      }
      const bool controllable = ctrl == "c";
      auto [it, first] = first_use.emplace(ev, std::make_pair(controllable, t.number));
      if (first) {
        b.add_event(ev, controllable, t.number);
      } else if (it->second.first != controllable) {
        throw InputError(file, t.number,
                         fmt::format("event '{}' is {} here but {} on line {}", ev, ctrl,
                                     it->second.first ? "c" : "uc", it->second.second));
      }
      b.add_transition(static_cast<StateId>(s), b.event(ev, t.number), b.state(t.fields[1], t.number), t.number);
    }
  }
  return b.build(/*allow_empty=*/blocks.empty());
}

std::string write_fsm(const Automaton& a) {
  auto check = [](const char* what, const std::string& name) {
    if (name.empty() || name != trim(name) || name.find_first_of("\t\n\r\v\f") != std::string::npos) {
      throw InputError("", 0,
                       fmt::format("{} '{}' cannot be represented in .fsm: names are fields of a tab-separated "
                                   "line (no tabs, line breaks, or blanks at either end)",
                                   what, name));
    }
  };
  std::vector<bool> used(a.num_events(), false);
  for (const Transition& t : a.transitions()) used[t.event] = true;
  for (EventId e = 0; e < a.num_events(); ++e) {
    check("event", a.events().name(e));
    if (!used[e]) {
      throw InputError("", 0,
                       fmt::format("event '{}' is used by no transition; .fsm cannot represent it (events are "
                                   "declared only by their transitions)",
                                   a.events().name(e)));
    }
  }
  for (StateId s = 0; s < a.num_states(); ++s) check("state", a.state_name(s));

  std::string out = fmt::format("{}\n\n", a.num_states());
  // The reader numbers events by first use. Within a state, list the events
  // already written in that future numbering, then the new ones in ours:
  // the numbering then equals ours whenever ours allows it, and writing
  // what was read gives the same text.
  std::vector<std::uint64_t> rank(a.num_events(), UINT64_MAX);
  std::uint64_t next_rank = 0;
  std::vector<std::pair<std::uint64_t, std::size_t>> order;
  auto block = [&](StateId s) {
    const auto events = a.out_events(s);
    const auto targets = a.out_targets(s);
    out += fmt::format("{}\t{}\t{}\n", a.state_name(s), a.marked(s) ? 1 : 0, events.size());
    order.clear();
    for (std::size_t k = 0; k < events.size(); ++k) {
      const EventId e = events[k];
      order.emplace_back(rank[e] != UINT64_MAX ? rank[e] : a.num_events() + e, k);
    }
    std::sort(order.begin(), order.end());
    for (const auto& [key, k] : order) {
      const EventId e = events[k];
      if (rank[e] == UINT64_MAX) rank[e] = next_rank++;
      out += fmt::format("{}\t{}\t{}\to\n", a.events().name(e), a.state_name(targets[k]),
                         a.events().controllable(e) ? "c" : "uc");
    }
    out += "\n";
  };
  if (a.empty()) return out;
  block(a.initial());
  for (StateId s = 0; s < a.num_states(); ++s)
    if (s != a.initial()) block(s);
  return out;
}

}  // namespace shoal::des
