// `shoal run [FILE]`: the hybrid mission of a scenario (default: the paper's
// Sec. IV scenario, embedded), with its result folder.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "common/input_error.h"
#include "des/model_io.h"
#include "report/coverage.h"
#include "report/figure.h"
#include "report/result_folder.h"
#include "scenario/scenario_io.h"
#include "sim/mission.h"
#include "sim/mission_coverage.h"
#include "sim/mission_output.h"
#include "sim/mission_setup.h"

namespace shoal::cli {

namespace {

namespace fs = std::filesystem;

report::FigureInput figure_input(const scenario::Scenario& s, const sim::MissionResult& r) {
  report::FigureInput f;
  f.title = fmt::format("{}: {} ({:.0f} s)", s.name, r.outcome, r.mission_time);
  for (const auto& p : s.area.polygon) f.area.push_back({p.x(), p.y()});
  for (const auto& o : s.obstacles) {
    if (const auto* c = std::get_if<guidance::Circle>(&o)) {
      f.circles.push_back({c->center.x(), c->center.y(), c->radius});
    } else {
      std::vector<report::Point> poly;
      for (const auto& p : std::get<guidance::ConvexPolygon>(o).vertices) poly.push_back({p.x(), p.y()});
      f.polygons.push_back(poly);
    }
  }
  f.vehicle_names = r.names;
  f.tracks.resize(r.names.size());
  std::uint32_t last = 0;
  for (const auto& smp : r.samples) {
    if (smp.period % 5 == 0) f.tracks[smp.vehicle].points.push_back({smp.x.x, smp.x.y});
    last = std::max(last, smp.period);
  }
  // Five instants spread over the mission, as in the paper's Fig. 5 (none
  // when no period ran: there is nothing to show).
  for (int i = 0; i < 5 && !r.samples.empty(); ++i) {
    const std::uint32_t k = static_cast<std::uint32_t>(std::lround((i + 0.5) / 5.0 * last));
    report::FigureInput::Snapshot snap;
    snap.t = k * r.h;
    snap.poses.resize(r.names.size());
    snap.modes.resize(r.names.size());
    for (const auto& smp : r.samples) {
      if (smp.period != k) continue;
      snap.poses[smp.vehicle] = {smp.x.x, smp.x.y, smp.x.psi};
      snap.modes[smp.vehicle] = r.mode_of_state[smp.vehicle][smp.sup_state];
    }
    f.snapshots.push_back(snap);
  }
  return f;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw InputError(p.string(), 0, "cannot write");
}

struct RunOptions {
  std::string file, out, seed;
  bool out_given = false, seed_given = false, force = false;
  bool quiet = false, json = false;
};

std::string metres(double v) { return std::isfinite(v) ? fmt::format("{:.2f} m", v) : std::string("n/a"); }

std::string keeping_text(const sim::ErrorWindow& w) {
  if (w.ds.n == 0) return "never kept";
  return fmt::format("{:.3f} m / {:.4f} rad", w.ds.rms(), w.dtheta.rms());
}

void run_command(const RunOptions& o) {
  scenario::Scenario s;
  if (o.file.empty()) {
    s = scenario::default_scenario();
  } else {
    const scenario::Resolved r = resolve_input("scenario", o.file);
    s = scenario::parse_scenario(r.text, r.location, scenario::ResourceResolver::standard());
  }
  if (o.seed_given) s.seed = parse_seed("--seed", o.seed);
  // The default path is shoal's own (out/NAME-seedN): an earlier result there
  // is replaced; a path the user names is replaced only with --force.
  const fs::path target = o.out_given ? fs::path(o.out)
                                      : fs::path("out") / fmt::format("{}-seed{}", report::folder_name(s.name), s.seed);
  report::ResultFolder folder(target, o.out_given ? "--out" : "the default result folder", !o.out_given || o.force);
  folder.staging();  // before the run: a folder that cannot be written fails now, not after hours

  sim::MissionSetup setup = sim::mission_setup(s);
  const bool bar = !o.quiet && !o.json && ::isatty(STDERR_FILENO);
  if (bar) {
    setup.progress = [](double share) {
      const int w = 40, done = static_cast<int>(share * w);
      fmt::print(stderr, "\r[{}{}] {:3.0f} %", std::string(done, '#'), std::string(w - done, ' '), 100 * share);
    };
  }
  const sim::MissionResult r = sim::run_mission(setup);
  if (bar) fmt::print(stderr, "\r{}\r", std::string(60, ' '));

  const report::FigureInput fig = figure_input(s, r);
  const double covered = sim::mission_coverage(s, r);

  const std::vector<sim::Failure> failures = sim::mission_verdict(s, r);
  const fs::path out = folder.target();
  nlohmann::ordered_json extra = {{"scenario", s.name},
                                  {"seed", s.seed},
                                  {"min_separation_bound_m", s.min_separation},
                                  {"min_coverage_bound", s.min_coverage},
                                  {"covered_share", covered},
                                  {"swath_width_m", s.sensors.swath_width},
                                  {"files", {"trajectories.csv", "events.csv", "scenario.yaml", "summary.json",
                                             "figure.svg", "figure.png"}}};
  const nlohmann::ordered_json summary = sim::summary_json(r, failures, extra);
  const fs::path& tmp = folder.staging();
  write_text(tmp / "trajectories.csv", sim::trajectories_csv(r));
  write_text(tmp / "events.csv", sim::events_csv(r));
  write_text(tmp / "scenario.yaml", scenario::write_scenario(s));
  write_text(tmp / "summary.json", summary.dump(2) + "\n");
  report::render_figure(fig, (tmp / "figure.svg").string(), (tmp / "figure.png").string());
  folder.commit();

  Report rep(o.json);
  rep.line(fmt::format("scenario: {} ({}), seed {}", s.name, o.file.empty() ? "built in" : o.file, s.seed));
  rep.line(fmt::format("outcome: {} after {:.0f} s; covered {:.1f} % of the area outside obstacles", r.outcome,
                       r.mission_time, 100 * covered));
  rep.line(fmt::format("formation (RMS) KLF: {}; KRF: {}", keeping_text(r.keep_left), keeping_text(r.keep_right)));
  rep.line(fmt::format("min separation {}{}; min obstacle clearance {}{}; saturated {} of periods",
                       metres(r.separation.value), r.separation.measured() ? "" : " (fewer than two vehicles)",
                       metres(r.clearance.value), r.clearance.measured() ? "" : " (no obstacle)",
                       r.periods ? fmt::format("{:.1f} %", 100 * r.saturation_share()) : std::string("n/a")));
  rep.line(fmt::format("supervisor violations {}; leader's events in L(H): {}; {} events logged", r.violations,
                       r.leader_string_in_spec ? "yes" : "NO", r.events.size()));
  std::string live;
  for (std::size_t i = 0; i < r.final_states.size(); ++i) {
    const auto& f = r.final_states[i];
    live += fmt::format("{}{} {} ({})", i ? "; " : "", r.names[i], f.state,
                        f.marked ? std::string("marked")
                                 : fmt::format("{} event(s) from a marked state", f.events_to_marked));
  }
  rep.line("supervisors ended in: " + live);
  rep.line(failures.empty() ? std::string("verdict: goal met, every safety bound held")
                            : fmt::format("verdict: FAILED ({} failure(s)): {}", failures.size(), failures.front().reason));
  rep.line(fmt::format("{:.0f} simulated s per wall s; results in {}", r.simulated_seconds / std::max(r.wall_seconds, 1e-9),
                       out.string()));
  rep.data() = summary;
  rep.data()["out"] = out.string();
  rep.print();
  if (!failures.empty()) {
    fmt::print(stderr, "shoal: mission failed: {}{}; results in {}\n", failures.front().reason,
               failures.size() > 1 ? fmt::format(" (and {} more failure(s), see summary.json)", failures.size() - 1) : "",
               out.string());
    throw CLI::RuntimeError(kExitFailed);
  }
}

}  // namespace

void add_run_command(CLI::App& app) {
  static RunOptions o;
  auto* c = app.add_subcommand("run", "the hybrid mission of a scenario (default: the paper's Sec. IV scenario)");
  c->footer(std::string("Exit codes: 0 the area was covered with every safety bound held; 3 the mission failed (goal "
                        "not reached, two vehicles closer than min_separation, a vehicle inside an obstacle, a "
                        "supervisor refusal, the leader outside L(H)): results are written and stderr says why; 2 bad "
                        "input, nothing written; 1 internal error."));
  c->add_option("scenario", o.file,
                "scenario YAML file, looked for in the working folder, then the project's folder and the built-in "
                "copies (default: the built-in scenarios/paper_sec4.yaml)");
  c->add_option("--out", o.out,
                "result folder (default: out/NAME-seedN, replacing an earlier shoal result there); an existing "
                "non-empty path is refused unless it is a shoal result folder and --force is given")
      ->each([](const std::string&) { o.out_given = true; });
  c->add_flag("--force", o.force, "replace the --out folder if it holds an earlier shoal result (never anything else)");
  c->add_option("--seed", o.seed, "override the scenario's seed, a whole number in [0, 2^64 - 1] (default: the scenario's)")
      ->each([](const std::string&) { o.seed_given = true; });
  c->add_flag("--quiet", o.quiet, "no progress bar");
  c->add_flag("--json", o.json, "print the summary as JSON");
  c->callback([] { run_command(o); });
}

}  // namespace shoal::cli
