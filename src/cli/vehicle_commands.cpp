// `shoal vehicle ...`: the 3-DOF model on the command line, so anyone can
// check the dynamics by hand (JSON with every number at full precision).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/output.h"
#include "common/input_error.h"
#include "vehicle/integrator.h"
#include "vehicle/params_io.h"

namespace shoal::cli {

namespace vh = shoal::vehicle;
using nlohmann::ordered_json;

namespace {

struct StepOptions {
  std::string vehicle, state, current, current_file;
  double force = 0, torque = 0, duration = 0;
  double substep = vh::Integrator::kDefaultMaxSubstep;
};

// Comma-separated finite numbers, exactly n of them; the option is named in
// the error because the user typed it on the command line, not in a file.
std::vector<double> numbers(const std::string& text, std::size_t n, const char* option, const char* layout) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    std::string_view s(text.data() + start, end - start);
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v)) {
      throw InputError("", 0, fmt::format("{}: '{}' is not {} comma-separated numbers ({})", option, text, n, layout));
    }
    out.push_back(v);
    start = end + 1;
  }
  if (out.size() != n) {
    throw InputError("", 0,
                     fmt::format("{}: '{}' has {} numbers, expected {} ({})", option, text, out.size(), n, layout));
  }
  return out;
}

void finite(double v, const char* option) {
  if (!std::isfinite(v)) throw InputError("", 0, fmt::format("{}: must be a finite number", option));
}

ordered_json state_json(const vh::State& s) {
  return {{"x", s.x}, {"y", s.y}, {"psi", s.psi}, {"u", s.u}, {"v", s.v}, {"r", s.r}};
}

void step_command(const StepOptions& o) {
  finite(o.force, "--force");
  finite(o.torque, "--torque");
  finite(o.duration, "--duration");
  if (o.duration < 0) throw InputError("", 0, "--duration: must be >= 0 (seconds)");
  if (!(o.substep > 0) || !std::isfinite(o.substep)) throw InputError("", 0, "--substep: must be > 0 (seconds)");
  if (!o.current.empty() && !o.current_file.empty()) {
    throw InputError("", 0, "--current and --current-file: give one of them");
  }
  const vh::Params p = vh::load_params(o.vehicle);
  vh::State s0;
  if (!o.state.empty()) {
    const auto v = numbers(o.state, 6, "--state", "x,y,psi,u,v,r in m, m, rad, m/s, m/s, rad/s");
    s0 = {v[0], v[1], v[2], v[3], v[4], v[5]};
  }
  vh::Current current;
  ordered_json current_json = {{"kind", "none"}};
  if (!o.current.empty()) {
    const auto v = numbers(o.current, 2, "--current", "vx,vy in m/s, earth frame");
    current = vh::Current::uniform(v[0], v[1]);
    current_json = {{"kind", "uniform"}, {"vx", v[0]}, {"vy", v[1]}};
  } else if (!o.current_file.empty()) {
    current = vh::load_current(o.current_file);
    current_json = {{"kind", vh::kind_name(current.kind())}, {"file", o.current_file}};
  }

  const vh::Input in{o.force, o.torque};
  const vh::Integrator integ(p, current, o.substep);
  const vh::State s1 = integ.advance(s0, in, o.duration);
  const int n = integ.substeps(o.duration);

  Report rep(true);
  auto& d = rep.data();
  d["vehicle"] = {{"name", p.name}, {"file", p.source}, {"stand_in", p.stand_in}};
  d["input"] = {{"force", o.force}, {"torque", o.torque}, {"duration", o.duration}};
  d["current"] = current_json;
  d["integrator"] = {{"method", "rk4"}, {"substeps", n}, {"substep", n ? o.duration / n : 0.0}};
  d["initial"] = state_json(s0);
  d["final"] = state_json(s1);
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
    c->add_option("--vehicle", o.vehicle, "vehicle file (models/vehicles/*.yaml)")->required()->check(CLI::ExistingFile);
    c->add_option("--force,-F", o.force, "surge force F, N")->required();
    c->add_option("--torque,-G", o.torque, "yaw torque G, N m")->required();
    c->add_option("--duration,-T", o.duration, "integration time, s")->required();
    c->add_option("--state", o.state, "initial state x,y,psi,u,v,r (default: at rest at the origin)");
    c->add_option("--current", o.current, "uniform current vx,vy (m/s, earth frame)");
    c->add_option("--current-file", o.current_file, "current description (YAML; see docs/vehicle.md)")
        ->check(CLI::ExistingFile);
    c->add_option("--substep", o.substep, "largest RK4 sub-step, s (default 0.02)");
    c->add_flag("--json", json, "print the result as JSON (always on)");
    c->callback([] { step_command(o); });
  }
}

}  // namespace shoal::cli
