// libFAUDES token format (.gen).
//
// The lexical rules and the reading of sections follow libFAUDES' own
// TokenReader and vGenerator::Read (2.3x), so that files libFAUDES reads mean
// the same here, and files written here are ones libFAUDES accepts:
//   - tokens: <Begin attr="v">, </End>, <Empty/>, "quoted" or 'quoted'
//     strings, +option+ strings, bare symbols; '%' starts a comment;
//     &amp; &lt; &gt; &quot; &apos; are decoded inside strings;
//   - a bare symbol that spells a number (digits, 0x.., true/false, inf) is
//     a number to libFAUDES; in state lists numbers are state indices;
//   - States holds names (optionally "name#index"), indices and
//     <Consecutive> a b </Consecutive> ranges; without a States section,
//     TransRel declares states (and, without an Alphabet, events) as they
//     first appear;
//   - events without +C+ are uncontrollable (libFAUDES' default flags).
#include <algorithm>
#include <charconv>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>

#include "des/builder.h"
#include "des/formats.h"
#include "common/input_error.h"

namespace shoal::des {

namespace {

enum class Kind { Begin, End, String, Option, Eof };

struct Token {
  Kind kind = Kind::Eof;
  std::string text;  // tag name, string value or option body
  bool quoted = false;
  bool closed = false;  // <Tag/>: a begin that is its own end
  int line = 0;
  std::vector<std::pair<std::string, std::string>> attrs;

  bool is_begin(std::string_view tag) const { return kind == Kind::Begin && text == tag; }
  const std::string* attr(std::string_view key) const {
    for (const auto& [k, v] : attrs)
      if (k == key) return &v;
    return nullptr;
  }
};

std::string describe(const Token& t) {
  switch (t.kind) {
    case Kind::Begin: return fmt::format("<{}>", t.text);
    case Kind::End: return fmt::format("</{}>", t.text);
    case Kind::Option: return fmt::format("+{}+", t.text);
    case Kind::Eof: return "the end of the file";
    case Kind::String: break;
  }
  return fmt::format("'{}'", t.text);
}

bool is_blank(unsigned char c) { return c <= ' ' || c == 0x7f; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& file) : s_(text), file_(file) {}

  const Token& peek() {
    if (!ahead_) ahead_ = read();
    return *ahead_;
  }
  Token next() {
    peek();
    Token t = std::move(*ahead_);
    ahead_.reset();
    return t;
  }
  [[noreturn]] void fail(int line, const std::string& problem) const { throw InputError(file_, line, problem); }

 private:
  bool at_end() const { return pos_ >= s_.size(); }
  char cur() const { return s_[pos_]; }
  void advance() {
    if (s_[pos_] == '\n') ++line_;
    ++pos_;
  }

  void skip_space_and_comments() {
    while (!at_end()) {
      if (is_blank(static_cast<unsigned char>(cur()))) {
        advance();
      } else if (cur() == '%') {
        while (!at_end() && cur() != '\n' && cur() != '\r') advance();
      } else {
        return;
      }
    }
  }

