#pragma once
// The mission executive's parts (sim/mission.h has the step order). One
// class, its methods in one file per concern:
//   executive_setup.cpp   supervisors checked and bound, the fleet, the loop;
//   executive_world.cpp   world sensing: uncontrollable events, obstacles, detours, the group's poses;
//   executive_link.cpp    messages: commands and status, acknowledged and resent;
//   executive_decide.cpp  the decision layer: choices among what phi enables;
//   executive_laws.cpp    mode -> sampled-data law -> command.
// Internal to shoal_sim: nothing outside src/sim includes it.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "common/input_error.h"
#include "common/random.h"
#include "control/avoidance.h"
#include "control/formation.h"
#include "control/gathering.h"
#include "control/measurement.h"
#include "control/path_following.h"
#include "control/saturation.h"
#include "des/checks.h"
#include "des/synthesis.h"
#include "mission/message_shadow.h"
#include "mission/relay_role.h"
#include "mission/reliable.h"
#include "mission/supervisor.h"
#include "sim/string_in_language.h"
#include "sim/mission.h"
#include "vehicle/integrator.h"

namespace shoal::sim::detail {

using guidance::Vec2;

// Detours are planned this much wider than the configured clearance, so that
// the vehicle's tracking error (up to about 0.3 m on a lane, more in the turns
// of a detour) does not take it inside the clearance it was given. Measured
// over seeds 1-16 of the default scenario: a follower in OFA, pushed by the
// distance term, overshoots a detour's first turn by up to 2.4 m; with 1 m,
// seeds 7, 9, 10 ended 4.2-4.8 m from the rock (5 m configured).
constexpr double kTrackingAllowance = 3.0;  // m

enum class Mode { G, PFL, PFR, PC, OA, W, S, KLF, KRF, OFA, Unknown };

// The events the executive fires or reads, bound once at start-up to the
// ids of one role's supervisor (kNoEvent: the role does not use it), so the
// per-period loop compares ids, never strings.
struct BoundEvents {
  des::EventId OD = des::kNoEvent, FSD = des::kNoEvent, BR = des::kNoEvent, LOA = des::kNoEvent,
               ROA = des::kNoEvent, MFL = des::kNoEvent, MFR = des::kNoEvent, ML = des::kNoEvent, MR = des::kNoEvent,
               LL = des::kNoEvent, LF = des::kNoEvent, timeout = des::kNoEvent;
  // The messages of the link (mission::MessageShadow::MFL..MR) as events.
  std::array<des::EventId, 4> message{};
};

// A leader's link to one of its followers: what it last commanded and
// which messages the follower will accept (mission/message_shadow.h).
struct Downstream {
  int follower;
  mission::MessageShadow shadow;
  mission::CommandOutbox out;  // commands sent and not yet acknowledged: no new plan until they are
  // A follower that leads: the supervisor of its relay role for this link
  // (docs/relay-supervisor.md) decides its commands; the group leader has none.
  std::optional<mission::RelayRole> relay;
};

// A follower's status report (mission/reliable.h payload): what its leader
// and the group leader read its readiness from, instead of its true state.
enum StatusBit : int { kKeepingLeft = 1, kKeepingRight = 2, kReadyLeft = 4, kReadyRight = 8, kDone = 16 };

struct Auv {
  int index = 0;
  int leader = -1;
  mission::CommandInbox inbox;           // commands from its leader
  mission::StatusOutbox status;          // its status, to its leader [0] and the group leader [1]
  std::vector<mission::StatusView> heard;  // a leader: the latest status of every vehicle
  std::vector<int> followers;
  std::vector<Downstream> downstream;  // one per follower
  std::unique_ptr<mission::Supervisor> sup;
  vehicle::State x;
  vehicle::Input u;
  std::unique_ptr<vehicle::Integrator> integrator;
  // controllers
  std::unique_ptr<control::PathFollower> survey, detour_law;
  std::unique_ptr<control::FormationKeeper> keeper;
  std::unique_ptr<control::Gatherer> gatherer;
  std::unique_ptr<control::FormationAvoider> avoider;
  std::optional<guidance::Detour> detour;
  std::optional<guidance::Path> own_lane;  // a follower's straight lane for its detour
  int obstacle = -1;                       // the obstacle being bypassed
  std::vector<std::uint8_t> passed;        // obstacles already bypassed
  bool right_side = false;                 // a follower's commanded formation side
  int lane = 0;                            // lane of the lawn-mower (leader), or the border count (follower)
  bool in_contact = true;
  double wait_since = -1;
  bool after_fsd = false;
  bool done = false;
  const BoundEvents* ev = nullptr;         // its role's event ids
  const std::vector<Mode>* modes = nullptr;  // its role's supervisor state -> mode
  // The leader's bypass options planned at OD, left and right (empty: not feasible).
  std::array<std::optional<guidance::Detour>, 2> bypass_options;
  Mode mode() const { return (*modes)[sup->state()]; }
};

class Executive {
 public:
  explicit Executive(const MissionSetup& s) : s_(s), noise_(s.seed), sensor_noise_(s.seed ^ 0x5eed5eedULL),
                                               link_(s.link, s.seed ^ 0x11c4ULL, 1024) {}

