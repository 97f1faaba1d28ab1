// `shoal follow` and `shoal formation`: one vehicle, or a leader and a chain
// of followers, on a path under the sampled-data laws.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "cli/commands.h"
#include "cli/output.h"
#include "control/gains.h"
#include "common/input_error.h"
#include "des/model_io.h"
#include "guidance/lawnmower.h"
#include "sim/follow.h"
#include "sim/formation.h"
#include "vehicle/params_io.h"

namespace shoal::cli {

namespace {

using guidance::Vec2;

struct PathOptions {
  std::string path_file, lawnmower_file;
  double line = 0, circle = 0;
  double spacing = 20, heading_deg = 0;
  std::string first_turn = "left";
};

struct RunOptions {
  std::string vehicle = std::string(SHOAL_SOURCE_DIR) + "/models/vehicles/paper_auv.yaml";
  std::string gains = std::string(SHOAL_SOURCE_DIR) + "/models/gains/hand_tuned.yaml";
  std::string start, csv;
  double duration = 300, transient = 100, noise_scale = 1;
  std::uint64_t seed = 1;
  bool json = false;
};

void add_path_options(CLI::App* c, PathOptions& p) {
  auto* g = c->add_option_group("path", "the path to follow (exactly one)");
  g->add_option("--path", p.path_file, "YAML file with waypoints: [[x, y], ...] (a cubic spline through them)");
  g->add_option("--line", p.line, "a straight lane of this length (m) along +x")->check(CLI::PositiveNumber);
  g->add_option("--circle", p.circle, "five laps of a circle of this radius (m), counter-clockwise")
      ->check(CLI::PositiveNumber);
  g->add_option("--lawnmower", p.lawnmower_file, "YAML file with polygon: [[x, y], ...] (convex survey area)");
  g->require_option(1);
  c->add_option("--spacing", p.spacing, "lawn-mower lane spacing (m), the formation's total swath");
  c->add_option("--heading", p.heading_deg, "lawn-mower lane direction (degrees)");
  c->add_option("--first-turn", p.first_turn, "lawn-mower: left or right")->check(CLI::IsMember({"left", "right"}));
}

void add_run_options(CLI::App* c, RunOptions& o) {
  c->add_option("--vehicle", o.vehicle, "vehicle file")->check(CLI::ExistingFile);
  c->add_option("--gains", o.gains, "gains file")->check(CLI::ExistingFile);
  c->add_option("--start", o.start, "initial state x,y,psi,u,v,r (default: at the path start, on course, 1.5 m/s)");
  c->add_option("--duration", o.duration, "simulated time (s)")->check(CLI::PositiveNumber);
  c->add_option("--transient", o.transient, "statistics start after this (s)")->check(CLI::NonNegativeNumber);
  c->add_option("--seed", o.seed, "seed of the measurement errors");
  c->add_option("--noise-scale", o.noise_scale, "multiplies every measurement-error bound")->check(CLI::NonNegativeNumber);
  c->add_option("--csv", o.csv, "write the trajectory (one row per vehicle and period)");
  c->add_flag("--json", o.json, "print the result as JSON");
}

std::vector<Vec2> read_points(const std::string& file, const char* key) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw InputError(file, 0, "cannot open file");
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line + 1, fmt::format("YAML syntax error: {}", e.msg));
  }
  const YAML::Node pts = root.IsMap() ? root[key] : YAML::Node();
  if (!pts || !pts.IsSequence()) throw InputError(file, 0, fmt::format("missing list '{}'", key));
  for (const auto& kv : root) {
    if (kv.first.as<std::string>() != key) {
      throw InputError(file, kv.first.Mark().line + 1, fmt::format("unknown key '{}'", kv.first.as<std::string>()));
    }
  }
  std::vector<Vec2> out;
  for (const auto& p : pts) {
    if (!p.IsSequence() || p.size() != 2) throw InputError(file, p.Mark().line + 1, fmt::format("'{}': each point is [x, y]", key));
    try {
      out.emplace_back(p[0].as<double>(), p[1].as<double>());
    } catch (const YAML::Exception&) {
      throw InputError(file, p.Mark().line + 1, fmt::format("'{}': coordinates must be numbers", key));
    }
    // A survey area is at most thousands of kilometres across; beyond that the
    // numbers are a mistake (and the arc-length quadrature loses all precision).
    if (!std::isfinite(out.back().x()) || !std::isfinite(out.back().y()) || out.back().cwiseAbs().maxCoeff() > 1e7) {
      throw InputError(file, p.Mark().line + 1, fmt::format("'{}': coordinates must be finite and within 1e7 m", key));
    }
  }
  return out;
}

