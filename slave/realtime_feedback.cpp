#include "slave/realtime_feedback.hpp"

#include <spdlog/spdlog.h>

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

void RealtimeFeedback::set_direct_controller(std::shared_ptr<FrameConnection> connection) {
  const ControllerStreamCounts was = controller_counts();
  if (deadband_session_.load() && was.ticks > 0)
    spdlog::info("F_e deadband: {} ticks, {} samples and {} keep-alives to the controller ({:.1f} % fewer "
                 "frames than one a tick)",
                 was.ticks, was.samples, was.keepalives,
                 100.0 * (1.0 - static_cast<double>(was.samples + was.keepalives) / static_cast<double>(was.ticks)));
  // Only a controller that negotiated 1.8 gets the deadband: an older one knows no keep-alive (1.6), or
  // one without the sample (1.7), with which a feedback replaced before it left would be lost for good.
  deadband_session_.store(connection && deadband_.on() && connection->peer_minor() >= 8);
  ticks_ = samples_ = keepalives_ = 0;
  epoch_.fetch_add(1);
  controller_.set(std::move(connection));
}

ControllerStreamCounts RealtimeFeedback::controller_counts() const {
  return {ticks_.load(), samples_.load(), keepalives_.load()};
}

bool RealtimeFeedback::to_controller(const protocol::EnvFeedback& feedback) noexcept {
  ticks_.fetch_add(1, std::memory_order_relaxed);
  if (!deadband_session_.load(std::memory_order_acquire)) {
    samples_.fetch_add(1, std::memory_order_relaxed);
    return controller_.send(feedback);
  }
  if (const std::uint64_t e = epoch_.load(std::memory_order_acquire); e != codec_epoch_ || !codec_) {
    codec_epoch_ = e;
    codec_.emplace(deadband_, rate_hz_);  // a new controller: its first frame is a sample
  }
  switch (codec_->offer(feedback)) {
    case PerceptualDeadband::Send::kSample:
      samples_.fetch_add(1, std::memory_order_relaxed);
      return controller_.send(feedback);
    case PerceptualDeadband::Send::kKeepAlive:
      keepalives_.fetch_add(1, std::memory_order_relaxed);
      // Over TLS (no direct write) the network thread sends the whole feedback instead: a sample too.
      return controller_.send(codec_->keep_alive(feedback));
    case PerceptualDeadband::Send::kNothing:
      break;
  }
  return true;
}

void RealtimeFeedback::publish(const protocol::EnvFeedback& feedback) noexcept {
  // The controller first, straight from this thread: no wake-up of the network thread on its path.
  const bool sent = to_controller(feedback);
  if (!publishing_.load(std::memory_order_acquire)) return;
  box_.publish({feedback, sent});
  wakeup_.notify();
}

}  // namespace forcelink::slave
