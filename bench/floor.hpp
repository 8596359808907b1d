#pragma once
// The machine's own floor: what any protocol on this box pays at least.
#include <atomic>
#include <thread>
#include <vector>

#include "bench_util.hpp"

namespace forcelink::bench {

/// A bare blocking-socket ping-pong over loopback with TCP_NODELAY: `request` bytes out, `reply` bytes back,
/// against an echo thread doing nothing else. Round-trip distribution and round trips per second.
json bare_ping_pong(std::size_t request, std::size_t reply, double seconds);

/// A bare 1 kHz clock_nanosleep(TIMER_ABSTIME) loop doing nothing: lateness of each tick against its
/// deadline. priority > 0: SCHED_FIFO at that priority, if the system allows it.
json bare_loop(double rate_hz, double seconds, int priority = 0);

/// While it lives, one spinning thread per core at the lowest priority (nice 19) keeps every core from
/// going idle; any thread that wakes pre-empts them. It measures what waking an idle core costs: on a
/// virtual machine, a halted virtual CPU is woken through the hypervisor, on every leg of a round trip.
class CoresAwake {
 public:
  CoresAwake();
  ~CoresAwake();
  CoresAwake(const CoresAwake&) = delete;
  CoresAwake& operator=(const CoresAwake&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> spinners_;
};

}  // namespace forcelink::bench