guidance::Path make_path(const PathOptions& p) {
  if (!(p.line >= 0) || !(p.circle >= 0) || !std::isfinite(p.line) || !std::isfinite(p.circle)) {
    throw InputError("", 0, "--line and --circle need a positive, finite length");
  }
  try {
    if (!p.path_file.empty()) {
      const auto pts = read_points(p.path_file, "waypoints");
      if (pts.size() < 2) throw InputError(p.path_file, 0, "'waypoints' needs at least two points");
      return guidance::Path::through(pts);
    }
    if (p.line > 0) return guidance::Path::through({Vec2(0, 0), Vec2(p.line / 2, 0), Vec2(p.line, 0)});
    if (p.circle > 0) {
      std::vector<Vec2> pts;
      for (int i = 0; i <= 5 * 36; ++i) {
        const double a = i * M_PI / 18;
        pts.emplace_back(p.circle * std::cos(a), p.circle * std::sin(a));
      }
      return guidance::Path::through(pts);
    }
    guidance::LawnmowerSpec spec;
    spec.polygon = read_points(p.lawnmower_file, "polygon");
    spec.spacing = p.spacing;
    spec.heading = p.heading_deg * M_PI / 180;
    spec.first_turn = p.first_turn == "left" ? guidance::Side::Left : guidance::Side::Right;
    return guidance::plan_lawnmower(spec).path;
  } catch (const guidance::PlanningError& e) {
    throw InputError(p.path_file.empty() ? p.lawnmower_file : p.path_file, 0, e.what());
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // e.g. a spline over absurd coordinates
    throw InputError(p.path_file.empty() ? p.lawnmower_file : p.path_file, 0,
                     fmt::format("cannot build a path from these points: {}", e.what()));
  }
  throw InputError("", 0, "--line and --circle need a positive length");
}

vehicle::State start_state(const std::string& text, const guidance::Path& path, double speed) {
  vehicle::State x;
  if (text.empty()) {
    const Vec2 p = path.position(0);
    x.x = p.x();
    x.y = p.y();
    x.psi = path.heading(0);
    x.u = speed;
    return x;
  }
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size() || !std::isfinite(v.back())) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("", 0, fmt::format("--start: '{}' is not a number", item));
    }
  }
  if (v.size() != 6) throw InputError("", 0, "--start: expected six numbers x,y,psi,u,v,r");
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

std::string csv_of(const std::vector<std::vector<vehicle::State>>& tracks, double h) {
  std::string out = "t,vehicle,x,y,psi,u,v,r\n";
  for (std::size_t k = 0; !tracks.empty() && k < tracks[0].size(); ++k) {
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      const auto& x = tracks[i][k];
      out += fmt::format("{:.1f},{},{:.4f},{:.4f},{:.5f},{:.4f},{:.4f},{:.5f}\n", double(k) * h, i, x.x, x.y, x.psi, x.u, x.v, x.r);
    }
  }
  return out;
}

// "max / RMS" or, when the window held no sample, say so instead of 0.
std::string stat_text(const sim::ErrorStats& e, double scale, const char* fmt_spec) {
  if (e.n == 0) return "no samples";
  return fmt::format(fmt::runtime(std::string(fmt_spec) + " / " + fmt_spec), e.max_abs * scale, e.rms() * scale);
}

nlohmann::ordered_json stats_json(const sim::ErrorStats& e) {
  return {{"max_abs", e.max_abs}, {"rms", e.rms()}, {"samples", e.n}};
}

