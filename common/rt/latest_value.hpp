#pragma once
// A single-writer, single-reader "latest value wins" mailbox: a triple buffer. The writer never waits and
// never overwrites the slot being read; the reader always gets the newest complete value. No lock, no
// allocation, no data race (each slot is owned by exactly one side at a time), so it is safe between the
// real-time loop and the network thread.
#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace forcelink {

template <class T>
class LatestValue {
  static_assert(std::is_trivially_copyable_v<T>, "the mailbox copies values; keep them plain");

 public:
  explicit LatestValue(const T& initial = T{}) { slots_.fill(initial); }

  /// Writer side: publish a new value.
  void publish(const T& value) noexcept {
    slots_[write_] = value;
    const std::uint8_t old =
        middle_.exchange(static_cast<std::uint8_t>(write_ | kFresh), std::memory_order_acq_rel);
    write_ = old & kIndex;
  }

  /// Reader side: the newest value; `fresh` tells whether it was published since the last read.
  const T& read(bool* fresh = nullptr) noexcept {
    const bool is_fresh = (middle_.load(std::memory_order_relaxed) & kFresh) != 0;
    if (is_fresh) {
      const std::uint8_t old = middle_.exchange(read_, std::memory_order_acq_rel);
      read_ = old & kIndex;
    }
    if (fresh) *fresh = is_fresh;
    return slots_[read_];
  }

 private:
  static constexpr std::uint8_t kIndex = 0x03;
  static constexpr std::uint8_t kFresh = 0x04;

  std::array<T, 3> slots_{};
  std::uint8_t write_ = 0;               // owned by the writer
  std::atomic<std::uint8_t> middle_{1};  // the slot in between, plus the fresh bit
  std::uint8_t read_ = 2;                // owned by the reader
};

}  // namespace forcelink
