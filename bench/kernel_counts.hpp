#pragma once
// What the kernel does for a round trip, counted: the system calls and the context switches of the measuring
// thread and of the threads it starts. Counts do not depend on the machine's load as timings do, so they say
// where a round trip's cost goes even on a shared host (docs/LATENCY.md, "Where the cores-awake cost went").
#include <cstdint>

#include "bench_util.hpp"

namespace forcelink::bench {

/// perf_event_open counters opened on the calling thread. "Own" counts that thread alone (the master's side
/// of a round trip: the link runs on it); "all" also counts every thread it starts *after* the counters are
/// made (the in-process slave's threads, or the floor's echo thread). Threads started before (the
/// cores-awake spinners) are not counted. Without perf events (a kernel or container that refuses them)
/// available() is false and per_round_trip() says "skipped".
class KernelCounts {
 public:
  KernelCounts();
  ~KernelCounts();
  KernelCounts(const KernelCounts&) = delete;
  KernelCounts& operator=(const KernelCounts&) = delete;

  [[nodiscard]] bool available() const noexcept { return available_; }
  /// The counts from now on are measured, until stop(); the measured stretches add up.
  void start() noexcept;
  void stop() noexcept;
  /// Over the measured stretches (and the one under way), per round trip: `caller_side` names the calling thread's side, `other_side` the rest;
  /// each with syscalls_per_round_trip, context_switches_per_round_trip and cpu_migrations_per_round_trip.
  [[nodiscard]] json per_round_trip(std::uint64_t round_trips, const char* caller_side,
                                    const char* other_side) const;

 private:
  enum Counter { kSyscalls, kSwitches, kMigrations, kCounters };
  static constexpr const char* kNames[kCounters] = {"syscalls_per_round_trip", "context_switches_per_round_trip",
                                                    "cpu_migrations_per_round_trip"};
  [[nodiscard]] std::uint64_t read(int fd) const noexcept;

  bool available_ = false;
  int own_[kCounters] = {-1, -1, -1};
  int all_[kCounters] = {-1, -1, -1};
  bool running_ = false;
  std::uint64_t own_start_[kCounters] = {}, all_start_[kCounters] = {};
  std::uint64_t own_sum_[kCounters] = {}, all_sum_[kCounters] = {};  // of the stretches stopped
};

}  // namespace forcelink::bench
