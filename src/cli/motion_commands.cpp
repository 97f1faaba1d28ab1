// `shoal follow` and `shoal formation`: one vehicle, or a leader and a chain
// of followers, on a path under the sampled-data laws.
//
// Every number on the command line is checked against a stated range with its
// unit (cli/arguments.h); headings are in degrees, like the scenarios'. Files
// are found like a scenario's references: the working folder, then the
// project's data (and the built-in copies of the shipped models).
//
// Verdict (exit 3 when a rule is broken, the report still printed and the
// trajectory still written; stderr has a one-line reason):
//   follow     the target reaches the end of the path within the duration, and
//              after the transient |y1| stays at most --max-y1;
//   formation  the leader's target reaches the end of the path, every follower
//              hands over to formation keeping at some time, and no two
//              vehicles come closer than --min-separation.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "control/formation.h"
#include "control/gains.h"
#include "common/input_error.h"
#include "des/model_io.h"
#include "guidance/lawnmower.h"
#include "sim/follow.h"
#include "sim/formation.h"
#include "sim/mission_output.h"
#include "vehicle/params_io.h"

namespace shoal::cli {

namespace {

using guidance::Vec2;
using nlohmann::ordered_json;

// The admissible ranges of the options (README, "Vehicles, paths and controllers").
const Range kLineRange = Range::closed(1, kMaxPathLength);      // m
const Range kCircleRange = Range::closed(5, 2000);              // m: five laps at most 62.8 km
const Range kSpacingRange = Range::closed(1, 1000);             // m
const Range kDurationRange = Range::closed(1, kMaxDuration);    // s
const Range kTransientRange = Range::closed(0, kMaxDuration);   // s
const Range kNoiseScaleRange = Range::closed(0, 100);           // factor
const Range kMaxY1Range = Range::positive_up_to(1000);          // m
const Range kMinSeparationRange = Range::closed(0, 100);        // m
const Range kGatherFromRange = Range::closed(0, 1000);          // m
constexpr long long kMaxFollowers = 50;
constexpr double kDurationMargin = 60;  // s beyond the time the target needs for the path

struct PathOptions {
  std::string path_file, lawnmower_file, line, circle;
  std::string spacing = "20", heading_deg = "0";
  std::string first_turn = "left";
  // Given on the command line (an empty value given is refused, not ignored).
  CLI::Option *line_opt = nullptr, *circle_opt = nullptr, *path_opt = nullptr;
  bool given(const CLI::Option* opt) const { return opt != nullptr && opt->count() > 0; }
};

struct RunOptions {
  std::string vehicle = "models/vehicles/paper_auv.yaml";
  std::string gains = "models/gains/hand_tuned.yaml";
  std::string start, csv, duration;
  std::string transient = "100", noise_scale = "1", seed = "1";
  std::string max_y1 = "5", min_separation = "3";
  bool json = false;
  CLI::Option *start_opt = nullptr, *duration_opt = nullptr, *csv_opt = nullptr;
  static bool given(const CLI::Option* opt) { return opt != nullptr && opt->count() > 0; }
};

std::string help(const std::string& what, const Range& r, std::string_view unit) {
  return fmt::format("{}, in {}", what, admissible(r, unit));
}

void add_path_options(CLI::App* c, PathOptions& p) {
  auto* g = c->add_option_group("path", "the path to follow (exactly one)");
  p.path_opt = g->add_option("--path", p.path_file,
                "YAML file with waypoints: [[x, y], ...] in m (a cubic spline through them; at most 100 km long)")
      ->type_name("FILE");
  p.line_opt = g->add_option("--line", p.line, help("a straight lane of this length along +x from the origin", kLineRange, "m"))
      ->type_name("M");
  p.circle_opt = g->add_option("--circle", p.circle,
                help("five laps of a circle of this radius, counter-clockwise from (r, 0)", kCircleRange, "m"))
      ->type_name("M");
  g->add_option("--lawnmower", p.lawnmower_file,
                "YAML file with polygon: [[x, y], ...] in m (a convex survey area, at most 100 km across; the planned "
                "path at most 100 km long)")
      ->type_name("FILE");
  g->require_option(1);
  c->add_option("--spacing", p.spacing, help("lawn-mower lane spacing, the formation's total swath", kSpacingRange, "m"))
      ->type_name("M")
      ->capture_default_str();
  c->add_option("--heading", p.heading_deg,
                help("lawn-mower lane direction, counter-clockwise from +x", kHeadingRange, "deg"))
      ->type_name("DEG")
      ->capture_default_str();
  c->add_option("--first-turn", p.first_turn, "lawn-mower: left or right")
      ->check(CLI::IsMember({"left", "right"}))
      ->capture_default_str();
}

void add_run_options(CLI::App* c, RunOptions& o) {
  c->add_option("--vehicle", o.vehicle,
                "vehicle file, found in the working folder, then the project's data (and the built-in copies)")
      ->type_name("FILE")
      ->capture_default_str();
  c->add_option("--gains", o.gains, "gains file, found like --vehicle")->type_name("FILE")->capture_default_str();
  o.start_opt = c->add_option("--start", o.start, state_help("at the path start, on course, at the gains' nominal speed"))
      ->type_name("LIST");
  o.duration_opt = c->add_option("--duration", o.duration,
                fmt::format("{} (default: the time the target needs for the path at the gains' nominal speed + {:g} s, "
                            "at most {:g} s)",
                            help("simulated time", kDurationRange, "s"), kDurationMargin, kMaxDuration))
      ->type_name("S");
  c->add_option("--transient", o.transient, help("statistics start after this", kTransientRange, "s"))
      ->type_name("S")
      ->capture_default_str();
  c->add_option("--seed", o.seed, "seed of the measurement errors, in [0, 18446744073709551615]")
      ->type_name("N")
      ->capture_default_str();
  c->add_option("--noise-scale", o.noise_scale, help("multiplies every measurement-error bound", kNoiseScaleRange, ""))
      ->type_name("F")
      ->capture_default_str();
  o.csv_opt = c->add_option("--csv", o.csv, "write the trajectory here (one row per vehicle and period; psi in rad, r in rad/s)")
      ->type_name("FILE");
  c->add_flag("--json", o.json, "print the result as JSON");
}

std::vector<Vec2> read_points(const scenario::Resolved& file, const char* key) {
  const std::string& where = file.location;
  YAML::Node root;
  try {
    root = YAML::Load(file.text);
  } catch (const YAML::Exception& e) {
    throw InputError(where, e.mark.line + 1, fmt::format("YAML syntax error: {}", e.msg));
  }
  const YAML::Node pts = root.IsMap() ? root[key] : YAML::Node();
  if (!pts || !pts.IsSequence()) throw InputError(where, 0, fmt::format("missing list '{}'", key));
  for (const auto& kv : root) {
    const std::string name = kv.first.IsScalar() ? kv.first.as<std::string>() : std::string("(not a name)");
    if (name != key) throw InputError(where, kv.first.Mark().line + 1, fmt::format("unknown key '{}'", name));
  }
  std::vector<Vec2> out;
  for (const auto& p : pts) {
    if (!p.IsSequence() || p.size() != 2) {
      throw InputError(where, p.Mark().line + 1, fmt::format("'{}': each point is [x, y]", key));
    }
    try {
      out.emplace_back(p[0].as<double>(), p[1].as<double>());
    } catch (const YAML::Exception&) {
      throw InputError(where, p.Mark().line + 1, fmt::format("'{}': coordinates must be numbers", key));
    }
    // A survey area is at most thousands of kilometres across; beyond that the
    // numbers are a mistake (and the arc-length quadrature loses all precision).
    if (!std::isfinite(out.back().x()) || !std::isfinite(out.back().y()) ||
        out.back().cwiseAbs().maxCoeff() > kMaxCoordinate) {
      throw InputError(where, p.Mark().line + 1,
                       fmt::format("'{}': coordinates must be finite and in [-1e+07, 1e+07] m", key));
    }
  }
  return out;
}

void check_length(const std::string& where, double length, const char* what) {
  if (length > kMaxPathLength) {
    throw InputError(where, 0,
                     fmt::format("{} is {:.1f} km long; at most {:g} km", what, length / 1000, kMaxPathLength / 1000));
  }
}

guidance::Path make_path(const PathOptions& p) {
  const double spacing = parse_number("--spacing", p.spacing, kSpacingRange, "m");
  const double heading_deg = parse_number("--heading", p.heading_deg, kHeadingRange, "deg");
  if (p.given(p.line_opt)) {
    const double line = parse_number("--line", p.line, kLineRange, "m");
    return guidance::Path::through({Vec2(0, 0), Vec2(line / 2, 0), Vec2(line, 0)});
  }
  if (p.given(p.circle_opt)) {
    const double radius = parse_number("--circle", p.circle, kCircleRange, "m");
    std::vector<Vec2> pts;
    for (int i = 0; i <= 5 * 36; ++i) {
      const double a = i * M_PI / 18;
      pts.emplace_back(radius * std::cos(a), radius * std::sin(a));
    }
    return guidance::Path::through(pts);
  }
  const bool waypoints = p.given(p.path_opt);
  const scenario::Resolved file =
      waypoints ? resolve_input("--path", p.path_file) : resolve_input("--lawnmower", p.lawnmower_file);
  try {
    if (waypoints) {
      const auto pts = read_points(file, "waypoints");
      if (pts.size() < 2) throw InputError(file.location, 0, "'waypoints' needs at least two points");
      // The spline is at least as long as the polygon through its points.
      double chords = 0;
      for (std::size_t i = 1; i < pts.size(); ++i) chords += (pts[i] - pts[i - 1]).norm();
      check_length(file.location, chords, "the polygon through the waypoints");
      guidance::Path path = guidance::Path::through(pts);
      check_length(file.location, path.length(), "the spline through the waypoints");
      return path;
    }
    guidance::LawnmowerSpec spec;
    spec.polygon = read_points(file, "polygon");
    // Refused before planning: an area more than 100 km across, or one whose
    // lanes alone (its area / the spacing) are longer than 100 km.
    Vec2 lo = spec.polygon.empty() ? Vec2(0, 0) : spec.polygon[0], hi = lo;
    double twice_area = 0;
    for (std::size_t i = 0; i < spec.polygon.size(); ++i) {
      const Vec2& a = spec.polygon[i];
      const Vec2& b = spec.polygon[(i + 1) % spec.polygon.size()];
      lo = lo.cwiseMin(a);
      hi = hi.cwiseMax(a);
      twice_area += a.x() * b.y() - b.x() * a.y();
    }
    if ((hi - lo).maxCoeff() > kMaxPathLength) {
      throw InputError(file.location, 0,
                       fmt::format("'polygon': the area is {:.1f} km across; at most {:g} km", (hi - lo).maxCoeff() / 1000,
                                   kMaxPathLength / 1000));
    }
    check_length(file.location, std::abs(twice_area) / 2 / spacing,
                 fmt::format("at --spacing {:g} m, the lanes alone (area / spacing)", spacing).c_str());
    spec.spacing = spacing;
    spec.heading = heading_deg * M_PI / 180;
    spec.first_turn = p.first_turn == "left" ? guidance::Side::Left : guidance::Side::Right;
    guidance::Path path = guidance::plan_lawnmower(spec).path;
    check_length(file.location, path.length(), "the planned lawn-mower path");
    return path;
  } catch (const guidance::PlanningError& e) {
    throw InputError(file.location, 0, e.what());
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // e.g. a spline over absurd coordinates
    throw InputError(file.location, 0, fmt::format("cannot build a path from these points: {}", e.what()));
  }
}

// --start: x, y, psi (deg), u, v (m/s), r (deg/s); u within the vehicle's top speed.
vehicle::State start_state(const std::string* text, const guidance::Path& path, double speed,
                           const vehicle::Params& params) {
  vehicle::State x;
  if (text == nullptr) {
    const Vec2 p = path.position(0);
    x.x = p.x();
    x.y = p.y();
    x.psi = path.heading(0);
    x.u = speed;
    return x;
  }
  return parse_state("--start", *text, params.max_speed);
}

std::string csv_of(const std::vector<std::vector<vehicle::State>>& tracks, double h) {
  std::string out = "t,vehicle,x,y,psi,u,v,r\n";
  for (std::size_t k = 0; !tracks.empty() && k < tracks[0].size(); ++k) {
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      const auto& x = tracks[i][k];
      out += fmt::format("{:.1f},{},{:.4f},{:.4f},{:.5f},{:.4f},{:.4f},{:.5f}\n", double(k) * h, i, x.x, x.y, x.psi, x.u,
                         x.v, x.r);
    }
  }
  return out;
}

// "max / RMS", or n/a when the window held no sample.
std::string stat_text(const sim::ErrorStats& e, double scale, const char* fmt_spec) {
  if (e.n == 0) return "n/a";
  return fmt::format(fmt::runtime(std::string(fmt_spec) + " / " + fmt_spec), e.max_abs * scale, e.rms() * scale);
}

std::string max_text(const sim::ErrorStats& e, double scale, const char* fmt_spec) {
  if (e.n == 0) return "n/a";
  return fmt::format(fmt::runtime(fmt_spec), e.max_abs * scale);
}

ordered_json stats_json(const sim::ErrorStats& e) {
  if (e.n == 0) return {{"max_abs", nullptr}, {"rms", nullptr}, {"samples", 0}};
  return {{"max_abs", e.max_abs}, {"rms", e.rms()}, {"samples", e.n}};
}


ordered_json speed_json(double simulated, double wall) {
  return wall > 0 ? ordered_json(simulated / wall) : ordered_json();
}

std::string speed_text(double simulated, double wall) {
  return wall > 0 ? fmt::format("{:.0f} simulated s per wall s", simulated / wall) : "simulated s per wall s n/a";
}

std::string vehicle_name(int i) { return fmt::format("AUV{}", i); }

// One broken rule of the verdict: what, when, who, the figure, and why in words.
// One reason a run failed: the mission's type and JSON form (sim/mission_output.h).
using sim::Failure;

ordered_json failures_json(const std::vector<Failure>& failures) {
  ordered_json out = ordered_json::array();
  for (const Failure& f : failures) out.push_back(sim::failure_json(f));
  return out;
}

void finish(const char* command, const std::vector<Failure>& failures) {
  if (failures.empty()) return;
  fmt::print(stderr, "shoal: {} failed: {}{}\n", command, failures.front().reason,
             failures.size() > 1 ? fmt::format(" (and {} more failure(s), see the report)", failures.size() - 1) : "");
  throw CLI::RuntimeError(kExitFailed);
}

std::string verdict_line(const std::vector<Failure>& failures, const std::string& rules) {
  if (failures.empty()) return "verdict: passed (" + rules + ")";
  std::string s = fmt::format("verdict: FAILED ({} failure(s))", failures.size());
  for (const Failure& f : failures) s += "; " + f.reason;
  return s;
}

// What both commands read before they run: every option checked, then the
// vehicle, the gains, the path and the integrator.
struct Loaded {
  scenario::Resolved vehicle_file, gains_file;
  vehicle::Params params;
  control::Gains gains;
  guidance::Path path;
  vehicle::Integrator integrator;
  vehicle::State start;
  double duration = 0, transient = 0, noise_scale = 1;
  bool duration_given = false;
  std::uint64_t seed = 1;

