#include "slave/realtime_engine.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include "common/clock.hpp"
#include "common/error.hpp"

namespace forcelink::slave {

namespace asio = boost::asio;

RealtimeEngine::RealtimeEngine(asio::io_context& io, const SlaveConfig& config, FeedbackHandler on_feedback)
    : RealtimeEngine(io, config, make_environment(config.environment), std::move(on_feedback)) {}

RealtimeEngine::RealtimeEngine(asio::io_context& io, const SlaveConfig& config, std::unique_ptr<Environment> environment,
                               FeedbackHandler on_feedback)
    : core_(std::move(environment), config.max_demand),
      period_ns_(period_ns_of(config.rate_hz)),
      watchdog_ns_(static_cast<std::uint64_t>(config.watchdog_ms * 1e6)),
      on_feedback_(std::move(on_feedback)),
      event_fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)),
      event_(io),
      loop_(config.rate_hz, [this](std::uint64_t, double period_s) { return tick(period_s); },
            config.realtime_priority) {
  if (event_fd_ < 0) throw Error("eventfd failed");
  event_.assign(event_fd_);
}

RealtimeEngine::~RealtimeEngine() { stop(); }

void RealtimeEngine::start() {
  wait_for_feedback();
  loop_.start();
}

void RealtimeEngine::stop() {
  loop_.stop();
  boost::system::error_code ec;
  event_.close(ec);
}

void RealtimeEngine::set_demand(const protocol::ForceDemand& demand, std::uint32_t sequence,
                                std::uint64_t timestamp_ns) {
  demand_box_.publish({demand, sequence, timestamp_ns, monotonic_ns(), true});
}

void RealtimeEngine::controller_left() { demand_box_.publish({}); }

TickResult RealtimeEngine::tick(double period_s) noexcept {
  const DemandSample& d = demand_box_.read();
  const std::uint64_t now = monotonic_ns();
  // Safe state: no controller, or a controller silent past the watchdog, gets zero force at once.
  const bool zeroed = !d.controller_present || now - d.received_ns > watchdog_ns_;
  if (zeroed && !was_zeroed_ && d.controller_present) trips_.fetch_add(1, std::memory_order_relaxed);
  was_zeroed_ = zeroed;
  const protocol::EnvFeedback fb = core_.step(d.demand, zeroed, d.sequence, d.timestamp_ns, period_s);
  if (publishing_.load(std::memory_order_acquire)) {
    feedback_box_.publish(fb);
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(event_fd_, &one, sizeof one);
  }
  return TickResult::kContinue;
}

void RealtimeEngine::wait_for_feedback() {
  event_.async_wait(asio::posix::stream_descriptor::wait_read, [this](const boost::system::error_code& ec) {
    if (ec) return;
    std::uint64_t count = 0;
    [[maybe_unused]] const ssize_t n = ::read(event_fd_, &count, sizeof count);
    bool fresh = false;
    const protocol::EnvFeedback& fb = feedback_box_.read(&fresh);
    if (fresh) on_feedback_(fb);
    wait_for_feedback();
  });
}

}  // namespace forcelink::slave
