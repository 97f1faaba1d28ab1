#include "mission/relay_role.h"

#include <fmt/format.h>

#include "common/input_error.h"

namespace shoal::mission {

namespace {

// An event the relay role needs: its id, or an input error naming the model
// and what the role uses it for (as the executive's need_event).
des::EventId need(const Supervisor& relay, const std::string& event, bool controllable,
                  const des::Automaton& relay_plant, const std::string& use) {
  const auto e = relay.events().find(event);
  if (!e) {
    throw InputError(relay_plant.source(), 0,
                     fmt::format("the relay models (plant {} with the vehicle's own generator, and the relay "
                                 "specification) have no event '{}', which the relay role {}",
                                 relay_plant.name(), event, use));
  }
  if (relay.events().controllable(*e) != controllable) {
    throw InputError(relay_plant.source(), 0,
                     fmt::format("the relay models declare '{}' {}, but the relay role {}: it must be {}", event,
                                 controllable ? "uncontrollable" : "controllable", use,
                                 controllable ? "controllable" : "uncontrollable"));
  }
  return *e;
}

}  // namespace

RelayRole::RelayRole(Supervisor relay, const des::Alphabet& own, const des::Automaton& relay_plant)
    : relay_(std::move(relay)) {
  static constexpr std::array<const char*, 4> command_use{
      "fires and sends to make its follower keep the left formation",
      "fires and sends to make its follower keep the right formation",
      "fires and sends to make its follower gather for the left formation",
      "fires and sends to make its follower gather for the right formation"};
  static constexpr std::array<const char*, 6> reading_use{
      "reads when its follower reports keeping the left formation",
      "reads when its follower reports keeping the right formation",
      "reads when its follower reports being gathered for the left formation",
      "reads when its follower reports being gathered for the right formation",
      "reads when its follower reports neither keeping nor gathered",
      "reads when its follower reports being out of the mission"};
  for (std::size_t i = 0; i < command_.size(); ++i) {
    command_[i] = need(relay_, kCommandEvents[i], true, relay_plant, command_use[i]);
  }
  for (std::size_t i = 0; i < reading_.size(); ++i) {
    reading_[i] = need(relay_, kReadingEvents[i], false, relay_plant, reading_use[i]);
  }
  own_.resize(own.size());
  for (des::EventId e = 0; e < own.size(); ++e) {
    own_[e] = need(relay_, own.name(e), own.controllable(e), relay_plant,
                   "follows because the vehicle's follower supervisor fires it");
  }
}

FireResult RelayRole::own(des::EventId follower_event) {
  if (follower_event >= own_.size()) return FireResult::Unknown;
  return relay_.fire(own_[follower_event]);
}

void RelayRole::read(Report latest) { relay_.fire(reading_[static_cast<std::size_t>(latest)]); }

std::optional<RelayRole::Command> RelayRole::next() const {
  for (Command c : kRanking) {
    if (relay_.enabled(command_[c])) return c;
  }
  return std::nullopt;
}

}  // namespace shoal::mission