  Loaded(const PathOptions& po, const RunOptions& o)
      : vehicle_file(resolve_input("--vehicle", o.vehicle)),
        gains_file(resolve_input("--gains", o.gains)),
        params(vehicle::parse_params(vehicle_file.text, vehicle_file.location)),
        gains(control::parse_gains(gains_file.text, gains_file.location)),
        path(make_path(po)),
        integrator(params) {
    transient = parse_number("--transient", o.transient, kTransientRange, "s");
    noise_scale = parse_number("--noise-scale", o.noise_scale, kNoiseScaleRange, "");
    seed = parse_seed("--seed", o.seed);
    start = start_state(RunOptions::given(o.start_opt) ? &o.start : nullptr, path, gains.nominal_speed, params);
    duration_given = RunOptions::given(o.duration_opt);
    if (duration_given) {
      duration = parse_number("--duration", o.duration, kDurationRange, "s");
    } else {
      // Long enough for the target to run the whole path at the nominal speed.
      duration = std::clamp(std::ceil(path.length() / gains.nominal_speed + kDurationMargin), kDurationRange.lo,
                            kDurationRange.hi);
    }
    if (RunOptions::given(o.csv_opt)) check_output_path("--csv", o.csv);
  }
};

std::string duration_text(const Loaded& l) {
  return l.duration_given ? std::string("--duration")
                          : fmt::format("the default duration (path / nominal speed {:g} m/s + {:g} s)",
                                        l.gains.nominal_speed, kDurationMargin);
}

// The target short of the end of the path: a failure of either command.
std::optional<Failure> end_failure(const Loaded& l, double final_target_s, double simulated) {
  const double short_by = l.path.length() - final_target_s;
  if (short_by <= 1e-9) return std::nullopt;
  return Failure{"end_not_reached", simulated, {vehicle_name(0)}, short_by,
                 fmt::format("the target did not reach the end of the path: {:.1f} m short after {:.0f} s ({})", short_by,
                             simulated, duration_text(l))};
}

void follow_command(const PathOptions& po, const RunOptions& o) {
  const Loaded l(po, o);
  const double max_y1 = parse_number("--max-y1", o.max_y1, kMaxY1Range, "m");
  sim::FollowOptions fo;
  fo.duration = l.duration;
  fo.transient = l.transient;
  fo.seed = l.seed;
  fo.noise = fo.noise.scaled(l.noise_scale);
  fo.record = !o.csv.empty();
  const sim::FollowResult r = sim::run_follow(l.integrator, l.gains, l.path, l.start, fo);

  std::vector<Failure> failures;
  if (auto f = end_failure(l, r.final_target_s, r.simulated_seconds)) failures.push_back(*f);
  if (r.y1.n > 0 && r.y1.max_abs > max_y1) {
    failures.push_back({"cross_track", r.y1_max_time, {vehicle_name(0)}, r.y1.max_abs,
                        fmt::format("|y1| reached {:.3f} m at t = {:.1f} s, above --max-y1 {:g} m", r.y1.max_abs,
                                    r.y1_max_time, max_y1)});
  }
  const bool reached = !end_failure(l, r.final_target_s, r.simulated_seconds);

  Report rep(o.json);
  rep.line(fmt::format("vehicle: {} from {}{}; gains: {}{}", l.params.name, l.vehicle_file.location,
                       l.params.stand_in ? " (STAND-IN coefficients)" : "", l.gains_file.location,
                       l.gains.certified ? " (certified)" : " (not certified)"));
  rep.line(fmt::format("path: {:.1f} m; simulated {:.0f} s{}, statistics after {:.0f} s; seed {}", l.path.length(),
                       r.simulated_seconds, l.duration_given ? "" : " (the default: the path at the nominal speed + 60 s)",
                       l.transient, l.seed));
  rep.line(fmt::format("steady state (max |.| / RMS): y1 {} m, psi {} deg, du {} m/s, s1 {} m{}", stat_text(r.y1, 1, "{:.3f}"),
                       stat_text(r.psi, 180 / M_PI, "{:.3f}"), stat_text(r.du, 1, "{:.4f}"), stat_text(r.s1, 1, "{:.3f}"),
                       r.y1.n == 0 ? " (no sample between the transient and the end of the path)" : ""));
  rep.line(fmt::format("periods in saturation: {:.2f} %; {}", 100 * r.saturation_share(),
                       reached ? std::string("the target reached the end of the path")
                               : fmt::format("the target did NOT reach the end of the path ({:.1f} m short)",
                                             l.path.length() - r.final_target_s)));
  rep.line(fmt::format("speed: {}", speed_text(r.simulated_seconds, r.wall_seconds)));
  rep.line(verdict_line(failures, fmt::format("the target reached the end, steady-state |y1| at most {:g} m", max_y1)));
  auto& d = rep.data();
  d["passed"] = failures.empty();
  d["failures"] = failures_json(failures);
  d["vehicle"] = {{"file", l.vehicle_file.location}, {"name", l.params.name}, {"stand_in", l.params.stand_in}};
  d["gains"] = {{"file", l.gains_file.location}, {"certified", l.gains.certified}};
  d["path_length"] = l.path.length();
  d["seed"] = l.seed;
  d["duration"] = r.simulated_seconds;
  d["duration_given"] = l.duration_given;
  d["transient"] = l.transient;
  d["max_y1"] = max_y1;
  d["y1"] = stats_json(r.y1);
  d["psi"] = stats_json(r.psi);
  d["du"] = stats_json(r.du);
  d["s1"] = stats_json(r.s1);
  d["saturation_share"] = r.periods ? ordered_json(r.saturation_share()) : ordered_json();
  d["reached_end"] = reached;
  d["target_short_of_end"] = std::max(0.0, l.path.length() - r.final_target_s);
  d["simulated_per_wall_second"] = speed_json(r.simulated_seconds, r.wall_seconds);
  if (!o.csv.empty()) {
    std::vector<std::vector<vehicle::State>> tracks(1);
    for (const auto& s : r.samples) tracks[0].push_back(s.x);
    des::write_file_atomically(o.csv, csv_of(tracks, l.gains.h));
    d["csv"] = o.csv;
  }
  rep.print();
  finish("follow", failures);
}

struct FormationCli {
  std::string followers = "2";
  std::string side = "left";
  std::string gather_from = "0";
};

void formation_command(const PathOptions& po, const RunOptions& o, const FormationCli& fc) {
  const Loaded l(po, o);
  const int followers = static_cast<int>(parse_integer("--followers", fc.followers, 1, kMaxFollowers));
  const double gather_from = parse_number("--gather-from", fc.gather_from, kGatherFromRange, "m");
  const double min_separation = parse_number("--min-separation", o.min_separation, kMinSeparationRange, "m");
  sim::FormationOptions fo;
  fo.followers = followers;
  fo.right = fc.side == "right";
  fo.duration = l.duration;
  fo.transient = l.transient;
  fo.seed = l.seed;
  fo.noise = fo.noise.scaled(l.noise_scale);
  fo.record = !o.csv.empty();
  const vehicle::State leader = l.start;
  if (gather_from > 0) {
    // Followers start this far behind the leader, one slot-width apart, on the slot side.
    const double c = std::cos(leader.psi), s = std::sin(leader.psi), side = fo.right ? -1.0 : 1.0;
    for (int i = 1; i <= followers; ++i) {
      vehicle::State f = leader;
      const double back = gather_from * i, out = side * 10.0 * i;
      f.x = leader.x - back * c - out * s;
      f.y = leader.y - back * s + out * c;
      fo.starts.push_back(f);
    }
  }
  const sim::FormationResult r = sim::run_formation(l.integrator, l.gains, l.path, leader, fo);
  const bool measured = r.min_separation_time >= 0;

  std::vector<Failure> failures;
  if (auto f = end_failure(l, r.leader.final_target_s, r.simulated_seconds)) failures.push_back(*f);
  for (std::size_t i = 0; i < r.followers.size(); ++i) {
    if (r.followers[i].handover_time < 0) {
      failures.push_back({"never_kept", std::nullopt, {vehicle_name(static_cast<int>(i) + 1)}, std::nullopt,
                          fmt::format("{} never handed over to formation keeping", vehicle_name(static_cast<int>(i) + 1))});
    }
  }
  if (measured && r.min_separation < min_separation) {
    const std::string a = vehicle_name(r.min_separation_a), b = vehicle_name(r.min_separation_b);
    failures.push_back({"separation", r.min_separation_time, {a, b}, r.min_separation,
                        fmt::format("{} and {} came {:.2f} m apart at t = {:.1f} s, below --min-separation {:g} m", a, b,
                                    r.min_separation, r.min_separation_time, min_separation)});
  }

  const control::Slot slot = fo.right ? control::Slot::right() : control::Slot::left();
  Report rep(o.json);
  rep.line(fmt::format("formation: leader + {} follower(s), chain, {} slots (s* {:g} m, theta* {:+g} rad); seed {}",
                       followers, fc.side, slot.distance, slot.bearing, l.seed));
  rep.line(fmt::format("path: {:.1f} m; simulated {:.0f} s{}, keeping statistics {:.0f} s after each handover",
                       l.path.length(), r.simulated_seconds,
                       l.duration_given ? "" : " (the default: the path at the nominal speed + 60 s)", l.transient));
  rep.line(fmt::format("leader steady state: max |y1| {} m, |psi| {} deg, |du| {} m/s", max_text(r.leader.y1, 1, "{:.3f}"),
                       max_text(r.leader.psi, 180 / M_PI, "{:.3f}"), max_text(r.leader.du, 1, "{:.4f}")));
  ordered_json fj = ordered_json::array();
  for (std::size_t i = 0; i < r.followers.size(); ++i) {
    const auto& f = r.followers[i];
    const bool kept = f.handover_time >= 0;
    std::string keeping;
    if (!kept) {
      keeping = "never kept the formation";
    } else if (f.ds.n == 0) {
      keeping = "s - s*, theta - theta*: n/a (no sample after the transient)";
    } else {
      keeping = fmt::format("s - s*: max {:.3f} RMS {:.3f} m; theta - theta*: max {:.4f} RMS {:.4f} rad", f.ds.max_abs,
                            f.ds.rms(), f.dtheta.max_abs, f.dtheta.rms());
    }
    rep.line(fmt::format("AUV{}: handover {}; {}; min distance to its leader {}{}", i + 1,
                         kept ? fmt::format("at {:.1f} s", f.handover_time) : "never", keeping,
                         measured ? fmt::format("{:.2f} m", f.min_distance) : "n/a",
                         f.crossed_track ? "; CROSSED its leader's track while gathering" : ""));
    fj.push_back({{"vehicle", i + 1},
                  {"kept", kept},
                  {"handover_time", kept ? ordered_json(f.handover_time) : ordered_json()},
                  {"ds", stats_json(f.ds)},
                  {"dtheta", stats_json(f.dtheta)},
                  {"min_distance", measured ? ordered_json(f.min_distance) : ordered_json()},
                  {"crossed_track", f.crossed_track},
                  {"regathers", f.regathers}});
  }
  rep.line(fmt::format("minimum separation {}; periods in saturation {}; {}",
                       measured ? fmt::format("{:.2f} m ({} and {} at t = {:.1f} s)", r.min_separation,
                                              vehicle_name(r.min_separation_a), vehicle_name(r.min_separation_b),
                                              r.min_separation_time)
                                : std::string("n/a"),
                       r.periods ? fmt::format("{:.2f} %", 100 * r.saturation_share()) : std::string("n/a"),
                       speed_text(r.simulated_seconds, r.wall_seconds)));
  rep.line(verdict_line(failures, fmt::format("the target reached the end, every follower kept the formation, "
                                              "separation at least {:g} m",
                                              min_separation)));
  auto& d = rep.data();
  d["passed"] = failures.empty();
  d["failures"] = failures_json(failures);
  d["followers"] = fj;
  d["leader"] = {{"y1", stats_json(r.leader.y1)}, {"psi", stats_json(r.leader.psi)}, {"du", stats_json(r.leader.du)}};
  d["path_length"] = l.path.length();
  d["duration"] = r.simulated_seconds;
  d["duration_given"] = l.duration_given;
  d["transient"] = l.transient;
  d["reached_end"] = !end_failure(l, r.leader.final_target_s, r.simulated_seconds);
  d["min_separation"] = measured ? ordered_json(r.min_separation) : ordered_json();
  d["min_separation_time"] = measured ? ordered_json(r.min_separation_time) : ordered_json();
  d["min_separation_vehicles"] =
      measured ? ordered_json({vehicle_name(r.min_separation_a), vehicle_name(r.min_separation_b)}) : ordered_json();
  d["min_separation_limit"] = min_separation;
  d["saturation_share"] = r.periods ? ordered_json(r.saturation_share()) : ordered_json();
  d["seed"] = l.seed;
  d["simulated_per_wall_second"] = speed_json(r.simulated_seconds, r.wall_seconds);
  if (!o.csv.empty()) {
    des::write_file_atomically(o.csv, csv_of(r.tracks, l.gains.h));
    d["csv"] = o.csv;
  }
  rep.print();
  finish("formation", failures);
}

const char* kFollowFooter =
    "Exit codes: 0 the target reached the end of the path and the steady-state |y1| stayed at most --max-y1; "
    "3 one of these failed (the report is printed, --csv written, stderr says why); 2 bad input (nothing run, "
    "nothing written); 1 internal error.";
const char* kFormationFooter =
    "Exit codes: 0 the leader's target reached the end of the path, every follower handed over to formation "
    "keeping and no two vehicles came closer than --min-separation; 3 one of these failed (the report is printed, "
    "--csv written, stderr says why); 2 bad input (nothing run, nothing written); 1 internal error.";

}  // namespace

