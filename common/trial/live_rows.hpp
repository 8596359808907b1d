#pragma once
// The master's newest tick for a screen beside the loop (forcelink-master --view): a RowSink that hands
// every row on to the recording (if any) and publishes it into a latest-value slot. The loop pays one copy
// of a row a tick — no lock, no allocation, no wait — and the reader (one thread) takes the newest.
#include <atomic>
#include <cstdint>

#include "common/rt/latest_value.hpp"
#include "common/trial/trial_row.hpp"

namespace forcelink {

class LiveRows : public RowSink {
 public:
  explicit LiveRows(RowSink* next = nullptr) : next_(next) {}
  void push(const TrialRow& row) noexcept override {
    if (next_) next_->push(row);
    latest_.publish(row);
    rows_.fetch_add(1, std::memory_order_release);
  }
  [[nodiscard]] std::uint64_t dropped() const override { return next_ ? next_->dropped() : 0; }

  /// Rows pushed so far (any thread).
  [[nodiscard]] std::uint64_t rows() const noexcept { return rows_.load(std::memory_order_acquire); }
  /// The newest row; one reading thread only.
  const TrialRow& latest() noexcept { return latest_.read(); }

 private:
  RowSink* next_;
  LatestValue<TrialRow> latest_;
  std::atomic<std::uint64_t> rows_{0};
};

}  // namespace forcelink
