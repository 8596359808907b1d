#include "kernel_counts.hpp"

#include <linux/perf_event.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <fstream>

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

int open_counter(std::uint32_t type, std::uint64_t config, bool inherit) {
  perf_event_attr attr{};
  attr.size = sizeof attr;
  attr.type = type;
  attr.config = config;
  attr.inherit = inherit ? 1 : 0;  // threads started later count into this counter, read live
  attr.exclude_hv = 1;
  return static_cast<int>(::syscall(SYS_perf_event_open, &attr, 0 /* this thread */, -1, -1, 0));
}

}  // namespace

KernelCounts::KernelCounts() {
  const long syscalls = syscall_tracepoint_id();
  if (syscalls < 0) return;
  const std::pair<std::uint32_t, std::uint64_t> what[kCounters] = {
      {PERF_TYPE_TRACEPOINT, static_cast<std::uint64_t>(syscalls)},
      {PERF_TYPE_SOFTWARE, PERF_COUNT_SW_CONTEXT_SWITCHES},
      {PERF_TYPE_SOFTWARE, PERF_COUNT_SW_CPU_MIGRATIONS}};
  available_ = true;
  for (int c = 0; c < kCounters; ++c) {
    own_[c] = open_counter(what[c].first, what[c].second, false);
    all_[c] = open_counter(what[c].first, what[c].second, true);
    available_ = available_ && own_[c] >= 0 && all_[c] >= 0;
  }
}

KernelCounts::~KernelCounts() {
  for (int c = 0; c < kCounters; ++c) {
    if (own_[c] >= 0) ::close(own_[c]);
    if (all_[c] >= 0) ::close(all_[c]);
  }
}

std::uint64_t KernelCounts::read(int fd) const noexcept {
  std::uint64_t value = 0;
  return fd >= 0 && ::read(fd, &value, sizeof value) == sizeof value ? value : 0;
}

void KernelCounts::start() noexcept {
  for (int c = 0; c < kCounters; ++c) own_start_[c] = read(own_[c]), all_start_[c] = read(all_[c]);
  running_ = true;
}

void KernelCounts::stop() noexcept {
  if (!running_) return;
  for (int c = 0; c < kCounters; ++c)
    own_sum_[c] += read(own_[c]) - own_start_[c], all_sum_[c] += read(all_[c]) - all_start_[c];
  running_ = false;
}

json KernelCounts::per_round_trip(std::uint64_t round_trips, const char* caller_side,
                                  const char* other_side) const {
  if (!available_) return {{"skipped", "perf events refused (perf_event_open; root or perf_event_paranoid)"}};
  std::uint64_t own[kCounters], all[kCounters];
  for (int c = 0; c < kCounters; ++c) {
    own[c] = own_sum_[c] + (running_ ? read(own_[c]) - own_start_[c] : 0);
    all[c] = all_sum_[c] + (running_ ? read(all_[c]) - all_start_[c] : 0);
  }
  json caller, other;
  const double n = static_cast<double>(std::max<std::uint64_t>(round_trips, 1));
  for (int c = 0; c < kCounters; ++c) {
    const std::uint64_t mine = own[c], everyone = all[c];
    caller[kNames[c]] = static_cast<double>(mine) / n;
    other[kNames[c]] = static_cast<double>(everyone > mine ? everyone - mine : 0) / n;
  }
  return {{caller_side, caller}, {other_side, other}, {"round_trips", round_trips}};
}

}  // namespace forcelink::bench
