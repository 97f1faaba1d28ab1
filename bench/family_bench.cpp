// shoal_family_bench: the mission on N seeds of the scenario family
// (scenario/family.h, issue 15 point 7). Prints the share of the seeds that
// covered the area with every bound held, with its 95 % Wilson interval, the
// failure kinds counted, and for every failing seed its first failure and one
// command that reproduces it: the scenario is written to OUT/family-SEED.yaml
// and `build/shoal run OUT/family-SEED.yaml` runs it again (same seed, same
// run). One core; about 0.3 s per seed on the default family.
//
//   build/bench/shoal_family_bench [--runs 500] [--first 1] [--out out/family]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "scenario/family.h"
#include "scenario/scenario_io.h"
#include "sim/mission.h"
#include "sim/mission_coverage.h"
#include "sim/mission_output.h"
#include "sim/mission_setup.h"

using namespace shoal;
namespace fs = std::filesystem;

namespace {

// The first line of every file this bench writes: a file there that does not
// start with it is not ours and is never replaced.
constexpr const char* kHeader = "# shoal scenario family: scenario::plausible_scenario(";

struct Interval {
  double lo, hi;
};
// Wilson score interval for k successes in n trials at z = 1.96 (95 %).
Interval wilson(int k, int n) {
  const double z = 1.959963984540054, p = double(k) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z / (1 + z2n) * std::sqrt(p * (1 - p) / n + z2n / (4.0 * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

// The mode (plant state) of vehicle v at the sample nearest time t.
std::string mode_at(const sim::MissionResult& r, int v, double t) {
  const sim::VehicleSample* best = nullptr;
  for (const auto& s : r.samples) {
    if (s.vehicle != v) continue;
    if (!best || std::abs(s.period * r.h - t) < std::abs(best->period * r.h - t)) best = &s;
  }
  return best ? r.mode_of_state[v][best->sup_state] : std::string("?");
}

std::string last_modes(const sim::MissionResult& r) {
  std::string out;
  for (std::size_t v = 0; v < r.names.size(); ++v) {
    out += fmt::format("{}{} {}", v ? ", " : "", r.names[v], mode_at(r, static_cast<int>(v), r.mission_time));
  }
  return out;
}

// When vehicle v last changed state (an event that moved its supervisor).
double last_event_time(const sim::MissionResult& r, int v) {
  double t = 0;
  for (const auto& e : r.events) {
    if (e.vehicle == v && e.before != e.after) t = e.t;
  }
  return t;
}

// Why the leader's planner found no detour, side by side, from its last
// refusal notes in the event log ("no detour on the left: REASON: ..."),
// shortened to the reason's head (up to the first colon, without positions).
std::string planner_refusals(const sim::MissionResult& r) {
  std::string left, right;
  for (const auto& e : r.events) {
    if (e.vehicle != 0) continue;
    for (auto [prefix, out] : {std::pair{"no detour on the left: ", &left}, std::pair{"no detour on the right: ", &right}}) {
      if (e.note.rfind(prefix, 0) != 0) continue;
      std::string rest = e.note.substr(std::string(prefix).size());
      if (const auto at = rest.find(" (lane s = "); at != std::string::npos) rest.erase(at, rest.find(')', at) + 1 - at);
      *out = rest.substr(0, std::min(rest.find(':'), rest.find(" at s = ")));
    }
  }
  return fmt::format("left: {}; right: {}", left.empty() ? "?" : left, right.empty() ? "?" : right);
}

// Writes `text` to `p` unless a file that is not ours is there. Returns why
// not, or an empty string.
std::string write_ours(const fs::path& p, const std::string& text) {
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) return fmt::format("cannot create {}: {}", p.parent_path().string(), ec.message());
  if (fs::exists(fs::symlink_status(p))) {
    if (!fs::is_regular_file(fs::symlink_status(p))) return fmt::format("{} exists and is not a regular file", p.string());
    std::ifstream in(p);
    std::string first;
    std::getline(in, first);
    if (first.rfind(kHeader, 0) != 0) return fmt::format("{} exists and was not written by this bench", p.string());
  }
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) return fmt::format("cannot write {}", tmp.string());
  }
  fs::rename(tmp, p, ec);
  if (ec) return fmt::format("cannot move {} into place: {}", tmp.string(), ec.message());
  return {};
}

// The failure that happened first (mission_failures lists them by kind).
const sim::Failure& earliest(const std::vector<sim::Failure>& f) {
  return *std::min_element(f.begin(), f.end(), [](const sim::Failure& a, const sim::Failure& b) {
    return a.time.value_or(INFINITY) < b.time.value_or(INFINITY);
  });
}

struct Tally {
  int runs = 0, met = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"the mission on N seeds of the scenario family (issue 15, point 7)"};
  int runs = 500;
  std::uint64_t first = 1;
  std::string out = "out/family", shoal_exe = "build/shoal";
  app.add_option("--runs", runs, "number of seeds (default 500)")->check(CLI::Range(1, 1000000));
  app.add_option("--first", first, "first seed (default 1)");
  app.add_option("--out", out, "folder for the failing seeds' scenarios (default out/family)");
  app.add_option("--shoal", shoal_exe, "the program named in the printed commands (default build/shoal)");
  CLI11_PARSE(app, argc, argv);