  // Decodes the five XML entities libFAUDES writes; anything else after '&'
  // is kept literally, as libFAUDES does.
  void append_char_or_entity(std::string& out) {
    if (cur() == '&') {
      static const std::pair<std::string_view, char> entities[] = {
          {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
      for (const auto& [name, ch] : entities) {
        if (s_.substr(pos_, name.size()) == name) {
          out += ch;
          pos_ += name.size();
          return;
        }
      }
    }
    out += cur();
    advance();
  }

  // Quoted strings and options end at their delimiter; '<' and '>' cannot
  // occur inside (libFAUDES stops there too), so a missing delimiter is
  // reported where the string began rather than swallowing the file.
  std::string delimited(char delim, int start_line, const char* what) {
    std::string out;
    bool in_control_run = false;
    while (true) {
      if (at_end()) fail(start_line, fmt::format("unterminated {} (no closing {})", what, delim));
      const char c = cur();
      if (c == delim) break;
      if (c == '<' || c == '>') {
        fail(start_line, fmt::format("{} not closed before the '{}' on line {} (inside strings write &lt; and &gt;)",
                                     what, c, line_));
      }
      // libFAUDES turns each run of control characters (newlines, tabs) into one blank.
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
        if (!in_control_run) out += ' ';
        in_control_run = true;
        advance();
        continue;
      }
      in_control_run = false;
      append_char_or_entity(out);
    }
    advance();  // the delimiter
    return out;
  }

  std::string tag_name() {
    std::string name;
    while (!at_end() && !is_blank(static_cast<unsigned char>(cur())) && cur() != '>' && cur() != '/' &&
           cur() != '<' && cur() != '=') {
      name += cur();
      advance();
    }
    return name;
  }

  void skip_blanks() {
    while (!at_end() && is_blank(static_cast<unsigned char>(cur()))) advance();
  }

  void skip_until(std::string_view terminator, int start_line, const char* what) {
    const std::size_t found = s_.find(terminator, pos_);
    if (found == std::string_view::npos) fail(start_line, fmt::format("unterminated {}", what));
    while (pos_ < found + terminator.size()) advance();
  }

  // After '<'. Returns nullopt for markup that carries nothing (comments,
  // declarations, processing instructions).
  std::optional<Token> markup(int line) {
    Token t;
    t.line = line;
    if (at_end()) fail(line, "'<' at the end of the file");
    if (cur() == '/') {
      advance();
      t.kind = Kind::End;
      t.text = tag_name();
      skip_blanks();
      if (t.text.empty() || at_end() || cur() != '>') fail(line, "malformed end tag (expected </Name>)");
      advance();
      return t;
    }
    if (cur() == '?') {
      skip_until("?>", line, "processing instruction <?...?>");
      return std::nullopt;
    }
    if (cur() == '!') {
      if (s_.substr(pos_, 3) == "!--") {
        skip_until("-->", line, "comment <!-- ... -->");
        return std::nullopt;
      }
      if (s_.substr(pos_, 8) == "![CDATA[") {
        pos_ += 8;
        const std::size_t end = s_.find("]]>", pos_);
        if (end == std::string_view::npos) fail(line, "unterminated <![CDATA[");
        t.kind = Kind::String;
        t.quoted = true;
        t.text = std::string(s_.substr(pos_, end - pos_));
        while (pos_ < end + 3) advance();
        return t;
      }
      skip_until(">", line, "declaration <!...>");
      return std::nullopt;
    }
    t.kind = Kind::Begin;
    t.text = tag_name();
    if (t.text.empty()) fail(line, "malformed tag (expected <Name>)");
    while (true) {
      skip_blanks();
      if (at_end()) fail(line, fmt::format("unterminated tag <{}", t.text));
      if (cur() == '>') {
        advance();
        return t;
      }
      if (cur() == '/') {
        advance();
        if (at_end() || cur() != '>') fail(line_, fmt::format("malformed tag <{}: '/' not followed by '>'", t.text));
        advance();
        t.closed = true;
        return t;
      }
      std::string key = tag_name();
      skip_blanks();
      if (key.empty() || at_end() || cur() != '=') {
        fail(line_, fmt::format("malformed attribute in tag <{}> (expected name=\"value\")", t.text));
      }
      advance();
      skip_blanks();
      if (at_end()) fail(line, fmt::format("unterminated tag <{}", t.text));
      std::string value;
      if (cur() == '"' || cur() == '\'') {
        const char q = cur();
        advance();
        value = delimited(q, line_, "attribute value");
      } else {
        while (!at_end() && !is_blank(static_cast<unsigned char>(cur())) && cur() != '>' && cur() != '<')
          append_char_or_entity(value);
      }
      t.attrs.emplace_back(std::move(key), std::move(value));
    }
  }

  Token read() {
    while (true) {
      skip_space_and_comments();
      Token t;
      t.line = line_;
      if (at_end()) return t;
      const char c = cur();
      if (c == '"' || c == '\'') {
        advance();
        t.kind = Kind::String;
        t.quoted = true;
        t.text = delimited(c, t.line, "quoted string");
        return t;
      }
      if (c == '+') {
        advance();
        t.kind = Kind::Option;
        t.text = delimited('+', t.line, "+option+");
        return t;
      }
      if (c == '=') fail(t.line, "binary (base64 '=...=') tokens are not supported");
      if (c == '>') fail(t.line, "stray '>' (not part of a tag)");
      if (c == '<') {
        advance();
        if (auto m = markup(t.line)) return std::move(*m);
        continue;
      }
      t.kind = Kind::String;
      while (!at_end() && !is_blank(static_cast<unsigned char>(cur())) && cur() != '<' && cur() != '>')
        append_char_or_entity(t.text);
      return t;
    }
  }

  std::string_view s_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_ = 1;
  std::optional<Token> ahead_;
};

// What libFAUDES' number interpretation makes of a bare symbol.
enum class Num { None, Integer, Hex, Boolean, Float };

Num number_kind(const Token& t, std::uint64_t* value = nullptr) {
  if (t.kind != Kind::String || t.quoted || t.text.empty()) return Num::None;
  const std::string& s = t.text;
  std::uint64_t v = 0;
  bool overflow = false;
  auto digits = [&](std::size_t from, int base) {
    for (std::size_t i = from; i < s.size(); ++i) {
      const char c = s[i];
      int d;
      if (is_digit(c)) d = c - '0';
      else if (base == 16 && c >= 'a' && c <= 'f') d = c - 'a' + 10;
      else if (base == 16 && c >= 'A' && c <= 'F') d = c - 'A' + 10;
      else return false;
      if (v > (UINT64_MAX - static_cast<std::uint64_t>(d)) / static_cast<std::uint64_t>(base)) overflow = true;
      v = v * static_cast<std::uint64_t>(base) + static_cast<std::uint64_t>(d);
    }
    return true;
  };
  Num kind = Num::None;
  if (s == "true" || s == "True") { v = 1; kind = Num::Boolean; }
  else if (s == "false" || s == "False") { v = 0; kind = Num::Boolean; }
  else if (s == "inf" || s == "-inf") { v = UINT64_MAX; kind = Num::Integer; }
  else if (s.size() >= 2 && s[0] == '0' && s[1] == 'x') kind = digits(2, 16) ? Num::Hex : Num::None;
  else if (digits(0, 10)) kind = Num::Integer;
  else {
    // "-12", "1.5", "-.5": numbers to libFAUDES, but not integers.
    std::size_t i = s[0] == '-' ? 1 : 0;
    bool dot = false, any = false;
    for (; i < s.size(); ++i) {
      if (is_digit(s[i])) any = true;
      else if (s[i] == '.' && !dot) dot = true;
      else break;
    }
    if (any && i == s.size()) kind = Num::Float;
  }
  if (overflow) v = UINT64_MAX;
  if (value) *value = v;
  return kind;
}

class GenReader {
 public:
  GenReader(std::string_view text, const std::string& file)
      : lx_(text, file), file_(file), max_states_((1u << 20) + 16 * static_cast<std::uint64_t>(text.size())) {}

