#include "master/trial/recorder.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>

#include <spdlog/spdlog.h>

#include "common/error.hpp"
#include "common/rt/clock.hpp"

namespace forcelink::master {

namespace {
constexpr std::uint64_t kFlushEveryNs = 100'000'000;  // at most 100 ms of rows unflushed
}

Recorder::Recorder(const std::string& path, bool realtime)
    : path_(path), realtime_(realtime), ring_(1 << 15) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw DataError(path + ": cannot open for recording: " + std::strerror(errno));
  std::fprintf(file_, "%s\n", kTrialCsvHeader.data());
  writer_ = std::thread([this] { run(); });
}

Recorder::~Recorder() {
  close();
}

void Recorder::push(const TrialRow& row) noexcept {
  if (failed_.load(std::memory_order_relaxed)) return;
  while (!ring_.push(row)) {
    if (realtime_) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    std::this_thread::yield();
  }
}

void Recorder::fail(const char* what) {
  if (failed_.exchange(true)) return;
  spdlog::error("recording to {} stopped: {}: {}; the trial goes on unrecorded", path_, what,
                std::strerror(errno));
}

void Recorder::run() {
  TrialRow row;
  std::uint64_t last_flush = monotonic_ns();
  for (;;) {
    const bool stopping = stop_.load(std::memory_order_acquire);
    bool any = false;
    while (ring_.pop(row)) {
      any = true;
      if (failed_.load(std::memory_order_relaxed)) continue;  // drain, so a waiting producer is released
      if (write_trial_row(file_, row) < 0)
        fail("write failed");
      else
        written_.fetch_add(1, std::memory_order_relaxed);
    }
    const std::uint64_t now = monotonic_ns();
    if (!failed_ && now - last_flush >= kFlushEveryNs) {
      if (std::fflush(file_) != 0) fail("flush failed");
      last_flush = now;
    }
    if (stopping && ring_.empty()) break;
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void Recorder::close(std::string_view ended_by) {
  if (!file_) return;
  stop_.store(true, std::memory_order_release);
  if (writer_.joinable()) writer_.join();
  if (!ended_by.empty() && !failed_ &&
      std::fprintf(file_, "%s%.*s\n", kEndedByPrefix.data(), static_cast<int>(ended_by.size()),
                   ended_by.data()) < 0)
    fail("write failed");
  if (std::fflush(file_) != 0 && !failed_) fail("flush failed");
  std::fclose(file_);
  file_ = nullptr;
}

}  // namespace forcelink::master