  MissionResult run();

 private:
  void setup();
  bool fire(Auv& a, des::EventId event, double t, const std::string& note);
  void stop_no_way(const Auv& a, double t, const std::string& what);
  void send(Auv& from, Downstream& to, mission::MessageShadow::Event event, double t);
  void transmit(const Auv& from, int to, mission::MessageKind kind, int event, std::uint32_t seq, double t,
                const char* what);
  void exchange(Auv& a, double t);
  void take_command(Auv& a, const mission::Message& msg, double t);
  int status_payload(const Auv& f) const;
  bool ready_as_heard(const Auv& by, int f, bool right) const;
  void send_all(Auv& from, mission::MessageShadow::Event event, double t);
  void tell_followers_side(Auv& a, bool right, double t);
  void drive_followers(Auv& a, double t);
  void world_events(Auv& a, double t);
  void decide(Auv& a, double t);
  control::Command command(Auv& a);
  bool outage(int v, double t) const;
  std::optional<int> obstacle_ahead(Auv& a);
  control::CourseLine own_course(const Auv& a) const {
    return control::settled_course(*a.integrator, a.x, s_.gains.saturation.torque, s_.gains.h);
  }
  bool plan_own_detour(Auv& a, int obstacle, double t);
  enum class DetourPlan { Left, Right, NotNeeded, Infeasible };
  DetourPlan plan_detour_for(Auv& a, const guidance::Path& lane, double s_from, int o, double max_offset, double t);
  bool plan_leader_detour(Auv& a, double t);
  bool followers_ready(const Auv& by, bool right) const;
  bool gathered(const Auv& f, bool right) const;
  vehicle::State group_reference() const;
  vehicle::State ideal_pose(int v, bool right) const;
  control::Slot slot_for(bool right) const {
    return {s_.slot_distance, right ? s_.slot_bearing : -s_.slot_bearing};
  }

  const MissionSetup& s_;
  BoundedNoise noise_, sensor_noise_;
  mission::AcousticLink link_;
  guidance::Lawnmower plan_;
  std::vector<Auv> auv_;
  MissionResult r_;
  std::unique_ptr<des::SynthesisResult> leader_syn_, follower_syn_, relay_syn_;
  BoundEvents leader_ev_, follower_ev_;
  std::vector<Mode> leader_modes_, follower_modes_;
  bool finished_ = false;
  vehicle::State reference_;  // group_reference() of the current period
  const control::MeasurementModel measurement_ = control::MeasurementModel{}.scaled(s_.noise_scale);
};

// Start-up: the supervisors, checked, and the events and modes bound to them (executive_setup.cpp).
des::SynthesisResult synthesize_checked(const std::vector<const des::Automaton*>& plants, const des::Automaton& spec,
                                        const char* who);
BoundEvents bind_leader_events(const mission::Supervisor& sup, const des::Automaton& plant);
BoundEvents bind_follower_events(const mission::Supervisor& sup, const des::Automaton& plant);
std::vector<Mode> bind_modes(const mission::Supervisor& sup, const des::Automaton& plant, const char* role);
// Keeps the least distance seen, and the first time it went below `bound`.
void note_closest(Closest& c, double d, double bound, double t, int a, int b);

}  // namespace shoal::sim::detail
