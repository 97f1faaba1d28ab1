// `shoal des ...`: the supervisory-control engine on the command line.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "des/checks.h"
#include "common/input_error.h"
#include "des/language.h"
#include "des/minimize.h"
#include "des/model_io.h"
#include "des/operations.h"
#include "des/phi.h"
#include "des/synthesis.h"

namespace shoal::cli {

namespace des = shoal::des;
using nlohmann::ordered_json;

namespace {

// Loaded model files, kept alive while the command runs.
struct Models {
  std::vector<std::unique_ptr<des::Automaton>> owned;
  std::vector<const des::Automaton*> plants, specs;

  const des::Automaton* keep(des::Automaton a) {
    owned.push_back(std::make_unique<des::Automaton>(std::move(a)));
    return owned.back().get();
  }
  // A Supremica file given to --plant contributes its Plant automata, to
  // --spec its Specification and Supervisor automata; --system both.
  void load(const std::string& path, bool as_plant, bool as_spec) {
    auto all = des::read_models(path);
    const bool typed = des::format_from_path(path) == des::Format::Supremica;
    std::size_t taken = 0;
    for (auto& t : all) {
      const bool is_plant = !typed || t.role == des::Role::Plant;
      if (as_plant && is_plant) {
        plants.push_back(keep(std::move(t.automaton)));
        ++taken;
      } else if (as_spec && (!typed || !is_plant)) {
        specs.push_back(keep(std::move(t.automaton)));
        ++taken;
      }
    }
    if (taken == 0) {
      throw InputError(path, 0, as_plant && !as_spec ? "holds no automaton of type Plant"
                                                      : "holds no automaton of type Specification or Supervisor");
    }
  }
};

// Model files are found in the working folder, then the project's data.
constexpr const char* kFound = ", found in the working folder, then the project's data";
constexpr long long kMaxStatesLimit = UINT32_MAX - 1;

std::string model_file(std::string_view option, const std::string& path) { return resolve_input_path(option, path); }

struct SystemOptions {
  std::vector<std::string> plant_files, spec_files, system_files;
  std::string max_states = std::to_string(kMaxStatesLimit);
};

void add_system_options(CLI::App* cmd, SystemOptions& o) {
  cmd->add_option("--plant,-p", o.plant_files, std::string("plant component (repeat to compose several)") + kFound)
      ->type_name("FILE");
  cmd->add_option("--spec,-s", o.spec_files, std::string("specification component (repeat to compose several)") + kFound)
      ->type_name("FILE");
  cmd->add_option("--system", o.system_files,
                  std::string("Supremica XML file: its Plant and Specification automata") + kFound)
      ->type_name("FILE");
  cmd->add_option("--max-states", o.max_states,
                  fmt::format("stop with an error if the product grows past this many states, in [1, {}]", kMaxStatesLimit))
      ->type_name("N")
      ->capture_default_str();
}

// -o "" is refused (the folder and the file are checked when the command runs).
CLI::Validator output_file() {
  return CLI::Validator([](std::string& s) { return s.empty() ? std::string("empty path: name the file to write") : std::string(); },
                        "");
}

std::uint64_t max_states(const SystemOptions& o) {
  return static_cast<std::uint64_t>(parse_integer("--max-states", o.max_states, 1, kMaxStatesLimit));
}

Models load_system(const SystemOptions& o, bool need_spec) {
  Models m;
  for (const auto& f : o.plant_files) m.load(model_file("--plant", f), true, false);
  for (const auto& f : o.spec_files) m.load(model_file("--spec", f), false, true);
  for (const auto& f : o.system_files) m.load(model_file("--system", f), true, true);
  if (m.plants.empty()) throw InputError("", 0, "no plant: give --plant FILE (or --system FILE.xml)");
  if (need_spec && m.specs.empty()) throw InputError("", 0, "no specification: give --spec FILE (or --system FILE.xml)");
  return m;
}

std::string join(const std::vector<std::string>& w, const char* sep = " ") {
  std::string s;
  for (const auto& x : w) s += (s.empty() ? "" : sep) + x;
  return s;
}

std::string components_line(const std::vector<const des::Automaton*>& comps) {
  std::vector<std::string> parts;
  for (const auto* a : comps) {
    parts.push_back(fmt::format("{} ({} states, {} transitions)", a->name().empty() ? a->source() : a->name(),
                                a->num_states(), a->num_transitions()));
  }
  return join(parts, ", ");
}

ordered_json components_json(const std::vector<const des::Automaton*>& comps) {
  ordered_json j = ordered_json::array();
  for (const auto* a : comps) {
    j.push_back({{"name", a->name()}, {"file", a->source()}, {"states", a->num_states()},
                 {"transitions", a->num_transitions()}});
  }
  return j;
}

des::Format output_format(const std::string& out, const std::string& format) {
  if (!format.empty()) {
    auto f = des::format_from_name(format);
    if (!f || *f == des::Format::Supremica) {
      throw InputError("", 0, fmt::format("--format: '{}' is not one of yaml, gen, fsm, dot", format));
    }
    return *f;
  }
  auto f = des::format_from_path(out);
  if (!f || *f == des::Format::Supremica) {
    throw InputError(out, 0, "cannot tell the output format from the extension; give --format yaml|gen|fsm|dot");
  }
  return *f;
}

void write_output(const des::Automaton& a, const std::string& out, const std::string& format, Report& rep) {
  if (out.empty()) return;
  const des::Format f = output_format(out, format);
  des::write_file_atomically(out, des::render(a, f));
  rep.line(fmt::format("written: {} ({})", out, des::format_name(f)));
  rep.data()["output"] = {{"file", out}, {"format", des::format_name(f)}};
}

void add_phi(const des::PhiTable& t, Report& rep) {
  std::size_t name_w = 5;
  for (const auto& e : t.events) name_w = std::max(name_w, e.size());
  std::string head = fmt::format("{:<6}", "state");
  for (const auto& e : t.events) head += fmt::format(" {:<{}}", e, name_w);
  rep.line("phi (1 enabled, 0 disabled, - not possible in the plant state):");
  rep.line(head + "  supervisor state / plant state");
  ordered_json rows = ordered_json::array();
  for (std::size_t r = 0; r < t.states.size(); ++r) {
    std::string row = fmt::format("{:<6}", r + 1);
    ordered_json phi = ordered_json::object();
    for (std::size_t c = 0; c < t.events.size(); ++c) {
      const char sym = des::control_symbol(t.at(r, c));
      row += fmt::format(" {:<{}}", sym, name_w);
      phi[t.events[c]] = std::string(1, sym);
    }
    rep.line(row + fmt::format("  {} / {}", t.states[r], t.plant_states[r]));
    rows.push_back({{"state", r + 1}, {"name", t.states[r]}, {"plant_state", t.plant_states[r]}, {"phi", phi}});
  }
  rep.data()["phi"] = {{"events", t.events}, {"rows", rows}};
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

// ---- des info ---------------------------------------------------------------

void info_command(const std::string& given, bool json) {
  const std::string file = model_file("file", given);
  Report rep(json);
  auto all = des::read_models(file);
  ordered_json list = ordered_json::array();
  for (const auto& t : all) {
    const des::Automaton& a = t.automaton;
    std::size_t controllable = 0, marked = 0;
    std::vector<std::string> uc;
    for (des::EventId e = 0; e < a.num_events(); ++e) {
      if (a.events().controllable(e)) {
        ++controllable;
      } else {
        uc.push_back(a.events().name(e));
      }
    }
    for (des::StateId s = 0; s < a.num_states(); ++s) marked += a.marked(s);
    const auto acc = des::accessible_states(a);
    const auto co = des::coaccessible_states(a);
    std::size_t n_acc = 0, n_co = 0, n_trim = 0;
    for (std::size_t s = 0; s < acc.size(); ++s) {
      n_acc += acc[s];
      n_co += co[s];
      n_trim += acc[s] && co[s];
    }
    const char* role = t.role == des::Role::Plant ? "plant" : t.role == des::Role::Specification ? "specification" : "supervisor";
    rep.line(fmt::format("{} '{}'{}", file, a.name(),
                         des::format_from_path(file) == des::Format::Supremica ? fmt::format(" ({})", role) : ""));
    rep.line(fmt::format("  states: {} (marked {}, accessible {}, coaccessible {}), initial: {}", a.num_states(), marked,
                         n_acc, n_co, a.empty() ? "none" : a.state_name(a.initial())));
    rep.line(fmt::format("  events: {} ({} controllable), uncontrollable: {{{}}}", a.num_events(), controllable,
                         join(uc, ", ")));
    rep.line(fmt::format("  transitions: {}; trim: {}", a.num_transitions(), n_trim == a.num_states() ? "yes" : "no"));
    list.push_back({{"name", a.name()}, {"role", role}, {"states", a.num_states()}, {"marked", marked},
                    {"initial", a.empty() ? "" : a.state_name(a.initial())}, {"events", a.num_events()},
                    {"controllable_events", controllable}, {"uncontrollable", uc},
                    {"transitions", a.num_transitions()}, {"accessible", n_acc}, {"coaccessible", n_co},
                    {"trim", n_trim == a.num_states()}});
  }
  rep.data()["file"] = file;
  rep.data()["automata"] = list;
  rep.print();
}

// ---- des check ----------------------------------------------------------------

std::string witness_text(const std::optional<des::Witness>& w, bool with_event) {
  if (!w) return "";
  std::string word = w->word.empty() ? "(empty string)" : join(w->word);
  if (with_event) return fmt::format("after '{}' the uncontrollable event '{}' escapes", word, w->event);
  return fmt::format("'{}'", word);
}

ordered_json witness_json(const std::optional<des::Witness>& w) {
  if (!w) return nullptr;
  ordered_json j = {{"word", w->word}};
  if (!w->event.empty()) j["event"] = w->event;
  return j;
}

void check_command(const SystemOptions& o, bool json) {
  des::ExploreOptions eo;
  eo.max_states = max_states(o);
  Models m = load_system(o, true);
  const des::CheckReport r = des::check_specification({m.plants, m.specs}, eo);
  Report rep(json);
  rep.line(fmt::format("plant: {}", components_line(m.plants)));
  rep.line(fmt::format("spec:  {}", components_line(m.specs)));
  rep.line(fmt::format("G || H: {} states, {} transitions; K = Lm(G || H){}", r.product_states, r.product_transitions,
                       r.k_empty ? " is empty" : ""));
  rep.line(fmt::format("controllable w.r.t. L(G): {}{}", r.controllable ? "yes" : "no",
                       r.controllable ? "" : " -- " + witness_text(r.controllability_witness, true)));
  rep.line(fmt::format("Lm(G)-closed:             {}{}", r.lm_closed ? "yes" : "no",
                       r.lm_closed ? "" : " -- " + witness_text(r.closure_witness, false) +
                                              " is in Lm(G) and a prefix of K, but not in K"));
  rep.line(fmt::format("nonblocking (G || H):     {}{}", r.nonblocking ? "yes" : "no",
                       r.nonblocking ? "" : " -- after " + witness_text(r.blocking_witness, false) +
                                                " no marked state can be reached"));
  rep.data()["plant"] = components_json(m.plants);
  rep.data()["spec"] = components_json(m.specs);
  rep.data()["product"] = {{"states", r.product_states}, {"transitions", r.product_transitions}, {"k_empty", r.k_empty}};
  rep.data()["controllable"] = {{"holds", r.controllable}, {"counterexample", witness_json(r.controllability_witness)}};
  rep.data()["lm_closed"] = {{"holds", r.lm_closed}, {"counterexample", witness_json(r.closure_witness)}};
  rep.data()["nonblocking"] = {{"holds", r.nonblocking}, {"counterexample", witness_json(r.blocking_witness)}};
  const bool holds = r.controllable && r.lm_closed && r.nonblocking;
  rep.data()["passed"] = holds;
  rep.print();
  if (!holds) {
    // A check that does not pass is a result, not an error: exit 3 (cli/exit_codes.h).
    std::string failed;
    for (auto [ok, name] : {std::pair{r.controllable, "not controllable"}, std::pair{r.lm_closed, "not Lm(G)-closed"},
                            std::pair{r.nonblocking, "blocking"}}) {
      if (!ok) failed += (failed.empty() ? "" : ", ") + std::string(name);
    }
    fmt::print(stderr, "shoal: des check: the specification is {}\n", failed);
    throw CLI::RuntimeError(kExitFailed);
  }
}

// ---- des synth -----------------------------------------------------------------

struct SynthOptions {
  SystemOptions system;
  std::string out, format, events, name = "supervisor";
  bool table = false;
};

void synth_command(const SynthOptions& o, bool json) {
  des::ExploreOptions eo;
  eo.max_states = max_states(o.system);
  if (!o.out.empty()) check_output_path("--out", o.out);
  Models m = load_system(o.system, true);
  const des::SynthesisResult r = des::synthesize({m.plants, m.specs}, eo);
  const auto& st = r.stats;
  Report rep(json);
  rep.line(fmt::format("plant: {}", components_line(m.plants)));
  rep.line(fmt::format("spec:  {}", components_line(m.specs)));
  rep.line(fmt::format("G x H: {} states, {} transitions ({:.3f} s)", st.product_states, st.product_transitions,
                       st.explore_seconds));
  std::string pruned = "nothing";
  if (st.removed_uncontrollable + st.removed_blocking + st.unreachable > 0) {
    pruned = fmt::format(
        "{} states with an uncontrollable event the spec forbids, {} more that reach a removed state by "
        "uncontrollable events, {} blocking, {} unreachable after the removals",
        st.bad_states, st.removed_uncontrollable - st.bad_states, st.removed_blocking, st.unreachable);
  }
  rep.line(fmt::format("fixpoint: {} iteration{} ({:.3f} s); pruned: {}", st.iterations, st.iterations == 1 ? "" : "s",
                       st.fixpoint_seconds, pruned));
  ordered_json examples = ordered_json::array();
  for (const auto& ex : r.examples) {
    const std::string state = des::product_state_name(r.graph, ex.state);
    const std::string why = ex.event == des::kNoEvent
                                ? "cannot reach a marked state"
                                : fmt::format("uncontrollable '{}' leaves the specification", r.graph.alphabet.name(ex.event));
    rep.line(fmt::format("  e.g. removed {}: {}", state, why));
    examples.push_back({{"state", state}, {"reason", why}});
  }
  if (r.empty()) {
    rep.line("supervisor: EMPTY (no nonblocking controllable behaviour satisfies the specification)");
  } else {
    rep.line(fmt::format("supervisor: {} states, {} transitions (controllable, nonblocking)", st.supervisor_states,
                         st.supervisor_transitions));
  }
  rep.data()["plant"] = components_json(m.plants);
  rep.data()["spec"] = components_json(m.specs);
  rep.data()["product"] = {{"states", st.product_states}, {"transitions", st.product_transitions},
                           {"seconds", st.explore_seconds}};
  rep.data()["fixpoint"] = {{"iterations", st.iterations},
                            {"bad_states", st.bad_states},
                            {"removed_uncontrollable", st.removed_uncontrollable},
                            {"removed_blocking", st.removed_blocking},
                            {"unreachable", st.unreachable},
                            {"examples", examples},
                            {"seconds", st.fixpoint_seconds}};
  rep.data()["supervisor"] = {{"empty", r.empty()}, {"states", st.supervisor_states},
                              {"transitions", st.supervisor_transitions}};
  if (o.table && !r.empty()) add_phi(des::phi_from_synthesis(r, split_commas(o.events)), rep);
  if (!o.out.empty()) write_output(des::supervisor_automaton(r, o.name), o.out, o.format, rep);
  rep.print();
}

// ---- des table -------------------------------------------------------------------

void table_command(const std::string& sup_given, const std::vector<std::string>& plant_files,
                   const std::string& events, bool json) {
  const std::string sup_file = model_file("supervisor", sup_given);
  Models m;
  for (const auto& f : plant_files) m.load(model_file("--plant", f), true, false);
  if (m.plants.empty()) throw InputError("", 0, "no plant: give --plant FILE");
  const des::Automaton sup = des::read_automaton(sup_file);
  Report rep(json);
  rep.line(fmt::format("supervisor: {} ({} states); plant: {}", sup_file, sup.num_states(), components_line(m.plants)));
  rep.data()["supervisor"] = sup_file;
  add_phi(des::phi_from_supervisor(sup, m.plants, split_commas(events)), rep);
  rep.print();
}

// ---- des compose / trim / minimize / compare -------------------------------------

void compose_command(const std::vector<std::string>& files, const std::string& out, const std::string& format,
                     bool strict, bool json) {
  if (!out.empty()) check_output_path("--out", out);
  Models m;
  for (const auto& f : files) {
    for (auto& t : des::read_models(model_file("files", f))) m.plants.push_back(m.keep(std::move(t.automaton)));
  }
  const des::Composition c = strict ? des::product(m.plants) : des::parallel(m.plants);
  Report rep(json);
  rep.line(fmt::format("{}: {}", strict ? "product" : "parallel composition", components_line(m.plants)));
  rep.line(fmt::format("result: {} states, {} transitions, {} events", c.automaton.num_states(),
                       c.automaton.num_transitions(), c.automaton.num_events()));
  rep.data()["components"] = components_json(m.plants);
  rep.data()["operation"] = strict ? "product" : "parallel";
  rep.data()["result"] = {{"states", c.automaton.num_states()}, {"transitions", c.automaton.num_transitions()},
                          {"events", c.automaton.num_events()}};
  write_output(c.automaton, out, format, rep);
  rep.print();
}

void unary_command(const std::string& op, const std::string& given, const std::string& out,
                   const std::string& format, bool json) {
  if (!out.empty()) check_output_path("--out", out);
  const std::string file = model_file("file", given);
  const des::Automaton a = des::read_automaton(file);
  des::Automaton r = op == "trim" ? des::trim(a) : op == "minimize" ? des::minimize(a) : des::accessible(a);
  Report rep(json);
  rep.line(fmt::format("{} {}: {} states, {} transitions -> {} states, {} transitions", op, file, a.num_states(),
                       a.num_transitions(), r.num_states(), r.num_transitions()));
  rep.data()["operation"] = op;
  rep.data()["input"] = {{"file", file}, {"states", a.num_states()}, {"transitions", a.num_transitions()}};
  rep.data()["result"] = {{"states", r.num_states()}, {"transitions", r.num_transitions()}};
  write_output(r, out, format, rep);
  rep.print();
}

void compare_command(const std::string& fa, const std::string& fb, bool json) {
  const des::Automaton a = des::read_automaton(model_file("a", fa)), b = des::read_automaton(model_file("b", fb));
  Report rep(json);
  auto show = [&](const char* what, const des::InclusionResult& r) {
    rep.line(fmt::format("{}: {}{}", what, r.included ? "yes" : "no",
                         r.included ? "" : fmt::format(" -- witness '{}'", join(*r.witness))));
    rep.data()[what] = {{"holds", r.included}, {"witness", r.witness ? ordered_json(*r.witness) : ordered_json()}};
  };
  show("L(A) in L(B)", des::closed_language_included(a, b));
  show("L(B) in L(A)", des::closed_language_included(b, a));
  show("Lm(A) in Lm(B)", des::marked_language_included(a, b));
  show("Lm(B) in Lm(A)", des::marked_language_included(b, a));
  const auto eq = des::language_equivalence(a, b);
  rep.line(fmt::format("equal: L {}, Lm {}", eq.closed_equal ? "yes" : "no", eq.marked_equal ? "yes" : "no"));
  rep.data()["closed_equal"] = eq.closed_equal;
  rep.data()["marked_equal"] = eq.marked_equal;
  rep.print();
}

}  // namespace

void add_des_commands(CLI::App& app) {
  auto* des_cmd = app.add_subcommand("des", "discrete-event systems: supervisor synthesis and analysis");
  des_cmd->require_subcommand(1);

  // Options live as long as the app: callbacks run inside app.parse().
  static bool json = false;
  auto json_flag = [](CLI::App* c) { c->add_flag("--json", json, "print the result as JSON"); };

  {
    static std::string file;
    auto* c = des_cmd->add_subcommand("info", "states, events, transitions and trimness of a model file");
    c->add_option("file", file, std::string("model file (.yaml, .gen, .fsm, .xml)") + kFound)->required();
    json_flag(c);
    c->callback([] { info_command(file, json); });
  }
  {
    static SystemOptions o;
    auto* c = des_cmd->add_subcommand("check", "controllability, Lm(G)-closure and nonblocking of a specification");
    add_system_options(c, o);
    json_flag(c);
    c->callback([] { check_command(o, json); });
  }
  {
    static SynthOptions o;
    auto* c = des_cmd->add_subcommand("synth", "supremal controllable nonblocking supervisor");
    add_system_options(c, o.system);
    c->add_option("-o,--out", o.out, "write the supervisor to this file")->type_name("FILE")->check(output_file());
    c->add_option("--format", o.format, "output format: yaml, gen, fsm, dot (default: from the extension)");
    c->add_option("--name", o.name, "name of the supervisor automaton")->capture_default_str();
    c->add_flag("--table", o.table, "print the control map phi");
    c->add_option("--events", o.events, "phi columns, comma separated (default: controllable plant events)");
    json_flag(c);
    c->callback([] { synth_command(o, json); });
  }
  {
    static std::string sup, events;
    static std::vector<std::string> plants;
    auto* c = des_cmd->add_subcommand("table", "the control map phi of a supervisor over a plant (Table I layout)");
    c->add_option("supervisor", sup, std::string("supervisor model file") + kFound)->required();
    c->add_option("--plant,-p", plants, std::string("plant component (repeat to compose several)") + kFound)->required();
    c->add_option("--events", events, "columns, comma separated (default: controllable plant events)");
    json_flag(c);
    c->callback([] { table_command(sup, plants, events, json); });
  }
  {
    static std::vector<std::string> files;
    static std::string out, format;
    static bool strict = false;
    auto* c = des_cmd->add_subcommand("compose", "parallel composition of two or more models");
    c->add_option("files", files, std::string("model files") + kFound)->required()->expected(2, -1);
    c->add_option("-o,--out", out, "write the result to this file")->type_name("FILE")->check(output_file());
    c->add_option("--format", format, "output format: yaml, gen, fsm, dot (default: from the extension)");
    c->add_flag("--product", strict, "strict synchronous product (only events common to all occur)");
    json_flag(c);
    c->callback([] { compose_command(files, out, format, strict, json); });
  }
  for (const char* op : {"trim", "minimize", "accessible"}) {
    struct Args {
      std::string file, out, format;
    };
    static std::vector<std::unique_ptr<Args>> args;
    args.push_back(std::make_unique<Args>());
    Args* a = args.back().get();
    auto* c = des_cmd->add_subcommand(op, op == std::string("minimize") ? "state minimization (L and Lm kept)"
                                          : op == std::string("trim")   ? "accessible and coaccessible part"
                                                                        : "accessible part");
    c->add_option("file", a->file, std::string("model file") + kFound)->required();
    c->add_option("-o,--out", a->out, "write the result to this file")->type_name("FILE")->check(output_file());
    c->add_option("--format", a->format, "output format: yaml, gen, fsm, dot (default: from the extension)");
    json_flag(c);
    std::string name = op;
    c->callback([a, name] { unary_command(name, a->file, a->out, a->format, json); });
  }
  {
    static std::string a, b;
    auto* c = des_cmd->add_subcommand("compare", "language inclusion and equivalence of two models");
    c->add_option("a", a, std::string("model A") + kFound)->required();
    c->add_option("b", b, std::string("model B") + kFound)->required();
    json_flag(c);
    c->callback([] { compare_command(a, b, json); });
  }
  {
    static std::string in, out, format;
    auto* c = des_cmd->add_subcommand("convert", "convert a model between yaml, gen, fsm (and export dot)");
    c->add_option("input", in, std::string("model file") + kFound)->required();
    c->add_option("-o,--out", out, "output file")->required()->type_name("FILE")->check(output_file());
    c->add_option("--format", format, "output format (default: from the extension)");
    json_flag(c);
    c->callback([] {
      check_output_path("--out", out);
      const des::Automaton a = des::read_automaton(model_file("input", in));
      Report rep(json);
      write_output(a, out, format, rep);
      rep.print();
    });
  }
}

}  // namespace shoal::cli
