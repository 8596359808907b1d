#pragma once
// A witness of the host itself holding a core while a real-time trial runs (docs/TESTING.md, "Proof
// against a busy host"). This project's machines are 2-core virtual machines, and one of them held a
// virtual core for 101.5 ms, twice in a minute, while its guest kept both cores busy with builds (a
// SCHED_FIFO probe pinned to each core, sleeping 1 ms at a time; none over 4 ms in 40 s with the cores
// idle). Whatever ran on that core stopped, at any priority: a daemon's watchdog then trips, rightly, and a
// test asserting "no trip" has no verdict for that trial. The witness tells such a trial from a daemon that
// really went silent: one thread pinned to each core, above the daemons' priorities where the process may
// (root or CAP_SYS_NICE, as CI has; else at normal priority, where a loaded host's delays show too),
// sleeping 2 ms at a time and keeping the longest it overslept.
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace forcelink::testing {

class HostStallWitness {
 public:
  HostStallWitness() {
    const long cores = std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
    for (long core = 0; core < cores; ++core) watchers_.emplace_back([this, core] { watch(core); });
  }
  ~HostStallWitness() {
    stop_ = true;
    for (std::thread& t : watchers_) t.join();
  }
  HostStallWitness(const HostStallWitness&) = delete;
  HostStallWitness& operator=(const HostStallWitness&) = delete;

  /// The longest any core's watcher woke later than it asked, so far.
  std::chrono::microseconds longest_stall() const { return std::chrono::microseconds(longest_us_.load()); }

 private:
  static constexpr auto kNap = std::chrono::milliseconds(2);

  void watch(long core) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<int>(core), &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    const sched_param above_the_daemons{50};  // the tests' daemons run at 10 or 20
    pthread_setschedparam(pthread_self(), SCHED_FIFO, &above_the_daemons);  // refused: normal priority
    while (!stop_) {
      const auto asked = std::chrono::steady_clock::now() + kNap;
      std::this_thread::sleep_until(asked);
      const auto late =
          std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - asked);
      long long seen = longest_us_.load();
      while (late.count() > seen && !longest_us_.compare_exchange_weak(seen, late.count())) {
      }
    }
  }

  std::atomic<bool> stop_{false};
  std::atomic<long long> longest_us_{0};
  std::vector<std::thread> watchers_;
};

}  // namespace forcelink::testing
