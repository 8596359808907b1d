#include "common/rt/fixed_rate_loop.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>

#include <ctime>
#include <utility>

#include "common/rt/clock.hpp"

namespace forcelink {

FixedRateLoop::FixedRateLoop(double rate_hz, Tick tick, int priority)
    : period_ns_(period_ns_of(rate_hz)), tick_(std::move(tick)), priority_(priority) {}

FixedRateLoop::~FixedRateLoop() {
  stop();
}

void FixedRateLoop::start() {
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] { run(); });
}

void FixedRateLoop::stop() {
  stop_requested_.store(true, std::memory_order_release);
  join();
}

void FixedRateLoop::join() {
  if (thread_.joinable()) thread_.join();
}

void FixedRateLoop::run() {
  if (priority_ > 0) {
    sched_param p{};
    p.sched_priority = priority_;
    priority_applied_.store(pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0,
                            std::memory_order_release);
  }
  // A normal thread's sleeps end up to 50 µs late by design (the kernel's timer slack, which lets it batch
  // wake-ups); a control loop wants its deadline. SCHED_FIFO threads have no slack anyway.
  ::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  const double period_s = static_cast<double>(period_ns_) * 1e-9;
  std::uint64_t deadline = monotonic_ns() + period_ns_;
  std::uint64_t k = 0;  // the deadline's index
  for (std::uint64_t n = 1; !stop_requested_.load(std::memory_order_acquire); ++n) {
    deadline_ns_.store(deadline, std::memory_order_release);
    sleep_until_ns(deadline);
    const std::uint64_t woke = monotonic_ns();
    const std::uint64_t late = woke > deadline ? woke - deadline : 0;
    lateness_.add(late);
    if (late > period_ns_ / 2) late_.fetch_add(1, std::memory_order_relaxed);
    if (const std::uint64_t behind = late / period_ns_; behind > 0) {
      // Woke whole periods late (a paused process, a stolen core): this tick is the one now due.
      missed_.fetch_add(behind, std::memory_order_relaxed);
      k += behind;
      deadline += behind * period_ns_;
      deadline_ns_.store(deadline, std::memory_order_release);
    }
    ticks_.store(n, std::memory_order_relaxed);
    if (tick_(k, period_s) == TickResult::kFinished) break;
    deadline = static_cast<std::uint64_t>(static_cast<std::int64_t>(deadline) + std::exchange(shift_ns_, 0));
    const std::uint64_t next = next_deadline(deadline, period_ns_, monotonic_ns());
    const std::uint64_t advanced = (next - deadline) / period_ns_;
    if (advanced > 1) missed_.fetch_add(advanced - 1, std::memory_order_relaxed);
    k += advanced;
    deadline = next;
  }
  running_.store(false, std::memory_order_release);
}

}  // namespace forcelink
