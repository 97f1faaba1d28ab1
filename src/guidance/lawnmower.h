#pragma once
// Lawn-mower (boustrophedon) survey pattern over a convex polygon: straight
// lanes one swath apart joined by curvature-bounded U-turns, as one C2 spline.
#include <vector>

#include "guidance/geometry.h"
#include "guidance/path.h"

namespace shoal::guidance {

// Start corner and direction. The lanes are parallel to `heading`; the first
// lane is flown in the direction `heading`, and the pattern then advances
// towards `first_turn` of it. So the pattern starts at the rear end (along
// `heading`) of the outermost lane on the side opposite `first_turn`: the
// corresponding corner of the polygon's lane-aligned bounding box. For a lane
// axis phi the four start corners are heading in {phi, phi + pi} x
// first_turn in {Left, Right}.
// How many lanes of `spacing` cover a strip `width` wide: the width is
// rounded down by kLaneWidthTolerance first, so that an area whose width is
// a whole number of spacings up to coordinates rounded in a file (a rotated
// rectangle written to the millimetre, an area 1 cm too tall) does not get
// one more lane. The outer swaths then reach the border to within half the
// tolerance.
inline constexpr double kLaneWidthTolerance = 0.05;  // m
std::size_t lane_count(double width, double spacing);

struct LawnmowerSpec {
  std::vector<Vec2> polygon;  // survey area, convex, either orientation, m
  double heading = 0;         // rad, any angle
  double spacing = 20;        // m, lane spacing = the formation's total swath
  Side first_turn = Side::Left;
  double run_out = 0;         // m, extra straight beyond the area at each lane end
  TurnShape turn;             // how the U-turns bend (below max_curvature)
  double max_curvature = 0.12;  // 1/m, the paper's c_c; the result is verified against it
};

struct Lane {
  Vec2 start, end;        // the straight part of the path, flown start -> end
  double s_start = 0;     // arc length of start and end on the path
  double s_end = 0;
  double offset = 0;      // m, lane position along the direction the pattern advances in
};

struct Lawnmower {
  Path path;
  std::vector<Lane> lanes;  // in flight order
  // Where the turns go: outside the polygon, beyond the lane ends. A turn
  // starts where the longer of its two lanes ends (plus run_out; the shorter
  // lane is extended straight to it), reaches turn_depth further along the
  // lanes, and sideways spans its two lanes plus turn_bulge on either side
  // (bulb turns, used below bulb_threshold, swing out before turning in).
  double turn_depth = 0;
  double turn_bulge = 0;
  bool bulb_turns = false;
  double max_curvature = 0;  // measured on the spline (Path::max_abs_curvature)
};

// Lanes: the polygon's lateral extent is cut into ceil(width / spacing)
// strips of width `spacing`, centred on the polygon; each lane runs along its
// strip's centre line over the strip's whole along-track extent, so every
// point of the polygon lies within spacing / 2 of a lane segment (corners
// included). Throws PlanningError: BadInput for a non-convex or degenerate
// polygon, spacing <= 0, a turn shape not strictly below max_curvature;
// Internal if the spline fails verification.
Lawnmower plan_lawnmower(const LawnmowerSpec& spec);

// The U-turn joining a lane to the next one `spacing` to its left, for a
// vehicle at the origin heading +x: curvature segments, starting and ending on
// zero curvature and symmetric about the line y = spacing / 2, ending at
// (0, spacing) heading -x. Three regimes, continuous in spacing:
//  wide   (spacing >= twice the lateral reach of a smooth quarter turn):
//         quarter turn, straight across, quarter turn;
//  tight  (down to bulb_threshold): one turn, the curvature at the apex
//         chosen so the reach is exact;
//  bulb   (below bulb_threshold, and any spacing > 0): turn right by beta,
//         left by pi + 2 beta, right by beta, with beta solved for the offset.
std::vector<CurvatureSegment> u_turn(double spacing, const TurnShape& shape, bool* bulb = nullptr);
// The smallest spacing a U-turn of this shape makes without swinging out
// (about 21 m for the default shape; 2 R = 20 m for a pure circle).
double bulb_threshold(const TurnShape& shape);

}  // namespace shoal::guidance