// What both commands read before they run: vehicle, gains, path, integrator.
struct Loaded {
  vehicle::Params params;
  control::Gains gains;
  guidance::Path path;
  vehicle::Integrator integrator;
  Loaded(const PathOptions& po, const RunOptions& o)
      : params(vehicle::load_params(o.vehicle)),
        gains(control::load_gains(o.gains)),
        path(make_path(po)),
        integrator(params) {}
};

void follow_command(const PathOptions& po, const RunOptions& o) {
  const Loaded l(po, o);
  const auto& [params, gains, path, integrator] = l;
  sim::FollowOptions fo;
  fo.duration = o.duration;
  fo.transient = o.transient;
  fo.seed = o.seed;
  fo.noise = fo.noise.scaled(o.noise_scale);
  fo.record = !o.csv.empty();
  const sim::FollowResult r = sim::run_follow(integrator, gains, path, start_state(o.start, path, gains.nominal_speed), fo);
  Report rep(o.json);
  rep.line(fmt::format("vehicle: {}{}; gains: {}{}", params.name, params.stand_in ? " (STAND-IN coefficients)" : "",
                       o.gains, gains.certified ? " (certified)" : " (not certified)"));
  rep.line(fmt::format("path: {:.1f} m; simulated {:.0f} s, statistics after {:.0f} s; seed {}", path.length(),
                       r.simulated_seconds, o.transient, o.seed));
  rep.line(fmt::format("steady state (max |.| / RMS): y1 {} m, psi {} deg, du {} m/s, s1 {} m",
                       stat_text(r.y1, 1, "{:.3f}"), stat_text(r.psi, 180 / M_PI, "{:.3f}"),
                       stat_text(r.du, 1, "{:.4f}"), stat_text(r.s1, 1, "{:.3f}")));
  rep.line(fmt::format("periods in saturation: {:.2f} %{}", 100 * r.saturation_share(),
                       r.reached_end ? "; the target reached the end of the path" : ""));
  rep.line(fmt::format("speed: {:.0f} simulated s per wall s", r.simulated_seconds / std::max(r.wall_seconds, 1e-9)));
  auto& d = rep.data();
  d["vehicle"] = {{"file", o.vehicle}, {"name", params.name}, {"stand_in", params.stand_in}};
  d["gains"] = {{"file", o.gains}, {"certified", gains.certified}};
  d["path_length"] = path.length();
  d["seed"] = o.seed;
  d["duration"] = r.simulated_seconds;
  d["transient"] = o.transient;
  d["y1"] = stats_json(r.y1);
  d["psi"] = stats_json(r.psi);
  d["du"] = stats_json(r.du);
  d["s1"] = stats_json(r.s1);
  d["saturation_share"] = r.saturation_share();
  d["reached_end"] = r.reached_end;
  d["simulated_per_wall_second"] = r.simulated_seconds / std::max(r.wall_seconds, 1e-9);
  if (!o.csv.empty()) {
    std::vector<std::vector<vehicle::State>> tracks(1);
    for (const auto& s : r.samples) tracks[0].push_back(s.x);
    des::write_file_atomically(o.csv, csv_of(tracks, gains.h));
    d["csv"] = o.csv;
  }
  rep.print();
}

struct FormationCli {
  int followers = 2;
  std::string side = "left";
  double gather_from = 0;
};

