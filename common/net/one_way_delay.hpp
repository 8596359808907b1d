#pragma once
// How long a peer's frames waited on the way, from their send timestamps (the peer's clock) and their arrival
// times (ours), without synchronised clocks. Offset plus propagation is estimated as the smallest
// (arrival − sent) seen — the base, as LEDBAT (RFC 6817) keeps it — and what a frame took beyond the base is
// queueing: a congested network or a paused sender's socket buffer. The base may rise by kDriftPerSecond of
// the time elapsed, so two clocks drifting apart (crystals: tens of ppm) are followed, while a queue that
// builds up is not taken for the base (at 100 ppm, 25 ms of queue takes 250 s to be absorbed).
#include <algorithm>
#include <cstdint>

namespace forcelink {

class OneWayDelay {
 public:
  static constexpr double kDriftPerSecond = 100e-6;

  /// [ns] how much longer than the base this frame took (0 for the fastest so far).
  std::uint64_t excess_ns(std::uint64_t sent_remote_ns, std::uint64_t arrived_local_ns) noexcept {
    const double d = static_cast<double>(static_cast<std::int64_t>(arrived_local_ns - sent_remote_ns));
    if (!have_base_ || arrived_local_ns < last_arrival_ns_) {
      have_base_ = true;
      base_ns_ = d;
    } else {
      base_ns_ += kDriftPerSecond * static_cast<double>(arrived_local_ns - last_arrival_ns_);
      base_ns_ = std::min(base_ns_, d);
    }
    last_arrival_ns_ = arrived_local_ns;
    return static_cast<std::uint64_t>(d - base_ns_);
  }

 private:
  bool have_base_ = false;
  double base_ns_ = 0;
  std::uint64_t last_arrival_ns_ = 0;
};

}  // namespace forcelink
