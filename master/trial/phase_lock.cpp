#include "master/trial/phase_lock.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace forcelink::master {

const char* to_string(LockState s) noexcept {
  switch (s) {
    case LockState::kFree:
      return "free running";
    case LockState::kAcquiring:
      return "acquiring";
    case LockState::kLocked:
      return "locked";
  }
  return "?";
}

const char* to_string(LockProblem p) noexcept {
  switch (p) {
    case LockProblem::kNone:
      return "";
    case LockProblem::kNoTiming:
      return "the slave reports no tick timing (protocol 1.4 or older)";
    case LockProblem::kSparseTiming:
      return "the deadband leaves too few timed demands (the slave times a tick that applies a new frame, "
             "and sends the wait only with a sample; keep-alives carry none)";
    case LockProblem::kTooNoisy:
      return "the phase did not settle within the margin (arrivals jitter too much)";
  }
  return "?";
}

std::string PhaseReport::text() const {
  if (!enabled) return "phase free running (loop_phase: free)";
  char buf[256];
  if (state == LockState::kFree && locks == 0) {
    std::snprintf(buf, sizeof buf, "phase free running: %s",
                  problem == LockProblem::kNone ? "no wait measured yet" : to_string(problem));
    return buf;
  }
  std::snprintf(
      buf, sizeof buf,
      "phase %s (error p50 %.1f us p99 %.1f us, margin %.1f us, slave clock %+.1f ppm, %llu misses, "
      "locked %llu times)",
      to_string(state), static_cast<double>(error_ns.quantile(0.5)) * 1e-3,
      static_cast<double>(error_ns.quantile(0.99)) * 1e-3, margin_ns * 1e-3, slave_clock_ppm,
      static_cast<unsigned long long>(misses), static_cast<unsigned long long>(locks));
  return buf;
}

PhaseReport PhaseLock::report(bool enabled) const {
  return {enabled, state_, problem_, locked_error_ns_, margin_ns_, slave_clock_ppm(), misses_, locks_};
}

PhaseLock::PhaseLock(std::uint64_t period_ns, std::uint64_t window_ns)
    : period_ns_(static_cast<double>(period_ns)),
      window_margin_ns_(std::min(static_cast<double>(window_ns) / 2, period_ns_ / 4)),
      margin_ns_(std::max(2 * kMinMarginNs, window_margin_ns_)) {}

double PhaseLock::wrap(double ns) const noexcept {
  return ns - period_ns_ * std::floor((ns + period_ns_ / 2) / period_ns_);
}

double PhaseLock::in_flight_since(std::uint64_t sent_ns) const noexcept {
  double sum = 0;
  for (std::size_t i = 0; i < shift_count_; ++i) {
    const Shift& s = shifts_[(shift_head_ + kInFlight - 1 - i) % kInFlight];  // newest first
    if (s.effective_ns <= sent_ns) break;
    sum += s.ns;
  }
  return sum;
}

std::int64_t PhaseLock::issue(double shift_ns, std::uint64_t now_ns) noexcept {
  const auto whole = static_cast<std::int64_t>(std::lround(shift_ns));
  if (whole == 0) return 0;
  // It moves the deadline after this tick's: this tick's demand (sent within half a period of now) is not
  // moved, the next one is.
  shifts_[shift_head_] = {now_ns + static_cast<std::uint64_t>(period_ns_ / 2), static_cast<double>(whole)};
  shift_head_ = (shift_head_ + 1) % kInFlight;
  shift_count_ = std::min(shift_count_ + 1, kInFlight);
  return whole;
}

void PhaseLock::give_up(LockProblem why) noexcept {
  state_ = LockState::kFree;
  problem_ = why;
  free_samples_ = 0;
  rate_ns_ = 0;
}

void PhaseLock::restart() noexcept {
  state_ = LockState::kFree;
  problem_ = LockProblem::kNone;
  rate_ns_ = 0;
  mean_shift_ns_ = 0;
  error_ns_ = 0;
  without_wait_ = 0;
  shift_count_ = 0;
}

void PhaseLock::observe_without_wait() noexcept {
  const LockProblem why = deadbanded_ ? LockProblem::kSparseTiming : LockProblem::kNoTiming;
  if (++without_wait_ >= kNoTimingAfter && problem_ != why) give_up(why);
}

std::int64_t PhaseLock::observe(std::uint32_t wait_ns, std::uint64_t sent_ns, std::uint64_t now_ns) noexcept {
  without_wait_ = 0;
  if (state_ == LockState::kFree) {
    if (problem_ == LockProblem::kTooNoisy && ++free_samples_ < kRetryAfter) return 0;
    // Acquire: jump straight to the phase this wait asks for, then ignore the waits of demands that left
    // before the jump took effect.
    state_ = LockState::kAcquiring;
    problem_ = LockProblem::kNone;
    samples_ = 0;
    lock_error_ns_ = 2 * margin_ns_;
    error_ns_ = wrap(static_cast<double>(wait_ns) - margin_ns_);
    settle_after_ns_ = now_ns + static_cast<std::uint64_t>(period_ns_ / 2);
    shift_count_ = 0;
    return issue(error_ns_, now_ns);
  }
  if (sent_ns < settle_after_ns_) return 0;
  // The wait this demand would have had under every shift issued so far; +: it arrived that much too early.
  error_ns_ = wrap(static_cast<double>(wait_ns) - in_flight_since(sent_ns) - margin_ns_);
  if (state_ == LockState::kLocked) {
    locked_error_ns_.add(static_cast<std::uint64_t>(std::fabs(error_ns_)));
    if (error_ns_ < -margin_ns_) ++misses_;  // it arrived after its tick
  }
  // One outlier (a late wake-up on either side) moves the loop by a bounded step only.
  const double e = std::clamp(error_ns_, -period_ns_ / 4, period_ns_ / 4);
  mean_abs_error_ns_ += (std::fabs(e) - mean_abs_error_ns_) / 256;
  lock_error_ns_ += (std::fabs(e) - lock_error_ns_) / 32;
  // A margin of more than a quarter period is no aim at all: the lock is not claimed then.
  const double wanted_margin = kMinMarginNs + kJitterMargins * mean_abs_error_ns_;
  const bool aimable = wanted_margin < period_ns_ / 4;
  margin_ns_ = std::max(std::min(wanted_margin, period_ns_ / 4), window_margin_ns_);
  rate_ns_ += kIntegral * e;
  ++samples_;
  if (state_ == LockState::kAcquiring) {
    if (samples_ >= 64 && aimable && lock_error_ns_ < margin_ns_) {
      state_ = LockState::kLocked;
      ++locks_;
    } else if (samples_ > kAcquireLimit) {
      give_up(LockProblem::kTooNoisy);
      return 0;
    }
  } else if (!aimable || lock_error_ns_ > 2 * margin_ns_) {
    state_ = LockState::kAcquiring;  // lost: the slave jumped, or the arrivals moved; track it in again
    samples_ = 0;
  }
  const std::int64_t shift = issue(kProportional * e + rate_ns_, now_ns);
  // What the deadlines move by on average is the clocks' rate difference; the integral alone is too
  // noisy a reading of it.
  mean_shift_ns_ += (static_cast<double>(shift) - mean_shift_ns_) / 4096;
  return shift;
}

}  // namespace forcelink::master
