// The slave's real-time loop bringing a step forward to a demand that arrives in the window before its tick
// (demand_window_us), with real threads and clocks: which thread stepped, with which demand, and how many
// steps per period. The loop runs at 100 Hz so that a 2 ms aim inside a 4 ms window survives a loaded host;
// a round whose call was not over before the tick proves nothing and is not counted.
#include <gtest/gtest.h>

#include <mutex>
#include <thread>

#include <boost/asio.hpp>

#include "common/rt/clock.hpp"
#include "slave/hardware_environment.hpp"
#include "slave/model_environment.hpp"
#include "slave/rt/realtime_engine.hpp"
#include "slave/slave_config.hpp"

namespace forcelink {
namespace {

/// Who stepped the environment, with what demand.
class StepWitness {
 public:
  struct Step {
    double demand_x = 0;
    std::thread::id thread;
    std::uint64_t at_ns = 0;  ///< when it was stepped (monotonic)
  };
  void record(const Vec3& demand) {
    std::lock_guard hold(mutex_);
    last_ = {demand.x(), std::this_thread::get_id(), monotonic_ns()};
    ++steps_;
  }
  [[nodiscard]] Step last() const {
    std::lock_guard hold(mutex_);
    return last_;
  }
  [[nodiscard]] std::uint64_t steps() const {
    std::lock_guard hold(mutex_);
    return steps_;
  }
  /// A hardware environment's lifecycle: how often, and after how many steps.
  struct Transitions {
    int count = 0;
    std::uint64_t after_steps = 0;  ///< the steps taken before the last one
  };
  void activated() { note(activations_); }
  void deactivated() { note(deactivations_); }
  [[nodiscard]] Transitions activations() const {
    std::lock_guard hold(mutex_);
    return activations_;
  }
  [[nodiscard]] Transitions deactivations() const {
    std::lock_guard hold(mutex_);
    return deactivations_;
  }

 private:
  void note(Transitions& t) {
    std::lock_guard hold(mutex_);
    ++t.count;
    t.after_steps = steps_;
  }
  Transitions activations_, deactivations_;
  mutable std::mutex mutex_;
  Step last_;
  std::uint64_t steps_ = 0;
};

/// An environment of either type — a model (copied for lockstep) or hardware (lent) — whose steps a
/// StepWitness records.
template <class Base>
class WitnessedEnvironment : public Base {
 public:
  const slave::EnvState& step(const Vec3& demand, double) noexcept override {
    witness.record(demand);
    return state_;
  }
  [[nodiscard]] const slave::EnvState& state() const noexcept override { return state_; }
  [[nodiscard]] std::string name() const override { return "witness"; }
  [[nodiscard]] slave::ParameterList parameters() const override { return {}; }
  StepWitness witness;

