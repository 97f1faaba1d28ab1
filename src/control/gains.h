#pragma once
// Controller parameters as data (models/gains/*.yaml). The paper fixes only the
// saturation levels of the feedback terms and h; every gain, filter weight and
// observer coefficient here is a design input (certified later by `shoal design`).
#include <string>
#include <vector>

namespace shoal::control {

// Feedback saturation levels: the share of force and torque reserved for
// stabilization (paper: F_s = 320 N, G_s = 160 N m).
struct Saturation {
  double force = 320.0;   // N
  double torque = 160.0;  // N m
};

// Eq. (4): F_s = sat(k1 s1 + k2 du), G_s = sat(k3 y1 + k4 psi + k5 dr).
// Signs are part of the gains (stabilizing gains are negative here).
struct PathFollowingGains {
  double k1 = 0, k2 = 0, k3 = 0, k4 = 0, k5 = 0;
  double k6 = 0;  // avoidance in formation: + k6 ds in the surge feedback
  // Avoidance in formation: its target is paced at the leader's progress +
  // pace_gain ds (1/s; gathering's speed_gain is its own).
  double pace_gain = 0.05;
  // Nested saturations of the position errors, outside the small-error region
  // where eq. (4) is designed: k1 sat(s1, s1_limit) bounds the speed the law
  // asks for when far behind the target, k3 sat(y1, y1_limit) the approach
  // angle when far off the path (about k3 y1_limit / k4 rad).
  double s1_limit = 1e9, y1_limit = 1e9;
  // Avoidance in formation: k6 sat(ds, ds_limit), so a far leader cannot
  // drown the speed term (the feedforward cancels drag: an unbounded push runs away).
  double ds_limit = 1e9;
};

// Eq. (5) with its discrete filters and rate observers: mu samples of the
// error inside the previous period, at tau_nu = nu h / mu.
struct FormationGains {
  double k1 = 0, k2 = 0, k3 = 0, k4 = 0;
  int mu = 1;
  std::vector<double> lambda_s, lambda_theta;  // filter weights (mu each)
  std::vector<double> a_s, a_theta;            // observer input weights (mu each)
  double b_s = 0, b_theta = 0;                 // observer memory
};

// Gathering: a follower far from its slot steers to an approach point behind
// the slot on its own side, faster than the leader, and hands over to
// formation keeping inside the admissible set.
struct GatheringParams {
  double speed_gain = 0.05;     // extra speed per metre of along-track gap, 1/s
  double max_extra_speed = 0.8; // m/s above the leader's
  double handover_ds = 1.5;     // |s - s*| below this (m) ...
  double handover_dtheta = 0.15;  // ... and |theta - theta*| below this (rad)
  double lookahead = 12.0;      // m, line-of-sight distance along the approach
  // m: within this distance of another vehicle (its own leader included) or
  // an obstacle the follower steers away and slows down (Gatherer::update).
  double keep_clear = 10.0;
  // The speed and course loops of gathering, F = speed_feedback (u - u_cmd),
  // G = course_feedback (chi - chi_cmd) + rate_feedback r: their own gains,
  // not path following's. They work far from the small-error region the
  // path-following gains are designed (and certified) for, where a torque
  // gain that suits a 0.01 rad error saturates at 1 rad.
  double speed_feedback = 0;    // N per m/s
  double course_feedback = 0;   // N m per rad
  double rate_feedback = 0;     // N m per rad/s
};

struct Gains {
  std::string source;
  bool certified = false;
  double h = 0.2;             // control period, s
  double nominal_speed = 1.5; // u_d, m/s
  Saturation saturation;
  PathFollowingGains path_following;
  FormationGains formation;
  GatheringParams gathering;
};

// Reads a gains file; every problem is a shoal::InputError naming file, line, key.
Gains load_gains(const std::string& path);
// The same from text already read; `source` names the file in messages and
// becomes Gains::source.
Gains parse_gains(const std::string& text, const std::string& source);
// A gains file with some of its values replaced before it is read: each
// override is "section.key=value" (or "key=value" at the top level) and
// must name a key the file has; the result is checked like the file itself.
// A malformed override or an unknown key is an InputError naming it.
Gains load_gains_with(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace shoal::control
