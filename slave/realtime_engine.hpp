#pragma once
// The slave's real-time side: its own thread stepping the shared environment at a fixed rate, the latest
// demand in and the latest feedback out through lock-free mailboxes; the network thread is woken for each new
// feedback through a LoopWakeup.
//
// A model's step may come forward to the demand: one that arrives within demand_window_us before the tick
// is stepped at once, on the network thread, and the tick then finds its period stepped. The master's phase
// lock aims its demands a margin before the tick (master/phase_lock.hpp); without this the demand would sit
// out that margin, which is pure delay. Steps stay one per period of the slave's clock, each at most the
// window early. A hardware slave samples on its clock alone. The step mutex is held for one step (about a
// microsecond for the models); the loop's tick waits on it only when it comes during an early step.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>

#include <boost/asio.hpp>

#include "common/net/frame_connection.hpp"
#include "common/rt/fixed_rate_loop.hpp"
#include "common/rt/latest_value.hpp"
#include "common/rt/loop_wakeup.hpp"
#include "protocol/messages.hpp"
#include "slave/slave_config.hpp"
#include "slave/slave_core.hpp"

namespace forcelink::slave {

class RealtimeEngine {
 public:
  using FeedbackHandler = std::function<void(const protocol::EnvFeedback&)>;

  /// on_feedback runs on the io_context's thread, once per loop tick (or fewer, if the thread lags:
  /// then the newest feedback wins).
  RealtimeEngine(boost::asio::io_context& io, const SlaveConfig& config, FeedbackHandler on_feedback);
  /// With an environment of the caller's (a hardware slave, or a test's instrumented model).
  RealtimeEngine(boost::asio::io_context& io, const SlaveConfig& config,
                 std::unique_ptr<Environment> environment, FeedbackHandler on_feedback);
  ~RealtimeEngine();

  void start();
  /// Stops the loop and closes the wake-up. Call it on the io_context's thread, or once that thread is done.
  void stop();

  // Network thread only.
  /// queued_ns: how long the demand waited on its way beyond the fastest one (OneWayDelay); it counts
  /// toward the demand's age, which the watchdog judges.
  void set_demand(const protocol::ForceDemand& demand, std::uint32_t sequence, std::uint64_t timestamp_ns,
                  std::uint64_t queued_ns = 0);
  void controller_left();
  /// The realtime controller's connection: each tick writes its feedback onto it from the loop's thread,
  /// before the observers' go to the network thread (FrameConnection::send_direct). nullptr: none. Returns
  /// once no tick uses the previous one.
  void set_direct_controller(std::shared_ptr<FrameConnection> connection);
  /// While false the loop keeps stepping but publishes nothing (a lockstep controller feeds the observers).
  void set_publishing(bool on) { publishing_.store(on, std::memory_order_release); }

  [[nodiscard]] std::uint64_t watchdog_trips() const { return trips_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t period_ns() const { return period_ns_; }
  /// [ns] how long before its tick a demand is stepped on arrival (0: never; always 0 for hardware).
  [[nodiscard]] std::uint64_t demand_window_ns() const { return window_ns_; }
  [[nodiscard]] const FixedRateLoop& loop() const { return loop_; }
  /// The environment the loop steps (its name and parameters are fixed: safe to read from any thread).
  [[nodiscard]] const Environment& environment() const { return core_.environment(); }
  /// What a lockstep controller steps (network thread): a fresh copy of the environment, or, for hardware,
  /// the loop's own, lent. While the lease lasts the loop does not step it — unless the borrower leaves it
  /// unstepped for longer than the watchdog: then the loop steps it at zero demand (0 V), as it would for a
  /// silent realtime controller. Dropping the lease gives it back. One lease at a time.
  [[nodiscard]] std::unique_ptr<Environment> lockstep_environment();
  /// Network thread, before the process stops (SIGTSTP): a hardware environment to 0 V with its amplifier
  /// disabled, and neither the loop nor a borrower steps it until resume(), which enables it again (at 0 V
  /// until the next step; a demand that waited out the stop is stale and zeroed). Nothing for a model.
  void suspend();
  void resume();

 private:
  struct DemandSample {
    protocol::ForceDemand demand;
    std::uint32_t sequence = 0;
    std::uint64_t timestamp_ns = 0;
    std::uint64_t received_ns = 0;
    std::uint64_t queued_ns = 0;
    bool controller_present = false;
  };

  TickResult tick() noexcept;
  /// One step with demand d; tick_ns: the time of the tick it stands for (the feedback reports the demand's
  /// wait until then). Under step_mutex_.
  void step(const DemandSample& d, std::uint64_t tick_ns) noexcept;
  /// True when the loop must leave a lent hardware environment to its borrower this tick.
  bool lent_out(std::unique_lock<std::mutex>& hold) noexcept;

  /// The lease of a hardware environment, shared with the borrower (which may outlive the engine).
  struct Lease {
    std::mutex stepping;  ///< held by whoever steps the hardware: the loop, or the borrower
    std::atomic<bool> lent{false};
    std::atomic<std::uint64_t> last_step_ns{0};
  };
  class Borrowed;

  SlaveCore core_;
  std::shared_ptr<Lease> lease_;  ///< a hardware environment's lease; null for a model (lockstep gets a copy)
  std::unique_lock<std::mutex> suspended_;  ///< the lease's lock, held from suspend() to resume()
  std::uint64_t period_ns_;
  std::uint64_t watchdog_ns_;
  FeedbackHandler on_feedback_;
  LatestValue<DemandSample> demand_box_;
  LatestValue<protocol::EnvFeedback> feedback_box_;
  DirectSlot direct_;  // the realtime controller's connection, written from the loop
  LoopWakeup wakeup_;
  std::atomic<bool> publishing_{true};
  std::atomic<std::uint64_t> trips_{0};
  std::uint64_t window_ns_;                // 0: every step at its tick
  double period_s_;                        // the model's dt [s]
  std::mutex step_mutex_;                  // the tick, and a step brought forward on the network thread
  std::uint64_t stepped_due_ = 0;          // under step_mutex_: the deadline whose period is stepped
  bool was_zeroed_ = true;                 // under step_mutex_
  std::uint64_t applied_received_ns_ = 0;  // under step_mutex_: the arrival of the demand last applied
  FixedRateLoop loop_;
};

}  // namespace forcelink::slave
