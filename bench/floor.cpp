#include "floor.hpp"
#include "kernel_counts.hpp"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <thread>
#include <vector>

#include <pthread.h>
#include <sched.h>

#include <ctime>

namespace forcelink::bench {
namespace {

bool read_full(int fd, std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r <= 0) return false;
    p += r, n -= static_cast<std::size_t>(r);
  }
  return true;
}
bool write_full(int fd, const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t r = ::write(fd, p, n);
    if (r <= 0) return false;
    p += r, n -= static_cast<std::size_t>(r);
  }
  return true;
}
void no_delay(int fd) {
  int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

}  // namespace

json bare_ping_pong(std::size_t request, std::size_t reply, double seconds) {
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(listener, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  ::listen(listener, 1);
  socklen_t len = sizeof addr;
  ::getsockname(listener, reinterpret_cast<sockaddr*>(&addr), &len);

  KernelCounts counts;  // before the echo thread: it is counted as the echo's side
  std::thread echo([&] {
    const int fd = ::accept(listener, nullptr, nullptr);
    no_delay(fd);
    std::vector<std::uint8_t> in(request), out(reply, 0x5A);
    while (read_full(fd, in.data(), in.size()) && write_full(fd, out.data(), out.size())) {
    }
    ::close(fd);
  });
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  no_delay(fd);
  std::vector<std::uint8_t> out(request, 0xA5), in(reply);
  LatencyHistogram rtt;
  const std::uint64_t start = monotonic_ns();
  for (Deadline d(seconds); !d.passed();) {
    const std::uint64_t t0 = monotonic_ns();
    write_full(fd, out.data(), out.size());
    read_full(fd, in.data(), in.size());
    rtt.add(monotonic_ns() - t0);
  }
  const double elapsed = static_cast<double>(monotonic_ns() - start) * 1e-9;
  counts.start();  // the counted pass, after the timed one (counting slows system calls)
  for (std::uint64_t k = 0; k < kCountedRoundTrips; ++k) {
    write_full(fd, out.data(), out.size());
    read_full(fd, in.data(), in.size());
  }
  counts.stop();
  counts.count_idle();
  const json kernel = counts.per_round_trip(kCountedRoundTrips, "client", "echo");
  ::shutdown(fd, SHUT_RDWR);
  ::close(fd);
  echo.join();
  ::close(listener);
  json j = distribution_us(rtt);
  j["round_trips_per_s"] = static_cast<double>(rtt.count()) / elapsed;
  j["kernel_counts"] = kernel;
  j["request_bytes"] = request;
  j["reply_bytes"] = reply;
  return j;
}

json bare_loop(double rate_hz, double seconds, int priority) {
  // Deliberately not FixedRateLoop: the baseline is the kernel's timer and nothing of ours.
  const auto period = period_ns_of(rate_hz);
  const auto ticks = static_cast<std::uint64_t>(rate_hz * seconds);
  LatencyHistogram lateness;
  std::uint64_t late = 0;
  std::thread t([&] {
    if (priority > 0) {
      sched_param p{};
      p.sched_priority = priority;
      pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    }
    std::uint64_t deadline = monotonic_ns() + period;
    for (std::uint64_t k = 0; k < ticks; ++k) {
      sleep_until_ns(deadline);
      const std::uint64_t now = monotonic_ns();
      const std::uint64_t l = now > deadline ? now - deadline : 0;
      lateness.add(l);
      if (l > period / 2) ++late;
      // Missed deadlines are skipped, as FixedRateLoop skips them: a loop that bursts to catch up after a
      // stall would count every burst tick as late and make a baseline no real loop should follow.
      deadline = next_deadline(deadline, period, monotonic_ns());
    }
  });
  t.join();
  json j = distribution_us(lateness);
  j["late_ticks"] = late;
  return j;
}

CoresAwake::CoresAwake() {
  for (unsigned i = 0; i < std::max(1u, std::thread::hardware_concurrency()); ++i)
    spinners_.emplace_back([this] {
      ::setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), 19);  // this thread only
      while (!stop_.load(std::memory_order_relaxed)) {
      }
    });
}

CoresAwake::~CoresAwake() {
  stop_.store(true, std::memory_order_relaxed);
  for (auto& t : spinners_) t.join();
}

}  // namespace forcelink::bench