void formation_command(const PathOptions& po, const RunOptions& o, const FormationCli& fc) {
  const Loaded l(po, o);
  const auto& [params, gains, path, integrator] = l;
  sim::FormationOptions fo;
  fo.followers = fc.followers;
  fo.right = fc.side == "right";
  fo.duration = o.duration;
  fo.transient = o.transient;
  fo.seed = o.seed;
  fo.leader_noise = fo.leader_noise.scaled(o.noise_scale);
  fo.distance_noise *= o.noise_scale;
  fo.bearing_noise *= o.noise_scale;
  fo.record = !o.csv.empty();
  vehicle::State leader = start_state(o.start, path, gains.nominal_speed);
  if (fc.gather_from > 0) {
    // Followers start this far behind the leader, one slot-width apart, on the slot side.
    const double c = std::cos(leader.psi), s = std::sin(leader.psi), side = fo.right ? -1.0 : 1.0;
    for (int i = 1; i <= fc.followers; ++i) {
      vehicle::State f = leader;
      const double back = fc.gather_from * i, out = side * 10.0 * i;
      f.x = leader.x - back * c - out * s;
      f.y = leader.y - back * s + out * c;
      fo.starts.push_back(f);
    }
  }
  const sim::FormationResult r = sim::run_formation(integrator, gains, path, leader, fo);
  Report rep(o.json);
  rep.line(fmt::format("formation: leader + {} follower(s), chain, {} slots (s* 11.66 m, theta* {} rad); seed {}",
                       fc.followers, fc.side, fo.right ? "+1.03" : "-1.03", o.seed));
  rep.line(fmt::format("leader steady state: max |y1| {:.3f} m, |psi| {:.3f} deg, |du| {:.4f} m/s", r.leader.y1.max_abs,
                       r.leader.psi.max_abs * 180 / M_PI, r.leader.du.max_abs));
  nlohmann::ordered_json fj = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < r.followers.size(); ++i) {
    const auto& f = r.followers[i];
    rep.line(fmt::format("AUV{}: handover {}; s - s*: max {:.3f} RMS {:.3f} m; theta - theta*: max {:.4f} RMS {:.4f} rad; "
                         "min distance to its leader {:.2f} m{}",
                         i + 1, f.handover_time < 0 ? "never" : fmt::format("at {:.1f} s", f.handover_time), f.ds.max_abs,
                         f.ds.rms(), f.dtheta.max_abs, f.dtheta.rms(), f.min_distance,
                         f.crossed_track ? "; CROSSED its leader's track while gathering" : ""));
    fj.push_back({{"vehicle", i + 1}, {"handover_time", f.handover_time}, {"ds", stats_json(f.ds)},
                  {"dtheta", stats_json(f.dtheta)}, {"min_distance", f.min_distance}, {"crossed_track", f.crossed_track}});
  }
  rep.line(fmt::format("minimum separation {:.2f} m; periods in saturation {:.2f} %; {:.0f} simulated s per wall s",
                       r.min_separation, 100 * r.saturation_share(), r.simulated_seconds / std::max(r.wall_seconds, 1e-9)));
  auto& d = rep.data();
  d["followers"] = fj;
  d["leader"] = {{"y1", stats_json(r.leader.y1)}, {"psi", stats_json(r.leader.psi)}, {"du", stats_json(r.leader.du)}};
  d["min_separation"] = r.min_separation;
  d["saturation_share"] = r.saturation_share();
  d["seed"] = o.seed;
  d["simulated_per_wall_second"] = r.simulated_seconds / std::max(r.wall_seconds, 1e-9);
  if (!o.csv.empty()) {
    des::write_file_atomically(o.csv, csv_of(r.tracks, gains.h));
    d["csv"] = o.csv;
  }
  rep.print();
}

}  // namespace

void add_motion_commands(CLI::App& app) {
  {
    static PathOptions po;
    static RunOptions ro;
    auto* c = app.add_subcommand("follow", "one vehicle on a path under the path-following law (eq. 4)");
    add_path_options(c, po);
    add_run_options(c, ro);
    c->callback([] { follow_command(po, ro); });
  }
  {
    static PathOptions po;
    static RunOptions ro;
    static FormationCli fc;
    auto* c = app.add_subcommand("formation", "a leader and a chain of followers keeping distance and bearing (eq. 5)");
    add_path_options(c, po);
    add_run_options(c, ro);
    c->add_option("--followers", fc.followers, "number of followers in the chain")->check(CLI::Range(1, 50));
    c->add_option("--side", fc.side, "left or right slots")->check(CLI::IsMember({"left", "right"}));
    c->add_option("--gather-from", fc.gather_from,
                  "follower i starts i times this far (m) behind the leader and i x 10 m out, and gathers first")
        ->check(CLI::NonNegativeNumber);
    c->callback([] { formation_command(po, ro, fc); });
  }
}

}  // namespace shoal::cli
