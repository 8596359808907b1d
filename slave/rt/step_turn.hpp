#pragma once
// Whose turn it is to step the shared environment: the loop's tick, or the network thread bringing a step
// forward to a demand that came in the window before the tick (slave/rt/realtime_engine.hpp) — never both
// at once, and the loop never waits. The network thread waits its turn (a model's step takes about a
// microsecond); the loop, finding the network thread stepping, hands its own step over (the step's inputs,
// T) and goes on: the network thread takes that step as soon as its own is done, so each period still gets
// its one step, in order. One atomic word and one slot, no lock (ros2_control's realtime buffers hand values
// over so; here it is a step).
//
// The one case the hand-over cannot serve: the network thread still holds the turn, with the step handed
// over a period ago not yet taken (it was preempted for a whole period). The loop then skips its step and
// counts it (skipped()) rather than wait.
#include <atomic>
#include <cstdint>
#include <thread>
#include <type_traits>

namespace forcelink::slave {

template <class T>
class StepTurn {
  static_assert(std::is_trivially_copyable_v<T>, "the hand-over copies the step's inputs; keep them plain");

 public:
  enum class Loop { kOwnTurn, kHandedOver, kSkipped };

  /// The loop: kOwnTurn — it steps, then give_back(); kHandedOver — the holder takes `step` for it;
  /// kSkipped — neither (the holder has one of the loop's steps still to take).
  Loop take_or_hand_over(const T& step) noexcept {
    for (;;) {
      std::uint8_t seen = kFree;
      if (state_.compare_exchange_strong(seen, kTaken, std::memory_order_acquire, std::memory_order_acquire))
        return Loop::kOwnTurn;
      if (seen == kTakenWithStep) {
        skipped_.fetch_add(1, std::memory_order_relaxed);
        return Loop::kSkipped;
      }
      // kTaken: nobody reads the slot until it is marked (release: the holder reads it whole).
      handed_ = step;
      if (state_.compare_exchange_strong(seen, kTakenWithStep, std::memory_order_release,
                                         std::memory_order_acquire))
        return Loop::kHandedOver;
      // Given back meanwhile: take it, next round.
    }
  }
  /// The network thread: waits for the loop's step in flight, if any.
  void take() noexcept {
    for (std::uint8_t seen = kFree; !state_.compare_exchange_weak(seen, kTaken, std::memory_order_acquire,
                                                                  std::memory_order_relaxed);
         seen = kFree)
      std::this_thread::yield();
  }
  /// The holder gives the turn back, unless the loop handed a step over meanwhile: then `step_for_loop`
  /// receives it, the turn stays the holder's, and it takes that step and calls give_back() again.
  [[nodiscard]] bool give_back(T& step_for_loop) noexcept {
    std::uint8_t seen = kTaken;
    if (state_.compare_exchange_strong(seen, kFree, std::memory_order_release, std::memory_order_acquire))
      return true;
    step_for_loop = handed_;                          // seen is kTakenWithStep: the slot is whole
    state_.store(kTaken, std::memory_order_release);  // the slot may be written again
    return false;
  }
  /// Steps the loop skipped because the holder had not yet taken the one handed over before.
  [[nodiscard]] std::uint64_t skipped() const noexcept { return skipped_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint8_t kFree = 0, kTaken = 1, kTakenWithStep = 2;
  std::atomic<std::uint8_t> state_{kFree};
  T handed_{};
  std::atomic<std::uint64_t> skipped_{0};
};

}  // namespace forcelink::slave
