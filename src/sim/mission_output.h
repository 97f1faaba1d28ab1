#pragma once
// What one mission run reports: trajectories.csv, events.csv, summary.json
// (the scenario echo and the figure are written by their own modules), and
// the verdict: the failures that make the run a failed mission.
//
// A figure with no value (no follower kept that formation, one vehicle, no
// obstacle, no period run) is null in JSON, never a placeholder number.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/mission.h"

namespace shoal::sim {

// One reason the mission failed.
struct Failure {
  std::string kind;                   // goal_not_reached | separation | clearance | supervisor_refusal | outside_specification
  std::optional<double> time;         // s: when it happened (first breach, first refusal, the end)
  std::vector<std::string> vehicles;  // who
  std::optional<double> value;        // the figure (least separation m, least clearance m, refusals, ...)
  std::string reason;                 // one line for people
};

// The mission's goal is the area covered; its safety bounds are the
// separation between every two vehicles (>= min_separation) and the
// clearance to every obstacle (>= 0), every event the executive tried
// accepted by its supervisor, and the leader's string inside L(H).
// Empty: the mission achieved its goal with every bound held.
// With `covered` (the share of the area outside obstacles the tracks
// covered, report/coverage.h), a share below `min_coverage` is a failure too;
// a follower that surfaced (left the mission) is one, and so is a command a
// full outbox could not take.
std::vector<Failure> mission_failures(const MissionResult& r, double min_separation,
                                      std::optional<double> covered = std::nullopt, double min_coverage = 0);

std::string trajectories_csv(const MissionResult& r);
std::string events_csv(const MissionResult& r);
// The summary with its "failures"; `extra` (coverage, the seed, file names) is merged in.
nlohmann::ordered_json summary_json(const MissionResult& r, const std::vector<Failure>& failures,
                                    const nlohmann::ordered_json& extra);
nlohmann::ordered_json failure_json(const Failure& f);

}  // namespace shoal::sim
