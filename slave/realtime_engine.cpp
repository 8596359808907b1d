#include "slave/realtime_engine.hpp"

#include "common/error.hpp"
#include "common/rt/clock.hpp"

namespace forcelink::slave {

namespace asio = boost::asio;

RealtimeEngine::RealtimeEngine(asio::io_context& io, const SlaveConfig& config, FeedbackHandler on_feedback)
    : RealtimeEngine(io, config, make_environment(config.environment), std::move(on_feedback)) {}

RealtimeEngine::RealtimeEngine(asio::io_context& io, const SlaveConfig& config,
                               std::unique_ptr<Environment> environment, FeedbackHandler on_feedback)
    : core_(std::move(environment), config.max_demand),
      period_ns_(period_ns_of(config.rate_hz)),
      watchdog_ns_(saturating_u64(config.watchdog_ms * 1e6)),
      on_feedback_(std::move(on_feedback)),
      wakeup_(io),
      loop_(
          config.rate_hz, [this](std::uint64_t, double period_s) { return tick(period_s); },
          config.realtime_priority) {}

RealtimeEngine::~RealtimeEngine() {
  stop();
}

void RealtimeEngine::start() {
  wakeup_.wait([this] {
    bool fresh = false;
    const protocol::EnvFeedback& fb = feedback_box_.read(&fresh);
    if (fresh) on_feedback_(fb);
  });
  loop_.start();
}

void RealtimeEngine::stop() {
  loop_.stop();
  wakeup_.close();
}

void RealtimeEngine::set_demand(const protocol::ForceDemand& demand, std::uint32_t sequence,
                                std::uint64_t timestamp_ns, std::uint64_t queued_ns) {
  demand_box_.publish({demand, sequence, timestamp_ns, monotonic_ns(), queued_ns, true});
}

void RealtimeEngine::controller_left() {
  demand_box_.publish({});
}

TickResult RealtimeEngine::tick(double period_s) noexcept {
  const DemandSample& d = demand_box_.read();
  const std::uint64_t now = monotonic_ns();
  // Safe state: no controller, or a demand older than the watchdog — silent controller, or a demand that
  // waited in a congested network — gets zero force at once.
  const bool zeroed = !d.controller_present || now - d.received_ns + d.queued_ns > watchdog_ns_;
  if (zeroed && !was_zeroed_ && d.controller_present) trips_.fetch_add(1, std::memory_order_relaxed);
  was_zeroed_ = zeroed;
  const protocol::EnvFeedback fb = core_.step(d.demand, zeroed, d.sequence, d.timestamp_ns, period_s);
  if (publishing_.load(std::memory_order_acquire)) {
    feedback_box_.publish(fb);
    wakeup_.notify();
  }
  return TickResult::kContinue;
}

}  // namespace forcelink::slave
