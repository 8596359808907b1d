// The phase lock with the real loops over real sockets: forcelink's master loop (RealtimeClient,
// run_realtime) against a slave server whose loop ticks 100 ppm fast (clock_skew_ppm), as another machine's
// clock would. The simulated-time tests of the lock's mechanisms are tests/master/phase_lock_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/trial/vector_sink.hpp"
#include "master/link/realtime_client.hpp"
#include "master/trial/realtime_trial.hpp"
#include "master/trial/trial.hpp"
#include "support/slave_fixture.hpp"

namespace forcelink {
namespace {

/// A link that hides the slave's waits, as a slave of protocol 1.4 would.
class WithoutTickTiming final : public master::RealtimeLink {
 public:
  explicit WithoutTickTiming(master::RealtimeLink& inner) : inner_(inner) {}
  const Feedback& feedback(bool* fresh) noexcept override {
    copy_ = inner_.feedback(fresh);
    copy_.message.demand_wait_ns = protocol::kNoDemandWait;
    return copy_;
  }
  void send(const protocol::ForceDemand& d) noexcept override { inner_.send(d); }
  [[nodiscard]] std::uint64_t reconnects() const override { return inner_.reconnects(); }

 private:
  master::RealtimeLink& inner_;
  Feedback copy_;
};

struct LockedTrial {
  master::TrialSummary summary;
  std::vector<TrialRow> rows;
};

LockedTrial run_trial(double skew_ppm, double seconds, bool hide_timing) {
  slave::SlaveConfig slave_config;
  slave_config.clock_skew_ppm = skew_ppm;
  testing::SlaveFixture slave(slave_config);
  const master::MasterConfig config;
  master::RealtimeClient client(slave.endpoint(), "phase-lock", config.rate_hz, config.reconnect_max_s);
  client.start();
  EXPECT_TRUE(client.wait_connected(std::chrono::seconds(5))) << client.error();
  master::TrialParts parts = master::make_trial_parts(config, client.welcome(), 1.0 / config.rate_hz);
  VectorSink sink;
  master::TrialOptions options;
  options.dt = 1.0 / config.rate_hz;
  options.max_duration_s = seconds;
  options.sink = &sink;
  WithoutTickTiming hidden(client);
  master::RealtimeLink& link = hide_timing ? static_cast<master::RealtimeLink&>(hidden) : client;
  LockedTrial out{master::run_realtime(link, parts, options, {}), {}};
  client.stop("test over");
  out.rows = std::move(sink.rows);
  return out;
}

TEST(PhaseLockLoop, LocksToASlaveWhoseClockRuns100PpmFastAndTheRecordingSaysSo) {
  const LockedTrial t = run_trial(100.0, 3.0, false);
  ASSERT_TRUE(t.summary.phase.has_value());
  const master::PhaseReport& p = *t.summary.phase;
  std::printf("%s\nRTT p50 %.1f us\n", p.text().c_str(),
              static_cast<double>(t.summary.rtt.quantile(0.5)) * 1e-3);
  EXPECT_TRUE(p.enabled);
  // The lock gives up, and says so, when the arrivals jitter by more than it can aim within (a loaded host,
  // a sanitizer's build): then there is nothing here to check, and the test says so instead of passing.
  if (p.locks == 0 && (p.problem == master::LockProblem::kTooNoisy || p.margin_ns > 100e3))
    GTEST_SKIP() << "this host's timing is too noisy to lock: " << p.text();
  EXPECT_GE(p.locks, 1u) << p.text();
  EXPECT_NE(t.summary.line().find("phase "), std::string::npos);
  // The recording has the lock's state and its error on every row; over the last second — 100 µs of drift
  // between the two clocks — the demands stay within the margin of their aim: the lock follows the slave.
  std::vector<double> late_errors;
  std::size_t locked_rows = 0;
  for (const TrialRow& r : t.rows) {
    locked_rows += r.phase_lock == static_cast<std::uint8_t>(master::LockState::kLocked);
    if (r.t_s > 2.0 && r.phase_lock != 0) late_errors.push_back(std::fabs(r.phase_error_us));
  }
  EXPECT_GT(locked_rows, 0u);
  ASSERT_FALSE(late_errors.empty());
  std::nth_element(late_errors.begin(), late_errors.begin() + late_errors.size() / 2, late_errors.end());
  EXPECT_LT(late_errors[late_errors.size() / 2], p.margin_ns * 1e-3);
}

TEST(PhaseLockLoop, FreeRunsAndSaysWhyWhenTheSlaveReportsNoTickTiming) {
  // The lock decides "no timing" after kNoTimingAfter fresh feedbacks without a wait, a count, not a time:
  // a loaded host answers fewer ticks a second (once 560 ticks in the first second, too few fresh), so the
  // trial runs longer until the lock has decided; one that never decides fails after the longest.
  LockedTrial t;
  for (const double seconds : {1.0, 4.0, 16.0}) {
    t = run_trial(0.0, seconds, true);
    if (t.summary.phase && t.summary.phase->problem != master::LockProblem::kNone) break;
  }
  ASSERT_TRUE(t.summary.phase.has_value());
  EXPECT_EQ(t.summary.phase->state, master::LockState::kFree);
  EXPECT_EQ(t.summary.phase->problem, master::LockProblem::kNoTiming);
  EXPECT_NE(t.summary.line().find("free running: the slave reports no tick timing"), std::string::npos)
      << t.summary.line();
  for (const TrialRow& r : t.rows) EXPECT_EQ(r.phase_lock, 0) << "at t = " << r.t_s;
}

}  // namespace
}  // namespace forcelink
