#include "slave/realtime_engine.hpp"

#include <algorithm>

#include "common/error.hpp"
#include "common/rt/clock.hpp"

namespace forcelink::slave {

namespace asio = boost::asio;

RealtimeEngine::RealtimeEngine(asio::io_context& io, const SlaveConfig& config, FeedbackHandler on_feedback)
    : RealtimeEngine(io, config, make_environment(config.environment), std::move(on_feedback)) {}

RealtimeEngine::RealtimeEngine(asio::io_context& io, const SlaveConfig& config,
                               std::unique_ptr<Environment> environment, FeedbackHandler on_feedback)
    : core_(std::move(environment), config.demand_rules()),
      lease_(core_.environment().is_hardware() ? std::make_shared<Lease>() : nullptr),
      period_ns_(period_ns_of(config.rate_hz)),
      watchdog_ns_(saturating_u64(config.watchdog_ms * 1e6)),
      on_feedback_(std::move(on_feedback)),
      wakeup_(io),
      window_ns_(lease_ ? 0 : saturating_u64(config.demand_window_us * 1e3)),
      period_s_(static_cast<double>(period_ns_) * 1e-9),
      // An emulated clock skew makes the loop tick faster or slower in true time; the model's dt stays the
      // period the slave believes it keeps, as on a machine whose clock is off.
      loop_(
          config.rate_hz * (1.0 + config.clock_skew_ppm * 1e-6),
          [this](std::uint64_t, double) { return tick(); }, config.realtime_priority) {}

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
  const DemandSample d{demand, sequence, timestamp_ns, monotonic_ns(), queued_ns, true};
  demand_box_.publish(d);
  if (window_ns_ == 0) return;
  const std::uint64_t due = loop_.deadline_ns();
  if (d.received_ns >= due || due - d.received_ns > window_ns_) return;  // the tick will apply it
  std::lock_guard hold(step_mutex_);
  // The period is stepped already (the next tick applies this demand), or the loop moved on meanwhile.
  if (stepped_due_ >= due || loop_.deadline_ns() != due) return;
  stepped_due_ = due;
  step(d, due);
}

void RealtimeEngine::set_direct_controller(std::shared_ptr<FrameConnection> connection) {
  direct_.set(std::move(connection));
}

void RealtimeEngine::controller_left() {
  demand_box_.publish({});
}

/// A hardware environment as a lockstep controller sees it: each step under the lease's lock, the state
/// copied out under it.
class RealtimeEngine::Borrowed final : public Environment {
 public:
  Borrowed(Environment& env, std::shared_ptr<Lease> lease) : env_(env), lease_(std::move(lease)) {
    state_ = env.state();
  }
  ~Borrowed() override { lease_->lent.store(false, std::memory_order_release); }

  void sense(double dt) noexcept override {
    std::lock_guard hold(lease_->stepping);
    env_.sense(dt);
    state_ = env_.state();
  }
  const EnvState& step(const Vec3& demand, double dt) noexcept override {
    std::lock_guard hold(lease_->stepping);
    state_ = env_.step(demand, dt);
    fault_ = env_.fault();
    lease_->last_step_ns.store(monotonic_ns(), std::memory_order_relaxed);
    return state_;
  }
  [[nodiscard]] const EnvState& state() const noexcept override { return state_; }
  [[nodiscard]] std::string name() const override { return env_.name(); }
  [[nodiscard]] ParameterList parameters() const override { return env_.parameters(); }
  [[nodiscard]] std::unique_ptr<Environment> fresh() const override { return nullptr; }
  [[nodiscard]] bool is_hardware() const noexcept override { return true; }
  [[nodiscard]] const char* fault() const noexcept override { return fault_; }

 private:
  Environment& env_;
  std::shared_ptr<Lease> lease_;
  EnvState state_;
  const char* fault_ = nullptr;
};

std::unique_ptr<Environment> RealtimeEngine::lockstep_environment() {
  Environment& env = core_.environment();
  if (!lease_) return env.fresh();
  if (lease_->lent.exchange(true)) throw std::logic_error("the hardware environment is lent already");
  lease_->last_step_ns.store(monotonic_ns());
  { std::lock_guard wait_out(lease_->stepping); }  // a tick in flight finishes before the borrower steps
  return std::make_unique<Borrowed>(env, lease_);
}

void RealtimeEngine::suspend() {
  if (!lease_ || suspended_.owns_lock()) return;
  suspended_ = std::unique_lock(lease_->stepping);  // waits out a step in flight; the loop's try_lock fails
  core_.environment().standby(true);
}

void RealtimeEngine::resume() {
  if (!suspended_.owns_lock()) return;
  core_.environment().standby(false);
  suspended_.unlock();
}

bool RealtimeEngine::lent_out(std::unique_lock<std::mutex>& hold) noexcept {
  if (!hold.try_lock()) return true;  // the borrower is stepping it
  if (!lease_->lent.load(std::memory_order_acquire)) return false;
  const std::uint64_t last = lease_->last_step_ns.load(std::memory_order_relaxed);
  if (monotonic_ns() - last > watchdog_ns_) core_.step({}, true, 0, 0, period_s_);  // a silent borrower: 0 V
  return true;
}

TickResult RealtimeEngine::tick() noexcept {
  // A hardware environment is stepped under its lease's lock, held for the whole tick, so that lending it
  // waits for a tick in flight.
  std::unique_lock<std::mutex> hold;
  if (lease_) {
    hold = std::unique_lock(lease_->stepping, std::defer_lock);
    if (lent_out(hold)) return TickResult::kContinue;
  }
  std::lock_guard stepping(step_mutex_);
  const std::uint64_t due = loop_.deadline_ns();
  if (stepped_due_ >= due) return TickResult::kContinue;  // a demand came and was stepped at once
  stepped_due_ = due;
  const DemandSample& d = demand_box_.read();
  step(d, monotonic_ns());
  return TickResult::kContinue;
}

void RealtimeEngine::step(const DemandSample& d, std::uint64_t tick_ns) noexcept {
  const std::uint64_t now = monotonic_ns();
  // Safe state: no controller, or a demand older than the watchdog — silent controller, or a demand that
  // waited in a congested network — gets zero force at once.
  const bool zeroed = !d.controller_present || now - d.received_ns + d.queued_ns > watchdog_ns_;
  if (zeroed && !was_zeroed_ && d.controller_present) trips_.fetch_add(1, std::memory_order_relaxed);
  was_zeroed_ = zeroed;
  protocol::EnvFeedback fb = core_.step(d.demand, zeroed, d.sequence, d.timestamp_ns, period_s_);
  // The master's phase lock aims its demands just before this tick: say how long before it this one came.
  const bool new_demand = d.controller_present && d.received_ns != applied_received_ns_;
  applied_received_ns_ = d.received_ns;
  if (new_demand && tick_ns >= d.received_ns)
    fb.demand_wait_ns =
        static_cast<std::uint32_t>(std::min<std::uint64_t>(tick_ns - d.received_ns, 0xFFFFFFFEu));
  direct_.send(fb);  // the controller first, straight from this thread: no wake-up of the network thread
  if (publishing_.load(std::memory_order_acquire)) {
    feedback_box_.publish(fb);
    wakeup_.notify();
  }
}

}  // namespace forcelink::slave
