#pragma once
// The hybrid mission: every AUV carries a DES supervisor that gates its mode
// switches while the sampled-data law of the active mode drives it (the whole
// of the paper, Sec. II-IV). One period of h, in this order:
//   1. world -> uncontrollable events (OD, FSD, BR, LL/LF) fired on each
//      AUV's supervisor; messages due from the acoustic link are received
//      and their shared events (MFL, MFR, ML, MR) fired on the receiver;
//   2. decision layer: each AUV picks among the controllable events phi(x)
//      enables (bypass side, formation commands, timeout) and fires them;
//      a leader's shared events go out over the link; a follower that
//      leads (AUV1) commands its own followers by its own situation, with
//      only messages their specification accepts (docs/mission.md);
//   3. mode -> controller -> command, held over the period;
//   4. integrate mu sub-steps, followers sample distance and bearing;
//   5. record.
// A controllable event phi(x) disables is never fired; every attempt the
// executive makes that a supervisor refuses is logged and counted as a
// violation (there should be none).
#include <cmath>
#include <cstdint>
#include <limits>
#include <functional>
#include <string>
#include <vector>

#include "control/gains.h"
#include "des/automaton.h"
#include "guidance/detour.h"
#include "guidance/lawnmower.h"
#include "mission/link.h"
#include "sim/follow.h"
#include "sim/range_sensor.h"
#include "vehicle/current.h"

namespace shoal::sim {

struct MissionVehicle {
  std::string name;
  vehicle::Params params;
  vehicle::State start;
  int leader = -1;  // index of its leader in the fleet; -1 for the group leader
};

struct MissionSetup {
  std::string name = "mission";
  std::uint64_t seed = 1;
  double duration = 3000;   // s, upper bound; the run ends when the last lane is done
  double substep = 0.02;    // s, integrator sub-step bound
  guidance::LawnmowerSpec survey;
  std::vector<guidance::Obstacle> obstacles;
  vehicle::Current current;
  std::vector<MissionVehicle> fleet;  // fleet[0]: the group leader
  control::Gains gains;
  double slot_distance = 11.66, slot_bearing = 1.03;  // |theta*|; left = -, right = +
  RangeSensorParams sensor;
  double detection_margin = 10;  // m: an obstacle this close to the path ahead triggers OD
  double detour_clearance = 5;   // m
  double noise_scale = 1;        // multiplies the navigation measurement errors
  mission::LinkParams link;
  struct Outage {
    int vehicle;
    double from, to;
  };
  std::vector<Outage> outages;   // a vehicle's link is down in [from, to)
  double wait_timeout = 120;     // s in W before timeout
  double min_separation = 3;     // m: two vehicles closer than this break a safety bound
  // Called now and then with the share of `duration` simulated (progress bar).
  std::function<void(double)> progress;
  des::Automaton leader_plant, leader_spec, follower_plant, follower_spec;
  des::Automaton relay_plant, relay_spec;  // a follower that leads: plant follower_plant || relay_plant
};

struct EventRecord {
  double t;
  int vehicle;
  std::string event, before, after;
  std::vector<std::string> enabled;  // controllable events phi enabled just before
  std::string note;                  // why (decision), or the refusal
};

struct VehicleSample {
  std::uint32_t period;
  std::uint16_t vehicle;
  des::StateId sup_state;
  vehicle::State x;
  vehicle::Input u;
};

struct ErrorWindow {
  ErrorStats ds, dtheta;
};

// The least value a distance took over the run, when and between whom, and
// when it first went below its bound (a: a vehicle; b: the other vehicle, or
// the obstacle's index for clearance). value is +inf when nothing was measured
// (one vehicle, no obstacle, no period run).
struct Closest {
  double value = std::numeric_limits<double>::infinity();
  double time = 0;
  int a = -1, b = -1;
  double first_breach = -1;  // s; -1: the bound held throughout
  bool measured() const { return std::isfinite(value); }
};

// How the mission ended. Only AreaCovered is its goal.
enum class Outcome { AreaCovered, NoFeasibleDetour, SupervisorAllowsNoWay, DurationReached };

struct MissionResult {
  std::vector<std::string> names;
  std::vector<EventRecord> events;
  std::vector<VehicleSample> samples;
  std::vector<std::vector<std::string>> mode_of_state;   // per vehicle: sup state -> plant state (mode)
  std::vector<std::vector<std::string>> sup_state_names;  // per vehicle
  double h = 0.2;
  double mission_time = 0;
  std::string outcome;             // "area covered", "no feasible detour ...", "duration reached"
  Outcome outcome_kind = Outcome::DurationReached;
  bool completed = false;
  ErrorWindow keep_left, keep_right, avoid;  // formation errors per keeping mode (OFA: distance only)
  // Least distance between two vehicles (bound: MissionSetup::min_separation)
  // and to an obstacle's boundary (bound: 0, negative inside); the doubles
  // are the same values, kept for the callers that need only them.
  Closest separation, clearance;
  double min_separation = std::numeric_limits<double>::infinity();
  double min_clearance = std::numeric_limits<double>::infinity();
  std::uint64_t periods = 0, saturated = 0;
  std::vector<int> mode_switches;  // per vehicle
  int violations = 0;
  double first_violation_time = -1;  // s, -1: none
  int first_violation_vehicle = -1;
  int commands_dropped = 0;          // commands a full outbox could not take (never sent)
  double first_drop_time = -1;
  int first_drop_vehicle = -1;
  bool leader_string_in_spec = false;
  std::vector<std::string> leader_string;
  std::vector<double> leader_string_times;  // s, one per event of leader_string
  int leader_string_leaves_at = -1;         // index of the first event outside L(H); -1: none
  // Liveness, next to the prefix check: where each vehicle's supervisor
  // ended, whether that state is marked, and the fewest events to one that is.
  struct FinalState {
    std::string state;
    bool marked = false;
    int events_to_marked = -1;  // -1: no marked state reachable
    bool surfaced = false;      // ended in S: out of the mission (a follower that timed out)
  };
  std::vector<FinalState> final_states;  // per vehicle
  std::vector<guidance::Vec2> planned_path;  // the lawn-mower, sampled every 2 m
  double simulated_seconds = 0, wall_seconds = 0;
  double saturation_share() const { return periods ? double(saturated) / double(periods) : 0; }
};

// Synthesizes and checks the supervisors (an input error with the
// counterexample if a check fails), plans the lawn-mower, runs.
MissionResult run_mission(const MissionSetup& setup);

}  // namespace shoal::sim
