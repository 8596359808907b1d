#include "slave/realtime_feedback.hpp"

namespace forcelink::slave {

RealtimeFeedback::RealtimeFeedback(boost::asio::io_context& io, Handler on_feedback)
    : on_feedback_(std::move(on_feedback)), wakeup_(io) {}

void RealtimeFeedback::start() {
  wakeup_.wait([this] {
    bool fresh = false;
    const PublishedFeedback& published = box_.read(&fresh);
    if (fresh) on_feedback_(published);
  });
}

void RealtimeFeedback::close() {
  wakeup_.close();
}

void RealtimeFeedback::publish(const protocol::EnvFeedback& feedback) noexcept {
  // The controller first, straight from this thread: no wake-up of the network thread on its path.
  const bool sent = controller_.send(feedback);
  if (!publishing_.load(std::memory_order_acquire)) return;
  box_.publish({feedback, sent});
  wakeup_.notify();
}

}  // namespace forcelink::slave
