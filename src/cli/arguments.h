#pragma once
// Command-line values, checked at the boundary like scenario values: every
// number is finite and inside a stated range with its unit, seeds fit, and a
// file named on the command line is found as a scenario's references are
// (the working folder, then the project's data, then the built-in copies).
// Every problem is one shoal::InputError naming the option.
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "scenario/scenario_io.h"
#include "vehicle/vehicle.h"

namespace shoal::cli {

// An interval of admissible values; open or closed at each end.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;

  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range positive_up_to(double hi) { return {0, hi, true, false}; }      // (0, hi]
  static Range non_negative_up_to(double hi) { return {0, hi, false, false}; }  // [0, hi]
  bool contains(double v) const;
  std::string text() const;  // "(0, 100000]"
};

// The limits shared by the commands (README, "Vehicles, paths and controllers"):
using scenario::kMaxDuration;  // s: one day of simulated time, the scenario reader's limit
inline constexpr double kMaxCoordinate = 1e7;    // m: |x|, |y| of a point or a start state
inline constexpr double kMaxPathLength = 100e3;  // m: a lane, a spline or a planned lawn-mower path

// "[0, 86400] s": the range and its unit, as messages and help lines print it.
std::string admissible(const Range& range, std::string_view unit);

// One decimal number (no hex, no inf/nan, no trailing characters) in `range`.
// `option` names it in the message ("--line"), `unit` follows the range ("m").
double parse_number(std::string_view option, std::string_view text, const Range& range, std::string_view unit);

// A whole number in [0, 2^64 - 1]; "-1" is refused, not wrapped.
std::uint64_t parse_seed(std::string_view option, std::string_view text);

// An integer in [lo, hi].
long long parse_integer(std::string_view option, std::string_view text, long long lo, long long hi);

// `count` comma-separated numbers, the i-th in ranges[i] with units[i]; names[i]
// names it in messages ("--state: psi_deg: ...").
struct Component {
  std::string_view name;
  Range range;
  std::string_view unit;
};
std::vector<double> parse_list(std::string_view option, std::string_view text, const std::vector<Component>& components);

// A file named on the command line: its text and where it was found. Looked
// for as a scenario's references are: the working folder, then the project's
// source folder, then the built-in copies; the message lists where it looked.
// The ranges every command shares.
inline const Range kCoordinateRange = Range::closed(-kMaxCoordinate, kMaxCoordinate);  // m
inline const Range kHeadingRange = Range::closed(-360, 360);                           // deg
inline const Range kRateRange = Range::closed(-180, 180);                              // deg/s

// A vehicle state x,y,psi,u,v,r on the command line, headings and rates in
// degrees (as in scenarios): x, y in kCoordinateRange m, psi in kHeadingRange
// deg, u in [0, max_speed] m/s, v in [-max_speed, max_speed] m/s, r in
// kRateRange deg/s; returned in SI units (rad, rad/s).
vehicle::State parse_state(std::string_view option, std::string_view text, double max_speed);
// Its help line, ending in "(default: <default_text>)".
std::string state_help(std::string_view default_text);

scenario::Resolved resolve_input(std::string_view option, const std::string& path);
// The same, for commands that need a path on disk (they read it themselves):
// the working folder, then the project's source folder.
std::string resolve_input_path(std::string_view option, const std::string& path);

// A file the command will write (--csv, --out): refused before anything runs
// when it is empty, names a folder, or lies in a folder that does not exist.
// The file itself is written later, atomically (des::write_file_atomically).
void check_output_path(std::string_view option, const std::string& path);

}  // namespace shoal::cli
