// `shoal vehicle ...`: the 3-DOF model on the command line, so anyone can
// check the dynamics by hand (JSON with every number at full precision).
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "cli/output.h"
#include "common/input_error.h"
#include "vehicle/integrator.h"
#include "vehicle/params_io.h"

namespace shoal::cli {

namespace vh = shoal::vehicle;
using nlohmann::ordered_json;

namespace {

// The admissible ranges (README, "Vehicles, paths and controllers"; docs/vehicle.md).
const Range kForceRange = Range::closed(-10000, 10000);         // N: 30 times the paper's F_s = 320 N
const Range kTorqueRange = Range::closed(-10000, 10000);        // N m: 60 times G_s = 160 N m
const Range kDurationRange = Range::closed(0, kMaxDuration);    // s
// s: 0.2 s is the control period, over which RK4 is still stable at the top
// speed (docs/vehicle.md); below 1 ms a day of simulated time would be more
// than 8.64e7 steps.
const Range kSubstepRange = Range::closed(0.001, 0.2);
const Range kCurrentRange = Range::closed(-5, 5);               // m/s per component: the strongest tidal streams

struct StepOptions {
  std::string vehicle, state, current, current_file, force, torque, duration;
  std::string substep = fmt::format("{:g}", vh::Integrator::kDefaultMaxSubstep);
  CLI::Option *state_opt = nullptr, *current_opt = nullptr, *current_file_opt = nullptr;
};

bool given(const CLI::Option* opt) { return opt != nullptr && opt->count() > 0; }

// SI units (rad, rad/s) as the model uses them, and the command line's degrees.
ordered_json state_json(const vh::State& s) {
  return {{"x", s.x},
          {"y", s.y},
          {"psi", s.psi},
          {"u", s.u},
          {"v", s.v},
          {"r", s.r},
          {"psi_deg", s.psi * 180 / M_PI},
          {"r_deg_s", s.r * 180 / M_PI}};
}

void step_command(const StepOptions& o) {
  const double force = parse_number("--force", o.force, kForceRange, "N");
  const double torque = parse_number("--torque", o.torque, kTorqueRange, "N m");
  const double duration = parse_number("--duration", o.duration, kDurationRange, "s");
  const double substep = parse_number("--substep", o.substep, kSubstepRange, "s");
  if (given(o.current_opt) && given(o.current_file_opt)) {
    throw InputError("", 0, "--current and --current-file: give one of them");
  }
  const scenario::Resolved vehicle_file = resolve_input("--vehicle", o.vehicle);
  const vh::Params p = vh::parse_params(vehicle_file.text, vehicle_file.location);
  vh::State s0;
  if (given(o.state_opt)) {
    s0 = parse_state("--state", o.state, p.max_speed);
  }
  vh::Current current;
  ordered_json current_json = {{"kind", "none"}};
  if (given(o.current_opt)) {
    const auto v = parse_list("--current", o.current, {{"vx", kCurrentRange, "m/s"}, {"vy", kCurrentRange, "m/s"}});
    current = vh::Current::uniform(v[0], v[1]);
    current_json = {{"kind", "uniform"}, {"vx", v[0]}, {"vy", v[1]}};
  } else if (given(o.current_file_opt)) {
    const std::string file = resolve_input_path("--current-file", o.current_file);
    current = vh::load_current(file);
    current_json = {{"kind", vh::kind_name(current.kind())}, {"file", file}};
  }

  // Equal RK4 sub-steps of at most --substep: with the ranges above at most
  // 86400 / 0.001 = 8.64e7 of them, so none is ever longer than --substep.
  const vh::Input in{force, torque};
  const vh::Integrator integ(p, current, substep);
  const int n = integ.substeps(duration);
  if (n < 0 || (n > 0 && duration / n > substep * (1 + 1e-9))) {
    throw std::logic_error(fmt::format("{} s in {} sub-steps exceeds the sub-step {} s", duration, n, substep));
  }
  const vh::State s1 = integ.advance(s0, in, duration);

  Report rep(true);
  auto& d = rep.data();
  d["vehicle"] = {{"name", p.name}, {"file", vehicle_file.location}, {"stand_in", p.stand_in}};
  d["input"] = {{"force", force}, {"torque", torque}, {"duration", duration}};
  d["current"] = current_json;
  d["integrator"] = {{"method", "rk4"},
                     {"substeps", n},
                     {"substep", n ? ordered_json(duration / n) : ordered_json()},
                     {"max_substep", substep}};
  d["units"] = {{"x", "m"},   {"y", "m"},     {"psi", "rad"},         {"u", "m/s"},
                {"v", "m/s"}, {"r", "rad/s"}, {"psi_deg", "deg"}, {"r_deg_s", "deg/s"}};
  d["initial"] = state_json(s0);
  d["final"] = state_json(s1);
  d["above_max_speed"] = std::abs(s1.u) > p.max_speed;
  rep.print();
}

}  // namespace

void add_vehicle_commands(CLI::App& app) {
  auto* veh = app.add_subcommand("vehicle", "the 3-DOF vehicle model (surge, sway, yaw)");
  veh->require_subcommand(1);
  {
    // Options live as long as the app: callbacks run inside app.parse().
    static StepOptions o;
    static bool json = true;  // accepted for uniformity; the output is always JSON
    auto* c = veh->add_subcommand("step", "integrate eqs. (1)-(2) with F and G held constant; print the final state");
    auto range = [](const Range& r, std::string_view unit) { return admissible(r, unit); };
    c->add_option("--vehicle", o.vehicle,
                  "vehicle file (models/vehicles/*.yaml), found in the working folder, then the project's data (and "
                  "the built-in copies)")
        ->type_name("FILE")
        ->required();
    c->add_option("--force,-F", o.force, "surge force F, in " + range(kForceRange, "N"))->type_name("N")->required();
    c->add_option("--torque,-G", o.torque, "yaw torque G, in " + range(kTorqueRange, "N m"))->type_name("NM")->required();
    c->add_option("--duration,-T", o.duration,
                  "integration time, in " + range(kDurationRange, "s") + ", in equal RK4 sub-steps of at most --substep")
        ->type_name("S")
        ->required();
    o.state_opt = c->add_option("--state", o.state, state_help("at rest at the origin, heading 0"))
                      ->type_name("LIST");
    o.current_opt = c->add_option("--current", o.current,
                                  "uniform current vx,vy, earth frame, each in " + range(kCurrentRange, "m/s") +
                                      " (default: still water)")
                        ->type_name("LIST");
    o.current_file_opt = c->add_option("--current-file", o.current_file,
                                       "current description (YAML; see docs/vehicle.md), found in the working folder, "
                                       "then the project's data")
                             ->type_name("FILE");
    c->add_option("--substep", o.substep, "largest RK4 sub-step, in " + range(kSubstepRange, "s"))
        ->type_name("S")
        ->capture_default_str();
    c->add_flag("--json", json, "print the result as JSON (always on); psi and r in rad and rad/s, also in deg and deg/s");
    c->footer("Exit codes: 0 the final state printed; 2 bad input (nothing printed); 1 internal error.");
    c->callback([] { step_command(o); });
  }
}

}  // namespace shoal::cli