  Automaton read() {
    Token head = lx_.next();
    if (!head.is_begin("Generator")) {
      lx_.fail(head.line, fmt::format("expected <Generator>, found {}", describe(head)));
    }
    std::string name;
    if (const std::string* n = head.attr("name")) name = *n;
    if (!head.closed && lx_.peek().kind == Kind::String) name = lx_.next().text;
    b_.emplace(name, file_);
    int end_line = head.line;
    if (!head.closed) end_line = read_sections(head);
    if (!have_transrel_) lx_.fail(end_line, "missing <TransRel> section (libFAUDES requires it, even if empty)");
    const Token after = lx_.next();
    if (after.kind != Kind::Eof) lx_.fail(after.line, fmt::format("unexpected {} after </Generator>", describe(after)));
    if (b_->num_states() > 0 && !have_initial_) {
      lx_.fail(init_line_ ? init_line_ : end_line,
               "no initial state: InitStates must name exactly one state (shoal generators have one)");
    }
    return b_->build(/*allow_empty=*/b_->num_states() == 0);
  }

 private:
  enum Section { kAlphabet, kStates, kTransRel, kInitStates, kMarkedStates, kUnknown };

  static Section section_of(const std::string& tag) {
    if (tag == "Alphabet" || tag == "A") return kAlphabet;
    if (tag == "States" || tag == "S") return kStates;
    if (tag == "TransRel" || tag == "T") return kTransRel;
    if (tag == "InitStates" || tag == "I") return kInitStates;
    if (tag == "MarkedStates" || tag == "M") return kMarkedStates;
    return kUnknown;
  }

