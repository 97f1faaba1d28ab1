#pragma once
// Gathering: a follower far from its slot (tens to hundreds of metres) joins it.
//
// The follower steers with line-of-sight guidance onto the approach line (the
// line through the slot point along the leader's course), so it comes in on
// its slot's side of the leader's track and never crosses that track while it
// is on the correct side. Its speed is the leader's plus a share of the
// along-track gap, bounded. It hands over to formation keeping once the
// paper's distance and bearing errors are inside the admissible set
// (|s - s*| < handover_ds, |theta - theta*| < handover_dtheta).
// If it starts on the wrong side it first drops back behind the leader on
// its own side, then crosses behind it. Ahead of a slot at rest, it turns
// back and comes in from behind.
// Heading and speed have gains of their own (gathering.speed_feedback,
// course_feedback, rate_feedback) with path following's feedforward (d_u,
// d_r) and saturation; the rate feedback acts on the yaw rate less the
// commanded course's own rate (the leader's and the line of sight's).
#include "control/formation.h"
#include "control/gains.h"
#include "control/path_following.h"

namespace shoal::control {

// Inside the keeping law's admissible set (the handover set) scaled by
// `factor`: the distance and bearing errors against `slot` below factor
// times gathering's handover_ds and handover_dtheta.
bool within_handover(const RelativePose& rp, const Slot& slot, const GatheringParams& g, double factor = 1.0);

// The handover test, the one definition (the gatherer's ready(), `shoal
// formation`, the mission, `design verify`): inside the handover set against
// `leader`'s slot, and within 2 handover_ds of the slot point itself (not of
// its mirror ahead of the leader, which has the same distance and bearing
// modulo pi).
bool ready_for_handover(const vehicle::State& leader, const vehicle::State& follower, const Slot& slot,
                        const GatheringParams& g);

class Gatherer {
 public:
  // m/s: the slowest it goes while the slot moves (for steerage), and the
  // pace at which it turns back when the slot is at rest.
  static constexpr double kMinSpeed = 0.2;
  Gatherer(const vehicle::Params& follower, const Gains& gains, Slot slot);
  void set_slot(Slot slot) { slot_ = slot; }

  // `others`: positions of the other vehicles and obstacle points nearby.
  // Within gathering.keep_clear metres the follower steers away from them and
  // slows down for one ahead of it, so that two followers changing sides do
  // not meet.
  Command update(const vehicle::State& leader, const vehicle::State& follower, double leader_speed,
                 const guidance::Vec2* others = nullptr, int n_others = 0);
  // Inside the keeping law's admissible set at the last update.
  bool ready() const { return ready_; }
  // Signed distances of the follower from the slot point along and across
  // the leader's course at the last update (along < 0: behind the slot).
  double along() const { return along_; }
  double across() const { return across_; }

 private:
  const vehicle::Params* params_;
  GatheringParams g_;
  Saturation sat_;
  double h_;
  Slot slot_;
  bool ready_ = false;
  double along_ = 0, across_ = 0;
};

}  // namespace shoal::control
