#pragma once
// The real-time loop: one thread, absolute deadlines on CLOCK_MONOTONIC (no drift: tick k is due at
// start + k·period whatever the previous tick took), a callback command = f(tick, period) that returns
// whether to go on. No lock, no allocation and no exception on the loop's path; lateness goes into a
// preallocated histogram.
#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>

#include "common/rt/latency_histogram.hpp"

namespace forcelink {

enum class TickResult { kContinue, kFinished };

class FixedRateLoop {
 public:
  /// tick(k, period_s) is called once per period on the loop's own thread. k is the index of the deadline
  /// the tick was due at (its time is k·period from the start): when the loop falls behind, missed deadlines
  /// are skipped, so k jumps by more than one and k·period stays the true time.
  using Tick = std::function<TickResult(std::uint64_t tick, double period_s)>;

  /// priority > 0 asks for SCHED_FIFO at that priority (1–99) for the loop's thread; if the system refuses,
  /// the loop runs at normal priority and priority_applied() says so.
  FixedRateLoop(double rate_hz, Tick tick, int priority = 0);
  ~FixedRateLoop();
  FixedRateLoop(const FixedRateLoop&) = delete;
  FixedRateLoop& operator=(const FixedRateLoop&) = delete;

  void start();
  /// Moves every later deadline by `ns` (negative: earlier): a phase lock's correction (master/phase_lock).
  /// Loop thread only, from the tick. k keeps counting periods, so k·period is then the time of the clock
  /// the loop follows (the slave's), not of its own.
  void shift_phase(std::int64_t ns) noexcept { shift_ns_ += ns; }
  /// Asks the loop to end after the current tick and joins it. Idempotent.
  void stop();
  /// Blocks until the callback has returned kFinished or stop() was called.
  void join();

  [[nodiscard]] bool priority_applied() const { return priority_applied_.load(std::memory_order_acquire); }
  [[nodiscard]] bool running() const { return running_.load(std::memory_order_acquire); }
  [[nodiscard]] std::uint64_t ticks() const { return ticks_.load(std::memory_order_relaxed); }
  /// Deadlines skipped because the loop was behind (no tick ran for them).
  [[nodiscard]] std::uint64_t missed_ticks() const { return missed_.load(std::memory_order_relaxed); }
  /// Ticks that woke more than half a period after their deadline.
  [[nodiscard]] std::uint64_t late_ticks() const { return late_.load(std::memory_order_relaxed); }
  /// [ns, CLOCK_MONOTONIC] the deadline the loop waits for, or, from within a tick, the one it is running
  /// (0 before the first). Any thread: a demand that arrives just before the slave's tick steps it at once
  /// (slave/realtime_engine).
  [[nodiscard]] std::uint64_t deadline_ns() const { return deadline_ns_.load(std::memory_order_acquire); }
  /// Wake-up lateness per tick [ns]; read it after join().
  [[nodiscard]] const LatencyHistogram& lateness() const { return lateness_; }

 private:
  void run();

  std::uint64_t period_ns_;
  Tick tick_;
  int priority_;
  std::atomic<bool> priority_applied_{false};
  std::thread thread_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> ticks_{0};
  std::atomic<std::uint64_t> late_{0};
  std::atomic<std::uint64_t> missed_{0};
  std::atomic<std::uint64_t> deadline_ns_{0};
  LatencyHistogram lateness_;
  std::int64_t shift_ns_ = 0;  // loop thread only
};

}  // namespace forcelink