  std::map<std::string, int> any_kind, first_kind, goal_kind, detour_kind, separation_modes, clearance_modes;
  std::map<std::size_t, Tally> by_fleet, by_obstacles;
  std::map<std::pair<std::size_t, std::size_t>, Tally> by_fleet_obstacles;
  std::map<std::string, Tally> by_place, by_shape;
  Tally with_outage, without_outage;
  int met = 0;
  double sim_seconds = 0, longest_share = 0;
  std::vector<std::string> lines;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < runs; ++i) {
    const std::uint64_t seed = first + static_cast<std::uint64_t>(i);
    scenario::FamilyDraw draw;
    const scenario::Scenario s = scenario::plausible_scenario(seed, {}, &draw);
    const sim::MissionResult r = sim::run_mission(sim::mission_setup(s));
    sim_seconds += r.simulated_seconds;
    const std::vector<sim::Failure> f = sim::mission_verdict(s, r);
    const bool ok = f.empty();
    met += ok;
    auto count = [ok](Tally& t) {
      ++t.runs;
      t.met += ok;
    };
    count(by_fleet[s.fleet.size()]);
    count(by_obstacles[s.obstacles.size()]);
    count(by_fleet_obstacles[{s.fleet.size(), s.obstacles.size()}]);
    count(by_shape[draw.shape]);
    count(s.link_outages.empty() ? without_outage : with_outage);
    for (const auto& p : draw.obstacle_places) count(by_place[p]);
    if (ok) {
      longest_share = std::max(longest_share, r.mission_time / s.duration);
      continue;
    }
    for (const auto& x : f) ++any_kind[x.kind];
    const sim::Failure& head = earliest(f);
    ++first_kind[head.kind];
    std::string detail;
    for (const auto& x : f) {
      if (x.kind == "goal_not_reached") {
        const std::string why = r.outcome.rfind("no feasible detour", 0) == 0 ? "no feasible detour"
                                : r.outcome.rfind("duration reached", 0) == 0 ? "duration reached"
                                                                              : r.outcome;
        ++goal_kind[why];
        if (why == "duration reached") {
          detail += fmt::format(" [final modes: {}; the leader's last event at t = {:.1f} s]", last_modes(r),
                                last_event_time(r, 0));
        } else if (why == "no feasible detour") {
          const std::string sides = planner_refusals(r);
          ++detour_kind[sides];
          detail += fmt::format(" [planner: {}]", sides);
        }
      } else if (x.kind == "separation") {
        const auto& c = r.separation;
        const std::string at_breach = fmt::format("{} / {}", mode_at(r, c.a, c.first_breach), mode_at(r, c.b, c.first_breach));
        ++separation_modes[at_breach];
        detail += fmt::format(" [separation: {} {} modes at the first breach {}, at the least {} / {}]", r.names[c.a],
                              r.names[c.b], at_breach, mode_at(r, c.a, c.time), mode_at(r, c.b, c.time));
      } else if (x.kind == "clearance") {
        const auto& c = r.clearance;
        const std::string m = mode_at(r, c.a, c.first_breach);
        ++clearance_modes[m];
        detail += fmt::format(" [clearance: {} in {} at the first breach]", r.names[c.a], m);
      }
    }
    const fs::path file = fs::path(out) / fmt::format("family-{}.yaml", seed);
    const std::string text = fmt::format("{}{}) (bench/family_bench.cpp); run: {} run {}\n", kHeader, seed, shoal_exe,
                                         file.string()) +
                             scenario::write_scenario(s);
    const std::string refused = write_ours(file, text);
    std::string kinds;
    for (const auto& x : f) kinds += (kinds.empty() ? "" : ",") + x.kind;
    lines.push_back(fmt::format("seed {} ({} AUVs, {} obstacles, {}): {}: {}{}\n    {}", seed, s.fleet.size(),
                                s.obstacles.size(), kinds, head.kind, head.reason, detail,
                                refused.empty() ? fmt::format("{} run {}", shoal_exe, file.string())
                                                : "(scenario not written: " + refused + ")"));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::printf("scenario family, seeds %llu-%llu (%d runs), %.0f s wall, %.2f s per run, %.0f simulated s per wall s\n",
              static_cast<unsigned long long>(first), static_cast<unsigned long long>(first + runs - 1), runs, wall,
              wall / runs, sim_seconds / wall);
  const Interval ci = wilson(met, runs);
  std::printf("covered the area with every bound held: %d of %d = %.1f %% (95 %% Wilson interval %.1f-%.1f %%)\n\n", met,
              runs, 100.0 * met / runs, 100 * ci.lo, 100 * ci.hi);
  std::printf("the longest run that covered the area used %.0f %% of its duration\n\n", 100 * longest_share);
  std::printf("failure kinds (seeds with at least one / seeds where it came first in time):\n");
  for (const auto& [k, n] : any_kind) std::printf("  %-22s %4d  %4d\n", k.c_str(), n, first_kind[k]);
  std::printf("goal_not_reached, by outcome:\n");
  for (const auto& [k, n] : goal_kind) std::printf("  %-40s %4d\n", k.c_str(), n);
  std::printf("no feasible detour, the leader's planner on each side:\n");
  for (const auto& [k, n] : detour_kind) std::printf("  %-60s %4d\n", k.c_str(), n);
  std::printf("separation, modes of the two vehicles at the first breach:\n");
  for (const auto& [k, n] : separation_modes) std::printf("  %-22s %4d\n", k.c_str(), n);
  std::printf("clearance, mode of the vehicle at the first breach:\n");
  for (const auto& [k, n] : clearance_modes) std::printf("  %-22s %4d\n", k.c_str(), n);
  auto table = [](const char* title, const auto& m) {
    std::printf("%s (met / runs):", title);
    for (const auto& [k, t] : m) std::printf("  %s: %d/%d", fmt::format("{}", k).c_str(), t.met, t.runs);
    std::printf("\n");
  };
  std::printf("\n");
  table("by fleet size", by_fleet);
  table("by obstacle count", by_obstacles);
  std::printf("by fleet size (rows) and obstacle count (columns), met / runs:\n");
  for (std::size_t n = 2; n <= 6; ++n) {
    std::printf("  %zu AUVs:", n);
    for (std::size_t k = 0; k <= 4; ++k) {
      const auto it = by_fleet_obstacles.find({n, k});
      const Tally t = it == by_fleet_obstacles.end() ? Tally{} : it->second;
      std::printf("  %3d/%-3d", t.met, t.runs);
    }
    std::printf("\n");
  }
  table("by area shape", by_shape);
  table("by obstacle placement (per obstacle)", by_place);
  std::printf("with a link outage (met / runs): %d/%d; without: %d/%d\n\n", with_outage.met, with_outage.runs,
              without_outage.met, without_outage.runs);
  std::printf("failing seeds (%zu): the kinds found, the earliest failure, details, and the command that reproduces it:\n",
              lines.size());
  for (const auto& l : lines) std::printf("%s\n", l.c_str());
  return 0;
}
