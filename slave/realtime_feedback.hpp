#pragma once
// The network side of the slave's real-time loop: the FeedbackSink the engine publishes each step's feedback
// to. One path per feedback: the realtime controller's frame goes onto its socket at once, from the thread
// that stepped (DirectWriter, the fast path of docs/LATENCY.md), and the feedback goes on to the network
// thread through a lock-free mailbox and an eventfd wake-up, for the observers, the logs and — only when the
// direct write could not take it — the controller.
#include <atomic>
#include <functional>
#include <memory>

#include <boost/asio/io_context.hpp>

#include "common/net/frame_connection.hpp"
#include "common/net/loop_wakeup.hpp"
#include "common/rt/latest_value.hpp"
#include "slave/rt/feedback_sink.hpp"

namespace forcelink::slave {

/// A step's feedback as the network thread receives it.
struct PublishedFeedback {
  protocol::EnvFeedback feedback;
  bool sent_to_controller = false;  ///< the direct write took it: the controller has it already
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
  void set_direct_controller(std::shared_ptr<FrameConnection> connection) {
    controller_.set(std::move(connection));
  }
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
};

}  // namespace forcelink::slave
