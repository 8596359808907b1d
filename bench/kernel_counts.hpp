#pragma once
// What the kernel does for a round trip, counted: the system calls and the context switches of the measuring
// thread and of the threads it starts. Counts do not depend on the machine's load as timings do, so they say
// where a round trip's cost goes even on a shared host (docs/LATENCY.md, "Where the cores-awake cost went").
#include <cstdint>
#include <set>
#include <vector>

#include "bench_util.hpp"

namespace forcelink::bench {

/// Round trips of a counted pass, after the timed one.
inline constexpr std::uint64_t kCountedRoundTrips = 5000;

/// perf_event_open counters on this process's threads, open only between start() and stop(): counting
/// system calls turns on the kernel's slow system-call path for every thread of the machine while a counter
/// exists, so a timed pass must run with none (count in a pass of its own). "Caller" is the thread that
/// calls start() (the master's side of a round trip: the link runs on it); "other" every thread that did not
/// exist when the object was made (the in-process slave's threads, or the floor's echo thread), so threads
/// made before (the cores-awake spinners) are not counted. Without perf events (a kernel or container that
/// refuses them) per_round_trip() says "skipped".
class KernelCounts {
 public:
  KernelCounts();
  ~KernelCounts();
  KernelCounts(const KernelCounts&) = delete;
  KernelCounts& operator=(const KernelCounts&) = delete;

  /// Opens the counters on the caller and the threads started since construction; they count until stop().
  /// The measured stretches add up.
  void start() noexcept;
  void stop() noexcept;
  /// Right after a stop(), with everything as it was: counts the other side's threads for as long as that
  /// stretch, doing nothing. What they do by themselves (the slave's 1 kHz loop and its io thread's work per
  /// tick) goes by time, not by round trips: per_round_trip() takes it off at that rate, so that a slower
  /// round trip is not charged more of it, and says how much it took off.
  void count_idle() noexcept;
  /// Over the measured stretches, per round trip: `caller_side` names the calling thread's side, `other_side`
  /// the rest; each with syscalls_per_round_trip, context_switches_per_round_trip and
  /// cpu_migrations_per_round_trip.
  [[nodiscard]] json per_round_trip(std::uint64_t round_trips, const char* caller_side,
                                    const char* other_side) const;

 private:
  enum Counter { kSyscalls, kSwitches, kMigrations, kCounters };
  static constexpr const char* kNames[kCounters] = {
      "syscalls_per_round_trip", "context_switches_per_round_trip", "cpu_migrations_per_round_trip"};
  struct Open {
    int fd;
    Counter counter;
    bool caller;
    std::uint64_t at_start;
  };

  std::set<long> before_;    // the threads that are not counted (they were there when this was made)
  long syscall_event_ = -1;  // raw_syscalls:sys_enter's tracepoint id
  bool available_ = true;
  std::vector<Open> open_;
  std::uint64_t caller_[kCounters] = {}, other_[kCounters] = {};
  std::uint64_t started_ns_ = 0, last_stretch_ns_ = 0, measured_ns_ = 0;  // [ns] the measured stretches
  std::uint64_t other_idle_[kCounters] = {}, idle_ns_ = 0;  // the other side doing nothing, and for how long
};

}  // namespace forcelink::bench
