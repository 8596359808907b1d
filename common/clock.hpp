#pragma once
#include <cstdint>
#include <ctime>

namespace forcelink {

/// [ns] CLOCK_MONOTONIC: the clock of every deadline, watchdog and wire timestamp.
inline std::uint64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

}  // namespace forcelink

namespace forcelink {

/// [ns] the control period of a rate [Hz], rounded down to whole nanoseconds. Every side computes it with
/// this one function, so a lockstep step has the same dt over TCP and in process.
inline std::uint64_t period_ns_of(double rate_hz) noexcept {
  return static_cast<std::uint64_t>(1e9 / rate_hz);
}

}  // namespace forcelink
