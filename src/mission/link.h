#pragma once
// The acoustic link between AUVs: a message sent at t arrives at t + delay if
// the two vehicles are within range at sending time and a seeded draw does
// not lose it. Fixed-capacity storage: no allocation once constructed, so it
// can sit inside the simulation loop.
#include <cstdint>
#include <optional>
#include <vector>

#include "common/random.h"

namespace shoal::mission {

struct LinkParams {
  double range = 500;       // m
  double delay = 0.5;       // s, propagation and processing
  double loss_rate = 0.0;   // probability that a message in range is lost
  double resend_period = 2; // s: an unacknowledged command or status report is sent again after this
};

// What a message carries (mission/reliable.h): a command (a shared event),
// a status report, or the acknowledgement of either.
enum class MessageKind : std::uint8_t { Command, CommandAck, Status, StatusAck };

struct Message {
  double deliver_at = 0;
  int from = 0, to = 0;
  int event = 0;            // the shared event it carries (an index the caller defines), or a status payload
  MessageKind kind = MessageKind::Command;
  std::uint32_t seq = 0;    // sequence number (commands, status) or the one acknowledged
};

class AcousticLink {
 public:
  AcousticLink(LinkParams params, std::uint64_t seed, std::size_t capacity = 256);

  // Queues a message; false (and nothing queued) if out of range, lost, or
  // the queue is full (counted in dropped()).
  // The sender cannot tell a lost message from a delivered one: callers
  // that must know use acknowledgements (mission/reliable.h); the result is
  // for tests and statistics.
  bool send(double now, int from, int to, int event, double distance, MessageKind kind = MessageKind::Command,
            std::uint32_t seq = 0);
  // The next message due for `to` at time `now`, oldest first.
  std::optional<Message> receive(double now, int to);
  // Whether two vehicles hear each other now (for FL/FF, LL/LF).
  bool in_contact(double distance) const { return distance <= params_.range; }

  std::uint64_t sent() const { return sent_; }
  std::uint64_t lost() const { return lost_; }
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t out_of_range() const { return out_of_range_; }
  const LinkParams& params() const { return params_; }

 private:
  LinkParams params_;
  BoundedNoise rng_;
  std::vector<Message> slots_;
  std::vector<std::uint8_t> used_;
  std::uint64_t sent_ = 0, lost_ = 0, dropped_ = 0, out_of_range_ = 0;
};

}  // namespace shoal::mission
