#include "kernel_counts.hpp"

#include <linux/perf_event.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace forcelink::bench {
namespace {

/// The raw_syscalls:sys_enter tracepoint's id: every system call's entry, whichever it is.
long syscall_tracepoint_id() {
  for (const char* path : {"/sys/kernel/tracing/events/raw_syscalls/sys_enter/id",
                           "/sys/kernel/debug/tracing/events/raw_syscalls/sys_enter/id"}) {
    std::ifstream in(path);
    long id = -1;
    if (in >> id) return id;
  }
  return -1;
}

std::set<long> threads_now() {
  std::set<long> tids;
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec))
    tids.insert(std::stol(task.path().filename().string()));
  return tids;
}

int open_counter(long tid, std::uint32_t type, std::uint64_t config) {
  perf_event_attr attr{};
  attr.size = sizeof attr;
  attr.type = type;
  attr.config = config;
  attr.exclude_hv = 1;
  return static_cast<int>(::syscall(SYS_perf_event_open, &attr, tid, -1, -1, 0));
}

std::uint64_t read_counter(int fd) noexcept {
  std::uint64_t value = 0;
  return ::read(fd, &value, sizeof value) == sizeof value ? value : 0;
}

}  // namespace

KernelCounts::KernelCounts() : before_(threads_now()), syscall_event_(syscall_tracepoint_id()) {
  available_ = syscall_event_ >= 0;
}

KernelCounts::~KernelCounts() {
  stop();
}

void KernelCounts::start() noexcept {
  if (!available_ || !open_.empty()) return;
  const long caller = ::syscall(SYS_gettid);
  const std::pair<std::uint32_t, std::uint64_t> what[kCounters] = {
      {PERF_TYPE_TRACEPOINT, static_cast<std::uint64_t>(syscall_event_)},
      {PERF_TYPE_SOFTWARE, PERF_COUNT_SW_CONTEXT_SWITCHES},
      {PERF_TYPE_SOFTWARE, PERF_COUNT_SW_CPU_MIGRATIONS}};
  try {
    for (const long tid : threads_now()) {
      if (tid != caller && before_.count(tid) != 0) continue;
      for (int c = 0; c < kCounters; ++c) {
        const int fd = open_counter(tid, what[c].first, what[c].second);
        if (fd < 0 && errno == ESRCH && tid != caller) break;  // it ended meanwhile: nothing to count
        if (fd < 0) {
          available_ = false;
          break;
        }
        open_.push_back({fd, static_cast<Counter>(c), tid == caller, 0});
      }
    }
  } catch (const std::exception&) {
    available_ = false;  // the thread list could not be read
  }
  if (!available_) return stop();
  for (Open& o : open_) o.at_start = read_counter(o.fd);
  started_ns_ = monotonic_ns();
}

void KernelCounts::stop() noexcept {
  if (open_.empty()) return;
  last_stretch_ns_ = monotonic_ns() - started_ns_;
  measured_ns_ += last_stretch_ns_;
  for (const Open& o : open_) {
    (o.caller ? caller_ : other_)[o.counter] += read_counter(o.fd) - o.at_start;
    ::close(o.fd);
  }
  open_.clear();
}

void KernelCounts::count_idle() noexcept {
  // As long as the last measured stretch, with everything as it was (the link still open): only the round
  // trips are missing.
  const std::uint64_t caller[kCounters] = {caller_[0], caller_[1], caller_[2]};
  const std::uint64_t other[kCounters] = {other_[0], other_[1], other_[2]};
  const std::uint64_t measured = measured_ns_, last = last_stretch_ns_;
  start();
  std::this_thread::sleep_for(std::chrono::nanoseconds(last));
  stop();
  idle_ns_ += measured_ns_ - measured;
  for (int c = 0; c < kCounters; ++c) {
    other_idle_[c] += other_[c] - other[c];
    caller_[c] = caller[c], other_[c] = other[c];  // the idle stretch is not a measured one
  }
  measured_ns_ = measured;
}

json KernelCounts::per_round_trip(std::uint64_t round_trips, const char* caller_side,
                                  const char* other_side) const {
  if (!available_) return {{"skipped", "perf events refused (perf_event_open; root or perf_event_paranoid)"}};
  json caller, other;
  const double n = static_cast<double>(std::max<std::uint64_t>(round_trips, 1));
  json idle;
  for (int c = 0; c < kCounters; ++c) {
    caller[kNames[c]] = static_cast<double>(caller_[c]) / n;
    const double by_themselves = idle_ns_ == 0
                                     ? 0.0
                                     : static_cast<double>(other_idle_[c]) *
                                           static_cast<double>(measured_ns_) / static_cast<double>(idle_ns_);
    other[kNames[c]] = std::max(0.0, static_cast<double>(other_[c]) - by_themselves) / n;
    idle[kNames[c]] = by_themselves / n;
  }
  return {{caller_side, caller},
          {other_side, other},
          {std::string(other_side) + "_by_itself_taken_off", idle},
          {"round_trips", round_trips}};
}

}  // namespace forcelink::bench