 private:
  slave::EnvState state_;
};

class WitnessModel final : public WitnessedEnvironment<slave::ModelEnvironment> {
 public:
  [[nodiscard]] std::unique_ptr<Environment> fresh() const override { return std::make_unique<WitnessModel>(); }
};

class WitnessHardware final : public WitnessedEnvironment<slave::HardwareEnvironment> {
 public:
  void activate() override { witness.activated(); }
  void deactivate() noexcept override { witness.deactivated(); }
  void standby(bool) noexcept override {}
  [[nodiscard]] Fault fault() const noexcept override { return {}; }
};

constexpr std::uint64_t kMs = 1'000'000;
/// Less than the slave's default watchdog (25 ms): a demand this old when stepped may have been zeroed.
constexpr std::uint64_t kStaleNs = 20 * kMs;

/// An engine at 100 Hz with a 4 ms window (or the one given), its network thread running.
struct Engine {
  explicit Engine(bool hardware, double window_us = 4000.0) {
    slave::SlaveConfig config;
    config.rate_hz = 100.0;
    config.demand_window_us = window_us;
    engine = hardware ? make_engine<WitnessHardware>(config) : make_engine<WitnessModel>(config);
    engine->start();
    network = std::thread([this] { io.run(); });
    while (engine->loop().deadline_ns() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~Engine() { finish(); }
  /// Stops the network thread, then the loop (the wake-up belongs to the network thread).
  void finish() {
    if (!network.joinable()) return;
    guard.reset();
    io.stop();
    network.join();
    engine->stop();
  }
  struct Sent {
    std::uint64_t due = 0;       ///< the deadline aimed before
    std::uint64_t ended_ns = 0;  ///< when set_demand returned
    std::uint64_t steps_before = 0;
    [[nodiscard]] bool in_time() const { return ended_ns < due; }
  };
  /// Sends demand x at `lead` before the next deadline.
  Sent send_before_tick(double x, std::uint64_t lead) {
    Sent sent;
    sent.due = engine->loop().deadline_ns();
    if (sent.due < monotonic_ns() + lead) sent.due += engine->period_ns();  // too close: the one after
    sleep_until_ns(sent.due - lead);
    sent.steps_before = witness->steps();
    engine->set_demand({{x, 0, 0}, {}, {}}, sequence++, monotonic_ns());
    sent.ended_ns = monotonic_ns();
    if (engine->loop().deadline_ns() != sent.due) sent.ended_ns = sent.due;  // the loop moved on: not in time
    return sent;
  }

  /// Waits (at most a second) until the environment has been stepped more than n times: a tick can be
  /// milliseconds late on a loaded host.
  void wait_for_steps_beyond(std::uint64_t n) const {
    for (int i = 0; i < 10'000 && witness->steps() <= n; ++i)
      std::this_thread::sleep_for(std::chrono::microseconds(100));
  }

  /// The engine's feedback goes nowhere: these tests watch the environment's steps.
  struct NoFeedback final : slave::FeedbackSink {
    void publish(const protocol::EnvFeedback&) noexcept override {}
  } sink;
  boost::asio::io_context io;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> guard{io.get_executor()};
  template <class Env>
  std::unique_ptr<slave::RealtimeEngine> make_engine(const slave::SlaveConfig& config) {
    auto env = std::make_unique<Env>();
    witness = &env->witness;
    return std::make_unique<slave::RealtimeEngine>(config.engine_settings(), std::move(env), sink);
  }
  StepWitness* witness = nullptr;
  std::unique_ptr<slave::RealtimeEngine> engine;
  std::thread network;
  std::uint32_t sequence = 1;
};

// Rounds go on until enough are conclusive (a loaded host makes some rounds late, which give no verdict), up
// to this many: a test that judged a fixed number of rounds failed beside a busy loop per core.
constexpr int kMaxRounds = 200;

TEST(RealtimeEngine, ADemandInTheWindowBeforeTheTickIsSteppedAtOnceAndItsPeriodOnlyOnce) {
  Engine e(false);
  int conclusive = 0;
  for (int round = 1; round <= kMaxRounds && conclusive < 10; ++round) {
    const double x = 0.1 * round;
    const Engine::Sent sent = e.send_before_tick(x, 2 * kMs);
    const std::uint64_t steps_after_call = e.witness->steps();
    const StepWitness::Step s = e.witness->last();
    sleep_until_ns(sent.due + 3 * kMs);  // the tick has come and found its period stepped
    const std::uint64_t steps_after_tick = e.witness->steps();
    const bool before_next_tick = monotonic_ns() < sent.due + e.engine->period_ns();
    // The host held this thread past the tick, or past the next one: nothing to learn from this round.
    if (!sent.in_time() || !before_next_tick) continue;
    ++conclusive;
    EXPECT_EQ(s.thread, std::this_thread::get_id()) << "round " << round << ": not stepped on arrival";
    EXPECT_EQ(s.demand_x, x) << "round " << round;
    EXPECT_EQ(steps_after_call, sent.steps_before + 1) << "round " << round;
    EXPECT_EQ(steps_after_tick, sent.steps_before + 1) << "round " << round << ": stepped twice";
  }
  EXPECT_GE(conclusive, 10) << "too few rounds ended before their tick to judge";
  // One step per period over the whole run: the loop's ticks, give or take one brought forward for a tick
  // it never reached, or for one it skipped when the host held it.
  e.finish();
  const FixedRateLoop& loop = e.engine->loop();
  EXPECT_GE(e.witness->steps(), loop.ticks());
  EXPECT_LE(e.witness->steps(), loop.ticks() + loop.missed_ticks() + 1);
}

TEST(RealtimeEngine, ADemandBeforeTheWindowWaitsForTheTick) {
  Engine e(false);
  int conclusive = 0;
  for (int round = 1; round <= kMaxRounds && conclusive < 5; ++round) {
    const double x = 0.1 * round;
    const Engine::Sent sent = e.send_before_tick(x, 7 * kMs);  // 3 ms before the 4 ms window opens
    const std::uint64_t steps_after_call = e.witness->steps();
    const bool before_window = sent.ended_ns + 4 * kMs < sent.due;
    sleep_until_ns(sent.due + 3 * kMs);
    e.wait_for_steps_beyond(steps_after_call);
    if (!before_window) continue;
    const StepWitness::Step s = e.witness->last();
    // A tick a loaded host ran past the slave's watchdog rightly finds the demand stale (zero): no verdict
    // (seen once beside two busy loops and three builds).
    if (s.at_ns > sent.ended_ns + kStaleNs) continue;
    ++conclusive;
    EXPECT_EQ(steps_after_call, sent.steps_before) << "round " << round << ": stepped outside the window";
    EXPECT_NE(s.thread, std::this_thread::get_id()) << "round " << round;
    EXPECT_EQ(s.demand_x, x) << "round " << round << ": the tick did not apply the demand";
  }
  EXPECT_GE(conclusive, 5) << "too few rounds ended before the window to judge";
}

TEST(RealtimeEngine, HardwareAndAZeroWindowAreSteppedOnlyOnTheirClock) {
  for (const bool hardware : {true, false}) {
    Engine e(hardware, hardware ? 4000.0 : 0.0);
    int conclusive = 0;
    for (int round = 1; round <= kMaxRounds && conclusive < 5; ++round) {
      const double x = 0.1 * round;
      const Engine::Sent sent = e.send_before_tick(x, 2 * kMs);
      sleep_until_ns(sent.due + 3 * kMs);
      e.wait_for_steps_beyond(sent.steps_before);
      if (!sent.in_time()) continue;  // a tick may have come between the count and the call
      const StepWitness::Step s = e.witness->last();
      // A tick a loaded host ran past the slave's watchdog rightly finds the demand stale (zero): no verdict.
      if (s.at_ns > sent.ended_ns + kStaleNs) continue;
      ++conclusive;
      EXPECT_NE(s.thread, std::this_thread::get_id()) << (hardware ? "hardware" : "window 0");
      EXPECT_EQ(s.demand_x, x) << (hardware ? "hardware" : "window 0") << ", round " << round;
    }
    EXPECT_GE(conclusive, 5) << (hardware ? "hardware" : "window 0") << ": too few rounds in time to judge";
  }
}

TEST(RealtimeEngine, ActivatesHardwareBeforeItsFirstStepAndDeactivatesItAfterItsLast) {
  Engine e(/*hardware=*/true);  // started
  e.wait_for_steps_beyond(2);
  EXPECT_EQ(e.witness->activations().count, 1);
  EXPECT_EQ(e.witness->activations().after_steps, 0u);  // before the loop's first tick
  EXPECT_EQ(e.witness->deactivations().count, 0);
  e.finish();
  EXPECT_EQ(e.witness->deactivations().count, 1);
  const std::uint64_t at_deactivation = e.witness->deactivations().after_steps;
  EXPECT_GT(at_deactivation, 2u);
  std::this_thread::sleep_for(std::chrono::milliseconds(30));  // three periods at 100 Hz
  EXPECT_EQ(e.witness->steps(), at_deactivation);  // the loop had stopped: no step after
  e.engine->stop();                                // stopped twice: deactivated once
  EXPECT_EQ(e.witness->deactivations().count, 1);
}

}  // namespace
}  // namespace forcelink