  // Returns the line of </Generator>.
  int read_sections(const Token& generator) {
    int next_allowed = kAlphabet;
    while (true) {
      Token t = lx_.next();
      if (t.kind == Kind::Eof) lx_.fail(generator.line, "<Generator> is never closed (no </Generator>)");
      if (t.kind == Kind::End) {
        if (t.text != "Generator") lx_.fail(t.line, fmt::format("found {} where </Generator> was expected", describe(t)));
        return t.line;
      }
      if (t.kind != Kind::Begin) {
        lx_.fail(t.line, fmt::format("unexpected {} between sections (missing </Generator> or a section tag?)",
                                     describe(t)));
      }
      const Section sec = section_of(t.text);
      if (t.text == "StateSet" || t.text == "TransitionRelation") {
        lx_.fail(t.line, fmt::format("<{}> belongs to libFAUDES' XML generator format, which is not supported; "
                                     "use the token format (<States>, <TransRel>)",
                                     t.text));
      }
      if (sec == kUnknown) {
        if (!have_transrel_) {
          lx_.fail(t.line, fmt::format("unexpected section <{}> (expected Alphabet, States or TransRel)", t.text));
        }
        skip_section(t);  // global attributes of derived generator types
        continue;
      }
      if (sec < next_allowed) {
        lx_.fail(t.line, fmt::format("section <{}> repeated or out of order (libFAUDES reads Alphabet, States, "
                                     "TransRel, InitStates, MarkedStates, in this order)",
                                     t.text));
      }
      if (sec > kTransRel && !have_transrel_) {
        lx_.fail(t.line, fmt::format("<{}> before <TransRel> (TransRel is required and comes first)", t.text));
      }
      next_allowed = sec + 1;
      switch (sec) {
        case kAlphabet: read_alphabet(t); break;
        case kStates: read_states(t); break;
        case kTransRel: read_transrel(t); break;
        case kInitStates: read_state_set(t, /*initial=*/true); break;
        case kMarkedStates: read_state_set(t, /*initial=*/false); break;
        case kUnknown: break;
      }
    }
  }

  // Skips an attribute section of unknown meaning, nesting included (no
  // recursion: the input decides the depth).
  void skip_section(const Token& begin) {
    if (begin.closed) return;
    std::size_t depth = 1;
    while (depth > 0) {
      Token t = lx_.next();
      if (t.kind == Kind::Eof) lx_.fail(begin.line, fmt::format("section <{}> is never closed", begin.text));
      if (t.kind == Kind::Begin && !t.closed) ++depth;
      if (t.kind == Kind::End && --depth == 0 && t.text != begin.text) {
        lx_.fail(t.line, fmt::format("found {} closing <{}> of line {}", describe(t), begin.text, begin.line));
      }
    }
  }

  // libFAUDES reads attributes after each element and skips whatever it does
  // not know up to the next name, index, Consecutive or end of the set.
  void skip_attributes() {
    while (true) {
      const Token& t = lx_.peek();
      const Num n = number_kind(t);
      if (t.kind == Kind::Option || n == Num::Hex || n == Num::Boolean || n == Num::Float) {
        lx_.next();
      } else if (t.kind == Kind::Begin && t.text != "Consecutive") {
        skip_section(lx_.next());
      } else {
        return;
      }
    }
  }

  bool at_end_of(const Token& section) {
    const Token& t = lx_.peek();
    if (t.kind == Kind::Eof) lx_.fail(section.line, fmt::format("section <{}> is never closed", section.text));
    if (t.kind != Kind::End) return false;
    Token end = lx_.next();
    if (end.text != section.text) {
      lx_.fail(end.line, fmt::format("found {} closing <{}> of line {}", describe(end), section.text, section.line));
    }
    return true;
  }

