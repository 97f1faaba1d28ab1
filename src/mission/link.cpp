#include "mission/link.h"

namespace shoal::mission {

AcousticLink::AcousticLink(LinkParams params, std::uint64_t seed, std::size_t capacity)
    : params_(params), rng_(seed), slots_(capacity), used_(capacity, 0) {}

bool AcousticLink::send(double now, int from, int to, int event, double distance, MessageKind kind,
                        std::uint32_t seq) {
  ++sent_;
  if (distance > params_.range) {
    ++out_of_range_;
    return false;
  }
  if (rng_.unit() < params_.loss_rate) {
    ++lost_;
    return false;
  }
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    if (!used_[i]) {
      slots_[i] = {now + params_.delay, from, to, event, kind, seq};
      used_[i] = 1;
      return true;
    }
  }
  ++dropped_;
  return false;
}

std::optional<Message> AcousticLink::receive(double now, int to) {
  std::size_t best = slots_.size();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    if (used_[i] && slots_[i].to == to && slots_[i].deliver_at <= now &&
        (best == slots_.size() || slots_[i].deliver_at < slots_[best].deliver_at)) {
      best = i;
    }
  }
  if (best == slots_.size()) return std::nullopt;
  used_[best] = 0;
  return slots_[best];
}

}  // namespace shoal::mission
