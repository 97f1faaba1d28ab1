#pragma once
// Commands and status reports over the lossy acoustic link, acknowledged and
// resent. A sender keeps every command until it is acknowledged and resends
// the unacknowledged ones, in order, every resend period; the receiver takes
// commands in order, each exactly once: a duplicate (a resend whose first
// copy arrived, or whose acknowledgement was lost) is acknowledged again but
// not taken again, and one that overtook a lost predecessor is dropped (its
// resend comes in order). Acknowledgements are cumulative. A status report
// replaces the previous one; it is resent until each recipient acknowledged
// its latest sequence number. Fixed-size storage: nothing allocates.
#include <array>
#include <cstdint>
#include <limits>

namespace shoal::mission {

class CommandOutbox {
 public:
  static constexpr int kCapacity = 8;
  struct Pending {
    int event = 0;
    std::uint32_t seq = 0;
  };

  // Queues a command and returns its sequence number (0: the queue is full,
  // nothing queued).
  std::uint32_t push(int event) {
    if (n_ == kCapacity) return 0;
    q_[n_++] = {event, next_seq_};
    return next_seq_++;
  }
  // Everything up to `seq` arrived.
  void acknowledge(std::uint32_t seq) {
    int k = 0;
    while (k < n_ && q_[k].seq <= seq) ++k;
    for (int i = k; i < n_; ++i) q_[i - k] = q_[i];
    n_ -= k;
  }
  bool empty() const { return n_ == 0; }
  int size() const { return n_; }
  const Pending& operator[](int i) const { return q_[i]; }
  // A resend is due: something is unacknowledged and `period` has passed
  // since the last transmission.
  bool due(double now, double period) const { return n_ > 0 && now - last_sent_ >= period; }
  void transmitted(double now) { last_sent_ = now; }

 private:
  std::array<Pending, kCapacity> q_{};
  int n_ = 0;
  std::uint32_t next_seq_ = 1;
  double last_sent_ = -std::numeric_limits<double>::infinity();
};

class CommandInbox {
 public:
  enum class Take { New, Duplicate, OutOfOrder };
  Take receive(std::uint32_t seq) {
    if (seq <= taken_) return Take::Duplicate;
    if (seq != taken_ + 1) return Take::OutOfOrder;
    taken_ = seq;
    return Take::New;
  }
  // The highest sequence number taken in order: what an acknowledgement says.
  std::uint32_t taken() const { return taken_; }

 private:
  std::uint32_t taken_ = 0;
};

// A vehicle's status report, to up to two recipients (its own leader and the
// group leader).
class StatusOutbox {
 public:
  static constexpr int kRecipients = 2;
  // A new payload gets a new sequence number and is owed to every recipient.
  bool update(int payload) {
    if (seq_ != 0 && payload == payload_) return false;
    payload_ = payload;
    ++seq_;
    acked_ = {};
    last_sent_ = -std::numeric_limits<double>::infinity();
    return true;
  }
  void acknowledge(int recipient, std::uint32_t seq) {
    if (seq == seq_) acked_[recipient] = true;
  }
  bool owed(int recipient) const { return seq_ != 0 && !acked_[recipient]; }
  bool due(double now, double period) const { return now - last_sent_ >= period; }
  void transmitted(double now) { last_sent_ = now; }
  int payload() const { return payload_; }
  std::uint32_t seq() const { return seq_; }

 private:
  int payload_ = 0;
  std::uint32_t seq_ = 0;
  std::array<bool, kRecipients> acked_{};
  double last_sent_ = -std::numeric_limits<double>::infinity();
};

// What a recipient knows of one vehicle's status: the newest report.
struct StatusView {
  int payload = 0;
  std::uint32_t seq = 0;  // 0: nothing heard yet
  bool known() const { return seq != 0; }
  void receive(int p, std::uint32_t s) {
    if (s > seq) {
      payload = p;
      seq = s;
    }
  }
};

}  // namespace shoal::mission
