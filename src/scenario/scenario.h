#pragma once
// A mission scenario as plain data: the survey area and its lanes, obstacles,
// current, the fleet and its leader-follower topology, the formation slot,
// gains, sensor and link models, the supervisors' model files, timing and the
// seed. Read and validated once at the boundary (scenario_io.h); everything
// downstream may assume the invariants documented here. docs/scenario.md has
// the file schema.
//
// Units: SI throughout (m, s, m/s, rad). Angles are radians here even where
// the file says degrees (keys ending in _deg).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "control/gains.h"
#include "des/automaton.h"
#include "guidance/detour.h"
#include "guidance/geometry.h"
#include "guidance/path.h"
#include "vehicle/current.h"
#include "vehicle/vehicle.h"

namespace shoal::scenario {

// The survey area and how the lawn-mower pattern covers it (see
// guidance/lawnmower.h, LawnmowerSpec).
struct Area {
  std::vector<guidance::Vec2> polygon;  // m, convex, either orientation, as written
  double lane_heading = 0;              // rad, direction of the first lane
  guidance::Side first_turn = guidance::Side::Left;  // the pattern advances to this side of the first lane
  double lane_spacing = 40;             // m, > 0: the formation's total swath
};

// The ocean current as written (the description, so that it can be echoed
// exactly); make_current() builds the field the simulator samples.
struct CurrentSpec {
  vehicle::Current::Kind kind = vehicle::Current::Kind::None;
  double vx = 0, vy = 0;                // m/s, earth frame (uniform, linear: value at the origin)
  double x0 = 0, y0 = 0;                // m, origin (linear)
  double dvx_dx = 0, dvx_dy = 0, dvy_dx = 0, dvy_dy = 0;  // 1/s, gradient (linear)
  vehicle::CurrentGrid grid;            // grid: origin, spacing (m), nx, ny, vx, vy (m/s)
};
vehicle::Current make_current(const CurrentSpec& c);

// The formation slot of every follower relative to its own leader (paper
// Sec. IV): distance s* and bearing |theta*|; the left formation uses
// theta* = -bearing (rear left), the right one +bearing (rear right).
struct Slot {
  double distance = 11.66;  // m, s* > 0
  double bearing = 1.03;    // rad, |theta*| in (0, pi/2)
};

enum class Role { Leader, Follower };

struct VehicleSpec {
  std::string name;          // unique in the fleet; letters, digits, '_' and '-'
  std::string vehicle_file;  // as written in the scenario
  vehicle::Params params;    // read from vehicle_file (physical: check_physical passed)
  vehicle::State start;      // x, y (m), psi (rad), u (m/s); v = r = 0. May lie outside the area.
  Role role = Role::Follower;
  std::string leader;        // followers: the vehicle whose slot it keeps; leader: empty
  int leader_index = -1;     // index of `leader` in Scenario::fleet; -1 for the leader (derived)
};

// Forward-looking range sensor (sim/range_sensor.h) and the decision layer's
// obstacle test.
struct RangeSensor {
  double range = 60;             // m, > 0
  double half_fov = 1.0471975511965976;  // rad, (0, pi]: 60 degrees each side of the bow
  double range_noise = 0.5;      // m, >= 0, bound of the uniform additive range error
  double detection_margin = 5;   // m, >= 0: OD when a detected obstacle comes within this of the path ahead
};

struct Sensors {
  RangeSensor sonar;
  double navigation_noise_scale = 1;  // >= 0, multiplies every measurement-error bound of docs/control.md
  double swath_width = 20;            // m, > 0, width one vehicle's survey sensor covers (coverage metric)
};

// The acoustic link (mission/link.h).
struct Link {
  double range = 500;     // m, > 0
  double delay = 0.5;     // s, >= 0
  double loss_rate = 0;   // probability in [0, 1] that a message in range is lost
  double resend_period = 2;  // s, > 0 (optional key): unacknowledged commands and status are resent after this
};

// Fault injection: the vehicle neither sends nor receives during [from, to).
struct LinkOutage {
  std::string vehicle;    // a fleet member's name
  double from = 0, to = 0;  // s, 0 <= from < to
};

// A supervisor model file: its path as written and the automaton read from it.
struct ModelFile {
  std::string file;
  des::Automaton model;
};
struct Supervisors {
  ModelFile leader_plant, leader_spec, follower_plant, follower_spec;
  // The relay role of a follower that leads (docs/relay-supervisor.md):
  // plant follower_plant || relay_plant, specification relay_spec. Optional
  // keys; absent, the shipped models/des/relay_*.yaml (echoed).
  ModelFile relay_plant, relay_spec;
};

struct Scenario {
  std::string name;              // free text, non-empty
  std::string source;            // where it was read from (messages), not part of the data
  std::uint64_t seed = 1;        // every random draw of the run derives from it
  double duration = 3000;        // s, > 0: upper bound; the mission may end earlier (area covered)
  double control_period = 0.2;   // h, s, > 0; equals gains.h
  double integrator_substep = 0.02;  // s, in (0, h]: RK4 sub-step bound inside a period
  Area area;
  std::vector<guidance::Obstacle> obstacles;  // circles (radius > 0) and convex polygons, as written
  CurrentSpec current;
  Slot slot;
  // Exactly one Leader; every follower's leader chain ends at it (no cycles).
  // Order as written; fleet[i].leader_index < 0 only for the leader.
  std::vector<VehicleSpec> fleet;
  std::string gains_file;        // as written
  control::Gains gains;          // read from gains_file
  Sensors sensors;
  Link link;
  std::vector<LinkOutage> link_outages;  // may be empty
  Supervisors supervisors;
  double detour_clearance = 5;   // m, > 0: a detour keeps at least this far from the obstacle
  double wait_timeout = 120;     // s, > 0: time in W (waiting for a lost partner) before timeout
  double min_separation = 3;     // m, > 0: two vehicles closer than this break a safety bound (optional key)
  double min_coverage = 0.95;    // share in [0, 1] of the area outside obstacles the tracks must cover (optional key)
};

// The reader's limits (docs/scenario.md, "Limits"). Beyond them a value is a
// mistake, or the run would not fit a workstation's memory or a day.
inline constexpr double kMaxDuration = 86400;    // s: duration, delays, timeouts, outages
inline constexpr double kMaxControlPeriod = 10;  // s
inline constexpr double kMinSubstep = 1e-4;      // s: at most 10^5 RK4 sub-steps per 10 s period
inline constexpr double kMaxAreaExtent = 10000;  // m: each side of the area's bounding box; obstacle radius
inline constexpr int kMaxLanes = 500;            // lanes of the lawn-mower pattern
inline constexpr double kMaxDistance = 1000;     // m: slot distance, sonar range, swath, clearances, margins
inline constexpr double kMaxLinkRange = 100000;  // m
inline constexpr double kMaxNoiseScale = 100;    // navigation_noise_scale
inline constexpr double kMaxStartOffset = 10000; // m: a start's distance outside the area's bounding box
inline constexpr int kMaxFleet = 64;             // vehicles
inline constexpr double kMaxSamples = 1e7;       // periods x vehicles recorded (about 0.7 GB, a 1.1 GB trajectories.csv)

// Degrees <-> radians, the one conversion used by the reader and the writer.
inline double deg_to_rad(double deg) { return deg * (M_PI / 180.0); }
inline double rad_to_deg(double rad) { return rad * (180.0 / M_PI); }

}  // namespace shoal::scenario
