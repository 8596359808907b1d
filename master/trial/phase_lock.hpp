#pragma once
// The master's real-time loop phase-locked to the slave's (the idea of EtherCAT's distributed clocks). The
// slave's tick is the time base: a hardware slave cannot step on demand. Each feedback says how long the
// demand it answers waited at the slave for the tick that applied it (protocol 1.5, measured on the slave's
// own clock, so no clock offset is estimated at all). The master moves its own deadlines so that its demands
// arrive `margin` before the slave's tick, the margin set from the measured jitter. A PI loop: the
// proportional term holds the phase, the integral the two clocks' rate difference. Shifts still in flight
// when a wait is measured (the demand left before them) are subtracted from it (a Smith predictor), so the
// loop stays stable whatever the round trip. Pure: no clock, no thread, no allocation after construction;
// docs/LATENCY.md gives the derivation.
#include <array>
#include <cstdint>
#include <string>

#include "common/config/schema.hpp"
#include "common/rt/latency_histogram.hpp"

namespace forcelink::master {

/// The master config's loop_phase: lock to the slave's tick, or run on the master's own clock.
enum class LoopPhase { kLock, kFree };
inline constexpr config::Name<LoopPhase> kLoopPhaseNames[] = {{"lock", LoopPhase::kLock},
                                                              {"free", LoopPhase::kFree}};

enum class LockState : std::uint8_t {
  kFree = 0,       ///< not correcting: before the first wait, or it cannot lock (lock_problem() says why)
  kAcquiring = 1,  ///< correcting, not yet within the margin
  kLocked = 2,
};
const char* to_string(LockState s) noexcept;

enum class LockProblem : std::uint8_t {
  kNone,
  kNoTiming,  ///< the slave sends no waits (protocol 1.4 or older)
  /// A deadband is on: the slave times only a tick that applies a new frame (few, with the master's) and
  /// sends it only on a sample (few, with its own; a keep-alive carries no wait)
  kSparseTiming,
  kTooNoisy,  ///< the arrivals jitter by more than a quarter period, or it did not settle within
              ///< kAcquireLimit
};
const char* to_string(LockProblem p) noexcept;

/// How a real-time trial's phase lock did, for its summary.
struct PhaseReport {
  bool enabled = false;  ///< loop_phase: lock
  LockState state = LockState::kFree;
  LockProblem problem = LockProblem::kNone;
  LatencyHistogram error_ns;  ///< |phase error| of each wait measured while locked
  double margin_ns = 0;
  double slave_clock_ppm = 0;
  std::uint64_t misses = 0;
  std::uint64_t locks = 0;
  /// "phase locked (error p50 … us, p99 … us, margin … us, slave clock +… ppm, … misses)", or why not.
  [[nodiscard]] std::string text() const;
};

class PhaseLock {
 public:
  static constexpr double kMinMarginNs = 15'000;  ///< the least margin kept [ns]: a few wake-ups' worth
  static constexpr double kJitterMargins = 4.0;   ///< margin = kMinMarginNs + this × the mean |phase error|
  static constexpr double kProportional = 0.2;    ///< of the phase error, corrected per sample
  static constexpr double kIntegral = 0.001;      ///< of the phase error, added to the rate estimate
  static constexpr std::uint64_t kAcquireLimit = 3000;  ///< samples allowed to acquire before giving up
  static constexpr std::uint64_t kRetryAfter = 5000;    ///< samples free-running before trying again
  static constexpr std::uint64_t kNoTimingAfter = 500;  ///< feedbacks without a wait that mean "none sent"

  /// window_ns: how long before its tick the slave steps a demand on arrival (its Welcome's demand_window_s).
  /// Within it an early demand costs no delay, so the margin is then at least half the window: the tail of
  /// late arrivals, not the delay, decides it.
  explicit PhaseLock(std::uint64_t period_ns, std::uint64_t window_ns = 0);

  /// A fresh feedback's wait [ns] for the demand sent at sent_ns (the master's clock; its echo timestamp),
  /// seen at now_ns. Returns the shift to add to the master's next deadline [ns]
  /// (FixedRateLoop::shift_phase).
  std::int64_t observe(std::uint32_t wait_ns, std::uint64_t sent_ns, std::uint64_t now_ns) noexcept;
  /// A fresh feedback that carries no wait.
  void observe_without_wait() noexcept;
  /// A deadband runs on this link: waits missing then mean a sparse stream, not an old slave (the reason
  /// the report gives).
  void set_deadbanded(bool on) noexcept { deadbanded_ = on; }
  /// After a reconnect the slave's tick may be anywhere: acquire again from the next wait.
  void restart() noexcept;

  [[nodiscard]] LockState state() const noexcept { return state_; }
  [[nodiscard]] LockProblem problem() const noexcept { return problem_; }
  /// [ns] the latest wait's distance from its target, after the shifts in flight (+: arrived early by this).
  [[nodiscard]] double phase_error_ns() const noexcept { return error_ns_; }
  [[nodiscard]] double margin_ns() const noexcept { return margin_ns_; }
  /// [ppm] how much faster the slave's clock runs than the master's, as the integral has learnt it.
  [[nodiscard]] double slave_clock_ppm() const noexcept { return -mean_shift_ns_ / period_ns_ * 1e6; }
  /// Locked demands that still arrived after the tick they were aimed at (they waited a whole period).
  [[nodiscard]] std::uint64_t misses() const noexcept { return misses_; }
  /// Times the lock was gained.
  [[nodiscard]] std::uint64_t locks() const noexcept { return locks_; }
  /// All of the above for a trial's summary; `enabled`: the trial ran with loop_phase: lock.
  [[nodiscard]] PhaseReport report(bool enabled) const;

 private:
  /// The shifts issued since sent_ns took effect later, so that demand did not see them [ns].
  [[nodiscard]] double in_flight_since(std::uint64_t sent_ns) const noexcept;
  std::int64_t issue(double shift_ns, std::uint64_t now_ns) noexcept;
  [[nodiscard]] double wrap(double ns) const noexcept;
  void give_up(LockProblem why) noexcept;

  double period_ns_;
  double window_margin_ns_;  // half the slave's window: the least margin when early demands cost nothing
  LockState state_ = LockState::kFree;
  LockProblem problem_ = LockProblem::kNone;
  double margin_ns_ = 2 * kMinMarginNs;
  double error_ns_ = 0;
  double mean_abs_error_ns_ = 0;  // EWMA, for the margin
  double lock_error_ns_ = 0;      // faster EWMA of |error|, for the lock's state
  double rate_ns_ = 0;            // the integral: ns per period the master's deadline moves by itself
  double mean_shift_ns_ = 0;      // slow EWMA of the shifts issued while tracking
  std::uint64_t samples_ = 0;     // since acquiring began
  std::uint64_t free_samples_ = 0;
  std::uint64_t without_wait_ = 0;
  bool deadbanded_ = false;
  std::uint64_t misses_ = 0;
  std::uint64_t locks_ = 0;
  LatencyHistogram locked_error_ns_;   // |phase error| of each wait measured while locked
  std::uint64_t settle_after_ns_ = 0;  // after a jump, waits of demands sent before this are old news

  struct Shift {
    std::uint64_t effective_ns;  // demands sent from this time on were moved by it
    double ns;
  };
  static constexpr std::size_t kInFlight = 1024;  // covers round trips up to 1024 periods
  std::array<Shift, kInFlight> shifts_{};
  std::size_t shift_head_ = 0, shift_count_ = 0;
};

}  // namespace forcelink::master