  void read_alphabet(const Token& sec) {
    if (sec.closed) return;
    while (!at_end_of(sec)) {
      Token t = lx_.next();
      if (t.kind != Kind::String) lx_.fail(t.line, fmt::format("expected an event name in <{}>, found {}", sec.text, describe(t)));
      bool controllable = false;  // libFAUDES' default event flags
      const Token& attr = lx_.peek();
      std::uint64_t flags = 0;
      if (attr.kind == Kind::Option) {
        // As libFAUDES: 'C' sets controllable, 'c' clears it; other letters
        // (o, O, F, f, A, a) are about observability and forcibility.
        controllable = attr.text.find('C') != std::string::npos && attr.text.find('c') == std::string::npos;
        lx_.next();
      } else if (number_kind(attr, &flags) == Num::Hex) {
        controllable = (flags & 0x01) != 0;  // libFAUDES' controllable bit
        lx_.next();
      }
      skip_attributes();
      b_->add_event(t.text, controllable, t.line);
    }
  }

  void declare_state(std::uint64_t index, const std::string& name, int line) {
    if (index == 0 || index > UINT32_MAX) {
      lx_.fail(line, fmt::format("state index {} out of range (libFAUDES indices are 1 to {})",
                                 index == UINT64_MAX ? std::string("inf") : std::to_string(index), UINT32_MAX));
    }
    if (b_->num_states() >= max_states_) {
      lx_.fail(line, fmt::format("more than {} states: implausible for a file of this size", max_states_));
    }
    const StateId s = b_->add_state(name, line);
    if (!by_index_.emplace(index, s).second) lx_.fail(line, fmt::format("state index {} declared twice", index));
    max_index_ = std::max(max_index_, index);
    ++next_index_;
  }

  // Reads "<Consecutive> a b </Consecutive>" after its begin tag.
  std::pair<std::uint64_t, std::uint64_t> consecutive_range(const Token& begin) {
    if (begin.closed) lx_.fail(begin.line, "empty <Consecutive/>: expected <Consecutive> FIRST LAST </Consecutive>");
    const Token a = lx_.next(), z = lx_.next();
    std::uint64_t first = 0, last = 0;
    if (number_kind(a, &first) != Num::Integer || number_kind(z, &last) != Num::Integer) {
      lx_.fail(begin.line, "expected <Consecutive> FIRST LAST </Consecutive> with two integer indices");
    }
    const Token end = lx_.next();
    if (end.kind != Kind::End || end.text != "Consecutive") {
      lx_.fail(end.line, fmt::format("expected </Consecutive>, found {}", describe(end)));
    }
    if (first == 0 || last < first) lx_.fail(begin.line, fmt::format("invalid range {} to {} of consecutive states", first, last));
    if (last - first >= max_states_) {
      lx_.fail(begin.line, fmt::format("<Consecutive> range of {} states: implausible for a file of this size",
                                       last - first + 1));
    }
    return {first, last};
  }

  void read_states(const Token& sec) {
    if (sec.closed) return;
    bool implicit_index = false, explicit_index = false;
    while (!at_end_of(sec)) {
      Token t = lx_.next();
      std::uint64_t index = 0;
      const Num n = number_kind(t, &index);
      if (n == Num::Integer || n == Num::Hex || n == Num::Boolean) {
        declare_state(index, std::to_string(index), t.line);
        skip_attributes();
      } else if (t.kind == Kind::String) {
        std::string name = t.text;
        index = next_index_;
        const std::size_t hash = name.find('#');
        (hash == std::string::npos ? implicit_index : explicit_index) = true;
        if (hash != std::string::npos && hash + 1 < name.size()) {
          const std::string suffix = name.substr(hash + 1);
          const auto [p, ec] = std::from_chars(suffix.data(), suffix.data() + suffix.size(), index);
          if (ec != std::errc() || p != suffix.data() + suffix.size()) {
            lx_.fail(t.line, fmt::format("state '{}': the part after '#' must be the state's index", t.text));
          }
          name.resize(hash);
        }
        if (implicit_index && explicit_index) {
          lx_.fail(t.line, "states with an explicit index (name#index) mixed with states without one");
        }
        declare_state(index, name, t.line);
        skip_attributes();
      } else if (t.is_begin("Consecutive")) {
        const auto [first, last] = consecutive_range(t);
        for (std::uint64_t i = first; i <= last; ++i) declare_state(i, std::to_string(i), t.line);
      } else {
        lx_.fail(t.line, fmt::format("expected a state name or index in <{}>, found {}", sec.text, describe(t)));
      }
    }
  }

