#pragma once
// The network side of the slave's real-time loop: the FeedbackSink the engine publishes each step's feedback
// to. One path per feedback: the realtime controller's frame goes onto its socket at once, from the thread
// that stepped (DirectWriter, the fast path of docs/LATENCY.md), and the feedback goes on to the network
// thread through a lock-free mailbox and an eventfd wake-up, for the observers, the logs and — only when the
// direct write could not take it — the controller. To a controller of 1.8 or later the controller's stream
// goes through the slave's F_e deadband (docs/DATA_REDUCTION.md): a sample, a keep-alive or nothing per tick,
// decided on the stepping thread; observers get every tick regardless.
#include <atomic>
#include <functional>
#include <memory>
#include <optional>

#include <boost/asio/io_context.hpp>

#include "common/codec/deadband_messages.hpp"
#include "common/net/frame_connection.hpp"
#include "common/net/loop_wakeup.hpp"
#include "common/rt/latest_value.hpp"
#include "slave/rt/feedback_sink.hpp"

namespace forcelink::slave {

/// A step's feedback as the network thread receives it.
struct PublishedFeedback {
  protocol::EnvFeedback feedback;
  bool sent_to_controller = false;  ///< the direct write took it (or the deadband sends nothing this tick)
};

/// The controller stream's frames since its controller came (the slave's own counts).
struct ControllerStreamCounts {
  std::uint64_t ticks = 0, samples = 0, keepalives = 0;
};

class RealtimeFeedback final : public FeedbackSink {
 public:
  using Handler = std::function<void(const PublishedFeedback&)>;

  /// on_feedback runs on the io_context's thread, once per step (or fewer, if the thread lags: then the
  /// newest feedback wins).
  RealtimeFeedback(boost::asio::io_context& io, Handler on_feedback);

  /// Network thread: starts waiting for the loop's wake-ups; close() ends it (on the io_context's thread, or
  /// once that thread is done).
  void start();
  void close();

  /// The realtime controller's connection, written directly from the stepping thread (nullptr: none).
  /// Returns once no write uses the previous one.
  void set_direct_controller(std::shared_ptr<FrameConnection> connection);
  /// Before start(): the slave's F_e deadband, its loop ticking at rate_hz.
  void set_deadband(const DeadbandConfig& c, double rate_hz) { deadband_ = c, rate_hz_ = rate_hz; }
  [[nodiscard]] ControllerStreamCounts controller_counts() const;
  /// While false the engine's feedback goes to the controller only (a lockstep controller feeds the
  /// observers).
  void set_publishing(bool on) { publishing_.store(on, std::memory_order_release); }

  void publish(const protocol::EnvFeedback& feedback) noexcept override;

 private:
  Handler on_feedback_;
  DirectSlot controller_;  // the realtime controller's connection
  LatestValue<PublishedFeedback> box_;
  LoopWakeup wakeup_;
  std::atomic<bool> publishing_{true};

  DeadbandConfig deadband_;
  double rate_hz_ = 1000;
  // The stepping thread's codec, started afresh at each new controller (the epoch changes).
  std::atomic<std::uint64_t> epoch_{0};
  std::atomic<bool> deadband_session_{false};
  std::uint64_t codec_epoch_ = 0;
  std::optional<DeadbandSender<protocol::EnvFeedback>> codec_;
  std::atomic<std::uint64_t> ticks_{0}, samples_{0}, keepalives_{0};
  /// The stepping thread: this tick's frame to the controller; true when it has it (or needs none).
  bool to_controller(const protocol::EnvFeedback& feedback) noexcept;
};

}  // namespace forcelink::slave
