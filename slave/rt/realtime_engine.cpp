#include "slave/rt/realtime_engine.hpp"

#include <algorithm>
#include <stdexcept>

#include "common/error.hpp"
#include "common/rt/clock.hpp"

namespace forcelink::slave {

RealtimeEngine::RealtimeEngine(const EngineSettings& settings, std::unique_ptr<Environment> environment,
                               FeedbackSink& sink)
    : core_(std::move(environment), settings.demand),
      hardware_(core_.hardware()),
      model_(dynamic_cast<ModelEnvironment*>(&core_.environment())),
      period_ns_(period_ns_of(settings.rate_hz)),
      watchdog_ns_(saturating_u64(settings.watchdog_ms * 1e6)),
      sink_(sink),
      window_ns_(hardware_ ? 0 : saturating_u64(settings.demand_window_us * 1e3)),
      period_s_(static_cast<double>(period_ns_) * 1e-9),
      // An emulated clock skew makes the loop tick faster or slower in true time; the model's dt stays the
      // period the slave believes it keeps, as on a machine whose clock is off.
      loop_(
          settings.rate_hz * (1.0 + settings.clock_skew_ppm * 1e-6),
          [this](std::uint64_t, double) { return tick(); }, settings.realtime_priority) {
  if (!hardware_ && !model_)
    throw std::logic_error("environment " + core_.environment().name() + " is neither a model nor hardware");
}

RealtimeEngine::~RealtimeEngine() {
  stop();
}

void RealtimeEngine::start() {
  if (hardware_ && !activated_) {
    hardware_->activate();
    activated_ = true;
  }
  loop_.start();
}

void RealtimeEngine::stop() {
  loop_.stop();
  if (!activated_) return;
  activated_ = false;
  // A borrower's step in flight finishes first; a suspended environment is at 0 V already, its lock held.
  std::unique_lock<std::mutex> hold(hardware_->lease()->stepping, std::defer_lock);
  if (!suspended_.owns_lock()) hold.lock();
  hardware_->deactivate();
}

bool RealtimeEngine::claim(std::uint64_t due) noexcept {
  std::uint64_t seen = stepped_due_.load(std::memory_order_acquire);
  while (seen < due)
    if (stepped_due_.compare_exchange_weak(seen, due, std::memory_order_acq_rel, std::memory_order_acquire))
      return true;
  return false;
}

void RealtimeEngine::set_demand(const protocol::ForceDemand& demand, std::uint32_t sequence,
                                std::uint64_t timestamp_ns, std::uint64_t queued_ns) {
  const DemandSample d{demand, sequence, timestamp_ns, monotonic_ns(), queued_ns, true};
  demand_box_.publish(d);
  if (window_ns_ == 0) return;
  const std::uint64_t due = loop_.deadline_ns();
  if (d.received_ns >= due || due - d.received_ns > window_ns_) return;  // the tick will apply it
  // The period is stepped already (the next tick applies this demand), or the loop moved on meanwhile.
  if (!claim(due) || loop_.deadline_ns() != due) return;
  step_early(d, due);
}

void RealtimeEngine::step_early(const DemandSample& d, std::uint64_t due) noexcept {
  turn_.take();  // a tick in flight (of an earlier period) finishes first
  step(d, due);
  for (Step handed; !turn_.give_back(handed);) step(handed.demand, handed.tick_ns);
}

void RealtimeEngine::controller_left() {
  demand_box_.publish({});
}

std::unique_ptr<Environment> RealtimeEngine::lockstep_environment() {
  if (model_) return model_->fresh();
  return hardware_->lend();
}

void RealtimeEngine::suspend() {
  if (!hardware_ || suspended_.owns_lock()) return;
  // Waits out a step in flight; the loop's try_lock fails meanwhile.
  suspended_ = std::unique_lock(hardware_->lease()->stepping);
  hardware_->standby(true);
}

void RealtimeEngine::resume() {
  if (!suspended_.owns_lock()) return;
  hardware_->standby(false);
  suspended_.unlock();
}

bool RealtimeEngine::lent_out(std::unique_lock<std::mutex>& hold) noexcept {
  if (!hold.try_lock()) return true;  // the borrower is stepping it
  if (!hardware_->lease()->lent.load(std::memory_order_acquire)) return false;
  const std::uint64_t last = hardware_->lease()->last_step_ns.load(std::memory_order_relaxed);
  if (monotonic_ns() - last > watchdog_ns_) core_.step({}, true, 0, 0, period_s_);  // a silent borrower: 0 V
  return true;
}

TickResult RealtimeEngine::tick() noexcept {
  // A hardware environment is stepped under its lease's lock, held for the whole tick, so that lending it
  // waits for a tick in flight; the loop only tries it.
  std::unique_lock<std::mutex> hold;
  if (hardware_) {
    hold = std::unique_lock(hardware_->lease()->stepping, std::defer_lock);
    if (lent_out(hold)) return TickResult::kContinue;
  }
  if (!claim(loop_.deadline_ns())) return TickResult::kContinue;  // a demand came and was stepped at once
  const Step now{demand_box_.read(), monotonic_ns()};
  if (window_ns_ == 0) {  // no step is ever brought forward: the environment is the loop's alone
    step(now.demand, now.tick_ns);
    return TickResult::kContinue;
  }
  if (turn_.take_or_hand_over(now) != StepTurn<Step>::Loop::kOwnTurn) return TickResult::kContinue;
  step(now.demand, now.tick_ns);
  Step none;  // only the loop hands steps over: its own give_back() always gives the turn back
  (void)turn_.give_back(none);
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
  sink_.publish(fb);
}

}  // namespace forcelink::slave