void add_motion_commands(CLI::App& app) {
  {
    static PathOptions po;
    static RunOptions ro;
    auto* c = app.add_subcommand("follow", "one vehicle on a path under the path-following law (eq. 4)");
    add_path_options(c, po);
    add_run_options(c, ro);
    c->add_option("--max-y1", ro.max_y1,
                  help("the run fails when the steady-state cross-track error |y1| exceeds this", kMaxY1Range, "m"))
        ->type_name("M")
        ->capture_default_str();
    c->footer(kFollowFooter);
    c->callback([] { follow_command(po, ro); });
  }
  {
    static PathOptions po;
    static RunOptions ro;
    static FormationCli fc;
    auto* c = app.add_subcommand("formation", "a leader and a chain of followers keeping distance and bearing (eq. 5)");
    add_path_options(c, po);
    add_run_options(c, ro);
    c->add_option("--followers", fc.followers, fmt::format("number of followers in the chain, in [1, {}]", kMaxFollowers))
        ->type_name("N")
        ->capture_default_str();
    c->add_option("--side", fc.side, "left or right slots")->check(CLI::IsMember({"left", "right"}))->capture_default_str();
    c->add_option("--gather-from", fc.gather_from,
                  help("follower i starts i times this far behind the leader and i x 10 m out, and gathers first",
                       kGatherFromRange, "m") +
                      " (0: every follower starts in its slot)")
        ->type_name("M")
        ->capture_default_str();
    c->add_option("--min-separation", ro.min_separation,
                  help("the run fails when two vehicles come closer than this", kMinSeparationRange, "m"))
        ->type_name("M")
        ->capture_default_str();
    c->footer(kFormationFooter);
    c->callback([] { formation_command(po, ro, fc); });
  }
}

}  // namespace shoal::cli
