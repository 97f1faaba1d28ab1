#pragma once
// A seeded family of plausible mission scenarios (issue 15, point 7): the
// ground the "never collides on any plausible scenario" work is measured on.
// plausible_scenario(seed) starts from the built-in default scenario
// (scenarios/paper_sec4.yaml) and varies the area, the lanes, the obstacles,
// the fleet, the current and the link; docs/scenario-family.md lists every
// range and why.
//
// Deterministic from the seed on every platform: one shoal::BoundedNoise
// (raw bits -> doubles written out, common/random.h), never a
// std::uniform_*_distribution. Every value is rounded to a short decimal
// (cm, 0.1 deg, mm/s, ...) so the printed scenario is readable, and every
// generated scenario goes through write_scenario -> parse_scenario before it
// is returned: what is returned is the parsed one, equal to what was
// generated (differences() empty), so the printed file reproduces the run.
#include <cstdint>
#include <string>
#include <vector>

#include "scenario/scenario.h"

namespace shoal::scenario {

struct FamilyOptions {
  // Fleet: a chain (each follower's leader is the previous vehicle) of
  // min_vehicles..max_vehicles, uniform; AUV0 leads.
  int min_vehicles = 2;
  int max_vehicles = 6;
  // Obstacles: 0..max_obstacles, uniform (fewer when no admissible place is
  // found in 200 tries; rare).
  int max_obstacles = 4;
  // Area: each side of a rectangle (each axis of a pentagon's or hexagon's
  // ellipse) in [min_side, max_side] m, its area at most max_area m^2: a few
  // minutes to a couple of hours of survey, so a run stays short.
  double min_side = 100;
  double max_side = 600;
  double max_area = 200000;
  double polygon_share = 0.3;   // share of areas that are convex pentagons/hexagons (else rectangles)
  // Current: uniform, speed in [0, max_current] m/s (none in 1 case of 5).
  double max_current = 0.2;
  // Link: loss_rate in [0, max_loss_rate] (none in 1 case of 4), delay in [0, max_delay] s.
  double max_loss_rate = 0.2;
  double max_delay = 2;
  // Link outage of one follower (not the leader) in this share of the
  // scenarios, lasting [10, max_outage] s, starting in the first 80 % of the
  // nominal survey time.
  double outage_share = 0.3;
  double max_outage = 100;
  // Placement: an obstacle keeps at least start_clearance m from every start
  // (sea room: at 1.5 m/s a curvature-bounded detour with the executive's
  // 8 m planned clearance must leave the lane about 20 m before an obstacle
  // even at 90 degrees; with 5 m, a leader could start 16 m before a rock
  // and stop at t = 0 with "obstacle too close ahead", a mission no one
  // would plan), and
  // obstacle_gap m between the circles enclosing two obstacles (two rocks
  // closer than that are one rock the schema cannot describe as convex).
  double start_clearance = 30;
  double obstacle_gap = 20;
  double max_obstacle_radius = 15;  // m, circle radius / polygon circumradius; a wall is up to twice as long

  // NOT YET SUPPORTED (plausible_scenario throws std::invalid_argument when
  // set): they need scenario keys that do not exist yet.
  //  trees:          fleets as trees (a vehicle leading two followers) need
  //                  per-follower slots: with one slot for every follower,
  //                  two followers of one leader would share the same slot.
  //  model_mismatch: plants whose coefficients are perturbed from the
  //                  controllers' nominal ones need a per-vehicle plant
  //                  model next to the controllers' model.
  bool trees = false;
  bool model_mismatch = false;
};

// What the generator drew that the scenario itself does not name (for
// tallies and the distribution tests).
struct FamilyDraw {
  std::string shape;                         // rectangle | pentagon | hexagon
  double rotation_deg = 0;                   // the area's rotation (rectangles: its long axis is not the lane axis in general)
  int obstacles_drawn = 0;                   // the count drawn; obstacles placed may be fewer
  std::vector<std::string> obstacle_places;  // per placed obstacle: inside | on_lane | lane_end | border | near_start
};

// The plausible scenario of `seed` (name "family-SEED", its mission seed
// SEED). Throws std::invalid_argument for unsupported or inconsistent
// options, std::logic_error if the reader refuses what was generated or does
// not read it back equal (a generator bug).
Scenario plausible_scenario(std::uint64_t seed, const FamilyOptions& o = {});
Scenario plausible_scenario(std::uint64_t seed, const FamilyOptions& o, FamilyDraw* draw);

}  // namespace shoal::scenario