  // A state reference in TransRel, InitStates or MarkedStates.
  StateId state_ref(const Token& t, bool may_declare) {
    std::uint64_t index = 0;
    const Num n = number_kind(t, &index);
    if (n == Num::Integer || n == Num::Hex || n == Num::Boolean) {
      if (auto it = by_index_.find(index); it != by_index_.end()) return it->second;
      if (may_declare && implicit_by_index_) {
        implicit_by_name_ = false;
        declare_state(index, std::to_string(index), t.line);
        return by_index_.at(index);
      }
      lx_.fail(t.line, fmt::format("undeclared state index {}", t.text));
    }
    if (t.kind != Kind::String) lx_.fail(t.line, fmt::format("expected a state, found {}", describe(t)));
    if (may_declare && implicit_by_name_ && !b_->has_state(t.text)) {
      implicit_by_index_ = false;
      declare_state(max_index_ + 1, t.text, t.line);
    }
    return b_->state(t.text, t.line);
  }

  void read_transrel(const Token& sec) {
    have_transrel_ = true;
    // As libFAUDES 2.24e: with no states (events) declared so far, the
    // transitions declare them.
    implicit_by_index_ = implicit_by_name_ = b_->num_states() == 0;
    const bool implicit_events = b_->num_events() == 0;
    if (sec.closed) return;
    while (!at_end_of(sec)) {
      const Token x1 = lx_.next();
      const int line = x1.line;
      const StateId source = state_ref(x1, true);
      const Token ev = lx_.next();
      if (ev.kind != Kind::String) lx_.fail(ev.line, fmt::format("expected an event after state '{}', found {}", x1.text, describe(ev)));
      if (implicit_events && !b_->has_event(ev.text)) b_->add_event(ev.text, false, ev.line);
      const EventId event = b_->event(ev.text, ev.line);
      const Token x2 = lx_.peek();
      if (x2.kind != Kind::String) {
        lx_.fail(x2.line, fmt::format("expected the target state of '{} {}', found {}", x1.text, ev.text, describe(x2)));
      }
      lx_.next();
      const StateId target = state_ref(x2, true);
      skip_attributes();
      b_->add_transition(source, event, target, line);
    }
  }

  void read_state_set(const Token& sec, bool initial) {
    if (initial) init_line_ = sec.line;
    if (sec.closed) return;
    auto take = [&](StateId s, int line) {
      if (initial) {
        b_->set_initial(s, line);
        have_initial_ = true;
      } else {
        b_->set_marked(s);
      }
    };
    while (!at_end_of(sec)) {
      Token t = lx_.next();
      if (t.is_begin("Consecutive")) {
        const auto [first, last] = consecutive_range(t);
        for (std::uint64_t i = first; i <= last; ++i) {
          auto it = by_index_.find(i);
          if (it == by_index_.end()) lx_.fail(t.line, fmt::format("undeclared state index {} in <Consecutive>", i));
          take(it->second, t.line);
        }
        continue;
      }
      if (t.kind == Kind::Begin) {
        skip_section(t);
        continue;
      }
      if (t.kind == Kind::String && t.text.find('#') != std::string::npos) {
        lx_.fail(t.line, fmt::format("state '{}': a '#index' suffix is only allowed in <States>", t.text));
      }
      take(state_ref(t, false), t.line);
      skip_attributes();
    }
  }

