#pragma once
// Vehicle files (models/vehicles/*.yaml) and current descriptions, read at the
// boundary: every problem is one shoal::InputError naming the file, the line
// and the key. What comes out satisfies check_physical().
//
// Vehicle file: a mapping with exactly these keys, each once:
//   name (optional, default: the file's stem), stand_in (true|false),
//   m, Iz, X_udot, Y_vdot, N_rdot, X_uu, X_vv, Y_uv, Y_r, Y_vv, N_uv, N_vv, N_ur,
//   max_speed (m/s, the top surge speed; required, no default)
// (Y_vv and N_vv are the paper's Y_v|v| and N_v|v|). Numbers must be finite.
//
// Current description (a file of its own, or a node inside a scenario):
//   kind: none
//   kind: uniform,  velocity: [vx, vy]
//   kind: linear,   velocity: [vx, vy], origin: [x0, y0],
//                   gradient: [[dvx/dx, dvx/dy], [dvy/dx, dvy/dy]]
//   kind: grid,     origin: [x0, y0], spacing: [dx, dy],
//                   vx: [[...], ...], vy: [[...], ...]   (row j at y0 + j dy)
// All velocities earth frame {U}, m/s.
#include <optional>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include "vehicle/current.h"
#include "vehicle/vehicle.h"

namespace shoal::vehicle {

Params load_params(const std::string& path);
Params parse_params(std::string_view text, const std::string& file);  // file: for messages

// A physically impossible parameter set: the key to blame and why. Checked:
// m, Iz > 0; m_u, m_v, m_r > 0 (blaming the added-mass term); X_uu <= 0 and
// Y_vv <= 0 (drag that pushed the vehicle along would create energy);
// max_speed > 0.
// Stability signs (Y_uv, N_ur) are not refused: an unstable vehicle is a
// legitimate thing to simulate.
struct ParamProblem {
  std::string key, problem;
};
std::optional<ParamProblem> check_physical(const Params& p);

Current load_current(const std::string& path);
Current parse_current(const YAML::Node& node, const std::string& file);

}  // namespace shoal::vehicle
