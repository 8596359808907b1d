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

/// A double as a count, checked: NaN and negatives are 0, anything at or past 2^64 is UINT64_MAX (a plain
/// cast of those is undefined behaviour). Every conversion from a double to an integer goes through this.
inline std::uint64_t saturating_u64(double v) noexcept {
  if (!(v > 0)) return 0;
  if (v >= 18446744073709551616.0) return UINT64_MAX;
  return static_cast<std::uint64_t>(v);
}

/// [ns] the control period of a rate [Hz], rounded down to whole nanoseconds. Every side computes it with
/// this one function, so a lockstep step has the same dt over TCP and in process.
inline std::uint64_t period_ns_of(double rate_hz) noexcept {
  return saturating_u64(1e9 / rate_hz);
}

/// Sleeps until the absolute CLOCK_MONOTONIC time `deadline_ns` (retrying after a signal).
inline void sleep_until_ns(std::uint64_t deadline_ns) noexcept {
  const timespec ts{static_cast<time_t>(deadline_ns / 1'000'000'000ull),
                    static_cast<long>(deadline_ns % 1'000'000'000ull)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

/// The deadline after `deadline` for a loop of period `period_ns`, given the time `now_ns` the tick's work
/// ended: missed deadlines are skipped rather than run in a burst, which would apply stale demands back to
/// back.
inline std::uint64_t next_deadline(std::uint64_t deadline, std::uint64_t period_ns,
                                   std::uint64_t now_ns) noexcept {
  deadline += period_ns;
  if (now_ns > deadline) deadline += ((now_ns - deadline) / period_ns + 1) * period_ns;
  return deadline;
}

}  // namespace forcelink