  Lexer lx_;
  const std::string& file_;
  std::optional<AutomatonBuilder> b_;
  // libFAUDES state indices; TransRel, InitStates and MarkedStates may refer
  // to states by index even when the states have names.
  std::unordered_map<std::uint64_t, StateId> by_index_;
  std::uint64_t next_index_ = 1;  // libFAUDES numbers states by position in <States>
  std::uint64_t max_index_ = 0;
  // A range costs memory, not bytes: bound it by the input's size so a few
  // bytes cannot ask for billions of states.
  const std::uint64_t max_states_;
  bool implicit_by_index_ = false, implicit_by_name_ = false;
  bool have_transrel_ = false, have_initial_ = false;
  int init_line_ = 0;
};

// --- writing ---------------------------------------------------------------

[[noreturn]] void unrepresentable(const std::string& what, const std::string& name, const std::string& why) {
  throw InputError("", 0, fmt::format("{} '{}' cannot be represented in .gen: {}", what, name, why));
}

// libFAUDES' SymbolTable accepts only printable ASCII without blanks, '"' or '#'.
void check_symbol(const std::string& what, const std::string& name) {
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= ' ' || u >= 0x7f || c == '"' || c == '#') {
      unrepresentable(what, name, "libFAUDES names are printable ASCII without blanks, '\"' or '#'");
    }
  }
  if (name.empty()) unrepresentable(what, name, "empty name");
}

std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// A bare symbol is read back as the same string only if it starts with a
// letter (no quote, option, comment or number), is not a number keyword and
// holds nothing the lexer stops at or decodes.
std::string token(const std::string& s) {
  const bool bare = !s.empty() && is_alpha(s[0]) && s.find_first_of("<>&\"") == std::string::npos &&
                    s != "true" && s != "false" && s != "True" && s != "False" && s != "inf";
  return bare ? s : fmt::format("\"{}\"", escaped(s));
}

bool canonical_index(const std::string& s) {
  if (s.empty() || s.size() > 10 || s[0] == '0') return false;
  if (!std::all_of(s.begin(), s.end(), is_digit)) return false;
  return std::stoull(s) <= UINT32_MAX;
}

}  // namespace

Automaton parse_gen(std::string_view text, const std::string& file) { return GenReader(text, file).read(); }

std::string write_gen(const Automaton& a) {
  for (char c : a.name()) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      unrepresentable("generator name", a.name(), "libFAUDES reads control characters as blanks");
    }
  }
  // States whose names are all plain indices are written as indices, as
  // libFAUDES writes anonymous states; otherwise every state is written by
  // name (numeric-looking names quoted, so they stay names).
  bool by_index = true;
  for (StateId s = 0; s < a.num_states() && by_index; ++s) by_index = canonical_index(a.state_name(s));
  std::vector<std::string> states(a.num_states());
  for (StateId s = 0; s < a.num_states(); ++s) {
    states[s] = a.state_name(s);
    if (!by_index) {
      check_symbol("state", states[s]);
      states[s] = token(states[s]);
    }
  }
  std::vector<std::string> events(a.num_events());
  for (EventId e = 0; e < a.num_events(); ++e) {
    check_symbol("event", a.events().name(e));
    events[e] = token(a.events().name(e));
  }

  std::string out = a.name().empty() ? "<Generator>\n" : fmt::format("<Generator name=\"{}\">\n", escaped(a.name()));
  out += "\n<Alphabet>\n";
  for (EventId e = 0; e < a.num_events(); ++e) {
    out += events[e];
    out += a.events().controllable(e) ? " +C+\n" : "\n";
  }
  out += "</Alphabet>\n\n<States>\n";
  for (const std::string& s : states) out += s + "\n";
  out += "</States>\n\n<TransRel>\n";
  for (const Transition& t : a.transitions()) {
    out += fmt::format("{} {} {}\n", states[t.source], events[t.event], states[t.target]);
  }
  out += "</TransRel>\n\n<InitStates>\n";
  if (!a.empty()) out += states[a.initial()] + "\n";
  out += "</InitStates>\n\n<MarkedStates>\n";
  for (StateId s = 0; s < a.num_states(); ++s)
    if (a.marked(s)) out += states[s] + "\n";
  out += "</MarkedStates>\n\n</Generator>\n";
  return out;
}

}  // namespace shoal::des
