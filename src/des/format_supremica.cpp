// Supremica "Automata" XML:
//   <Automata name="...">
//     <Automaton name="M1" type="Plant|Specification|Supervisor">
//       <Events><Event id="0" label="a" controllable="false"/>...</Events>
//       <States><State id="0" name="idle" initial="true" accepting="true"/>...</States>
//       <Transitions><Transition source="0" dest="1" event="0"/>...</Transitions>
//     </Automaton> ...
//   </Automata>
// Event ids are shared by the file, but every automaton lists the events it
// uses, and only those make its alphabet (in the order listed). Events are
// controllable unless controllable="false".
#include <algorithm>
#include <cctype>
#include <unordered_map>

#include <fmt/format.h>
#include <pugixml.hpp>

#include "des/builder.h"
#include "des/formats.h"
#include "common/input_error.h"

namespace shoal::des {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

// The encoding named in "<?xml ... encoding='...'?>", lower-cased, or "".
std::string declared_encoding(std::string_view text) {
  if (text.substr(0, 5) != "<?xml") return "";
  const std::string_view decl = text.substr(0, text.find("?>"));
  const std::size_t key = decl.find("encoding");
  if (key == std::string_view::npos) return "";
  const std::size_t open = decl.find_first_of("\"'", key);
  if (open == std::string_view::npos) return "";
  const std::size_t close = decl.find(decl[open], open + 1);
  if (close == std::string_view::npos) return "";
  return lower(decl.substr(open + 1, close - open - 1));
}

// Latin-1 to UTF-8 ourselves (the benchmark files are ISO-8859-1), so that
// the buffer pugixml parses is the one whose offsets we turn into lines.
std::string to_utf8(std::string_view text) {
  const std::string enc = declared_encoding(text);
  if (enc != "iso-8859-1" && enc != "latin1" && enc != "latin-1" && enc != "iso8859-1") return std::string(text);
  std::string out;
  out.reserve(text.size());
  for (unsigned char c : text) {
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

class Lines {
 public:
  explicit Lines(std::string_view text) {
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') newlines_.push_back(i);
  }
  int at(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    const auto it = std::lower_bound(newlines_.begin(), newlines_.end(), static_cast<std::size_t>(offset));
    return static_cast<int>(it - newlines_.begin()) + 1;
  }

 private:
  std::vector<std::size_t> newlines_;
};

class SupremicaReader {
 public:
  SupremicaReader(const std::string& file, const Lines& lines) : file_(file), lines_(lines) {}

  [[noreturn]] void fail(const pugi::xml_node& n, const std::string& problem) const {
    throw InputError(file_, line(n), problem);
  }
  int line(const pugi::xml_node& n) const { return lines_.at(n.offset_debug()); }

  std::string required(const pugi::xml_node& n, const char* attr, const std::string& where) const {
    const pugi::xml_attribute a = n.attribute(attr);
    if (!a) fail(n, fmt::format("<{}> in {} has no '{}' attribute", n.name(), where, attr));
    return a.value();
  }

  bool flag(const pugi::xml_node& n, const char* attr, bool fallback, const std::string& where) const {
    const pugi::xml_attribute a = n.attribute(attr);
    if (!a) return fallback;
    const std::string v = a.value();
    if (v == "true") return true;
    if (v == "false") return false;
    fail(n, fmt::format("<{}> in {}: {}=\"{}\" (expected true or false)", n.name(), where, attr, v));
  }

  // Children named `tag` of the single section `section`, refusing anything else there.
  std::vector<pugi::xml_node> items(const pugi::xml_node& automaton, const char* section, const char* tag,
                                    const std::string& where) const {
    std::vector<pugi::xml_node> out;
    const pugi::xml_node sec = automaton.child(section);
    if (!sec) return out;
    if (sec.next_sibling(section)) fail(sec.next_sibling(section), fmt::format("second <{}> in {}", section, where));
    for (const pugi::xml_node& c : sec.children()) {
      if (c.type() != pugi::node_element) continue;
      if (std::string_view(c.name()) != tag) fail(c, fmt::format("unexpected <{}> in <{}> of {}", c.name(), section, where));
      out.push_back(c);
    }
    return out;
  }

  TypedAutomaton automaton(const pugi::xml_node& node) {
    const std::string name = required(node, "name", "the file");
    const std::string where = fmt::format("automaton '{}'", name);
    const pugi::xml_attribute type_attr = node.attribute("type");
    if (!type_attr) fail(node, fmt::format("{} has no type (expected Plant, Specification or Supervisor)", where));
    const std::string type = type_attr.value();
    Role role;
    if (type == "Plant") role = Role::Plant;
    else if (type == "Specification") role = Role::Specification;
    else if (type == "Supervisor") role = Role::Supervisor;
    else fail(node, fmt::format("{} has type '{}' (expected Plant, Specification or Supervisor)", where, type));

    AutomatonBuilder b(name, file_);
    std::unordered_map<std::string, EventId> events;
    for (const pugi::xml_node& e : items(node, "Events", "Event", where)) {
      const std::string id = required(e, "id", where);
      const pugi::xml_attribute label = e.attribute("label");
      const EventId ev = b.add_event(label ? label.value() : id, flag(e, "controllable", true, where), line(e));
      if (!events.emplace(id, ev).second) fail(e, fmt::format("event id '{}' listed twice in {}", id, where));
    }
    std::unordered_map<std::string, StateId> states;
    bool has_initial = false;
    for (const pugi::xml_node& s : items(node, "States", "State", where)) {
      const std::string id = required(s, "id", where);
      const pugi::xml_attribute state_name = s.attribute("name");
      // Forbidden states change what a supervisor may do; dropping the flag would change the problem.
      if (flag(s, "forbidden", false, where)) fail(s, fmt::format("forbidden states are not supported ({})", where));
      const StateId st = b.add_state(state_name ? state_name.value() : id, line(s));
      if (!states.emplace(id, st).second) fail(s, fmt::format("state id '{}' listed twice in {}", id, where));
      if (flag(s, "initial", false, where)) {
        b.set_initial(st, line(s));
        has_initial = true;
      }
      if (flag(s, "accepting", false, where)) b.set_marked(st);
    }
    if (!has_initial && !states.empty()) fail(node, fmt::format("{} has no initial state", where));
    for (const pugi::xml_node& t : items(node, "Transitions", "Transition", where)) {
      auto state = [&](const char* attr) {
        const std::string id = required(t, attr, where);
        const auto it = states.find(id);
        if (it == states.end()) fail(t, fmt::format("transition {}=\"{}\": no such state in {}", attr, id, where));
        return it->second;
      };
      const StateId source = state("source"), target = state("dest");
      const std::string ev = required(t, "event", where);
      const auto it = events.find(ev);
      if (it == events.end()) {
        fail(t, fmt::format("transition event=\"{}\": {} does not list this event in <Events>", ev, where));
      }
      b.add_transition(source, it->second, target, line(t));
    }
    return {b.build(/*allow_empty=*/true), role};
  }

 private:
  const std::string& file_;
  const Lines& lines_;
};

}  // namespace

std::vector<TypedAutomaton> parse_supremica(std::string_view text, const std::string& file) {
  const std::string utf8 = to_utf8(text);
  const Lines lines(utf8);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed =
      doc.load_buffer(utf8.data(), utf8.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed) {
    throw InputError(file, lines.at(parsed.offset), fmt::format("XML syntax error: {}", parsed.description()));
  }
  const pugi::xml_node root = doc.document_element();
  if (std::string_view(root.name()) != "Automata") {
    throw InputError(file, lines.at(root.offset_debug()),
                     fmt::format("expected a Supremica <Automata> document, found <{}>", root.name()));
  }
  SupremicaReader reader(file, lines);
  std::vector<TypedAutomaton> out;
  std::unordered_map<std::string, int> seen;  // automaton name -> line
  for (const pugi::xml_node& a : root.children()) {
    if (a.type() != pugi::node_element) continue;
    if (std::string_view(a.name()) != "Automaton") reader.fail(a, fmt::format("unexpected <{}> in <Automata>", a.name()));
    out.push_back(reader.automaton(a));
    const auto [it, fresh] = seen.emplace(out.back().automaton.name(), reader.line(a));
    if (!fresh) reader.fail(a, fmt::format("second automaton named '{}' (first on line {})", it->first, it->second));
  }
  if (out.empty()) throw InputError(file, lines.at(root.offset_debug()), "<Automata> holds no <Automaton>");
  return out;
}

}  // namespace shoal::des
