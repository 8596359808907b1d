#pragma once
// The trial recording (--record FILE.csv): the control loop hands each tick's row to a ring buffer, and a
// writer thread of its own turns rows into CSV and flushes at least every 100 ms, so a crash loses at most
// that much and the loop never touches the disk. A write error (a full disk) stops the recording, says so,
// and leaves the loop — and the operator — untouched.
#include <atomic>
#include <cstdio>
#include <string>
#include <thread>

#include "common/rt/spsc_ring.hpp"
#include "common/trial/trial_row.hpp"

namespace forcelink::master {

class Recorder final : public RowSink {
 public:
  /// realtime: a full ring drops the row (and counts it) instead of ever blocking the loop; otherwise
  /// (lockstep) push waits for room, so a replay's recording is always complete. Throws DataError if the file
  /// won't open.
  Recorder(const std::string& path, bool realtime);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void push(const TrialRow& row) noexcept override;
  /// Writes what is left and, when the trial's end is known, the last line "# ended_by: REASON"
  /// (analysis/recording.hpp); flushes and closes. Idempotent.
  void close(std::string_view ended_by = {});

  [[nodiscard]] std::uint64_t dropped() const override { return dropped_.load(); }
  [[nodiscard]] std::uint64_t written() const { return written_.load(); }
  [[nodiscard]] bool failed() const { return failed_.load(); }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  void run();
  void fail(const char* what);

  std::string path_;
  bool realtime_;
  std::FILE* file_ = nullptr;
  SpscRing<TrialRow> ring_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> written_{0};
  std::thread writer_;
};

}  // namespace forcelink::master
