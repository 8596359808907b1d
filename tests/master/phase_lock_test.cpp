// The phase lock against a simulated pair of loops: a slave ticking on its own clock (optionally 100 ppm
// fast), a master whose deadlines the lock moves, a link with a one-way time each way, and wake-up jitter on
// both sides. Everything is simulated time, so the tests are exact and fast; the real loops over real
// sockets are in tests/integration/phase_lock_loop_test.cpp.
#include "master/trial/phase_lock.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <random>
#include <vector>

#include "master/trial/trial.hpp"

namespace forcelink::master {
namespace {

constexpr double kPeriod = 1e6;  // [ns] 1 kHz

struct Link {
  double slave_ppm = 0;  // the slave's clock runs this much fast
  double up_ns = 15'000, down_ns = 15'000;
  double send_after_ns = 10'000;                             // the master's tick to its demand on the wire
  double master_jitter_ns = 5'000, slave_jitter_ns = 5'000;  // mean of an exponential lateness
  double slave_start_ns = 0.37 * kPeriod;                    // the slave's phase at start
};

struct LockRun {
  std::vector<double> waits;  // [ns] each applied demand's wait, after lock
  PhaseLock lock{static_cast<std::uint64_t>(kPeriod)};
  std::uint64_t first_lock_tick = 0;
};

/// `ticks` master ticks; waits are collected from tick `collect_from` on.
void simulate(const Link& link, std::uint64_t ticks, LockRun& run, std::uint64_t collect_from,
              unsigned seed = 1, bool send_waits = true) {
  std::mt19937 rng(seed);
  std::exponential_distribution<double> master_late(1.0 / link.master_jitter_ns),
      slave_late(1.0 / link.slave_jitter_ns);
  const double slave_period = kPeriod / (1.0 + link.slave_ppm * 1e-6);
  struct Feedback {
    double arrives;
    double wait;
    double sent;
    std::int64_t slave_tick;
  };
  std::deque<Feedback> in_flight;
  double deadline = 0;
  std::int64_t last_tick = -1;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const double now = deadline + master_late(rng);
    // The mailbox: the newest feedback that has arrived.
    std::optional<Feedback> newest;
    while (!in_flight.empty() && in_flight.front().arrives <= now) {
      newest = in_flight.front();
      in_flight.pop_front();
    }
    std::int64_t shift = 0;
    if (newest && send_waits) {
      shift = run.lock.observe(static_cast<std::uint32_t>(newest->wait),
                               static_cast<std::uint64_t>(newest->sent), static_cast<std::uint64_t>(now));
      if (run.lock.state() == LockState::kLocked && run.first_lock_tick == 0) run.first_lock_tick = k;
      if (k >= collect_from) run.waits.push_back(newest->wait);
    } else if (newest) {
      run.lock.observe_without_wait();
    }
    // This tick's demand: sent, then applied by the first slave tick that wakes after it arrived.
    const double sent = now + link.send_after_ns;
    const double arrives = sent + link.up_ns;
    auto j = static_cast<std::int64_t>(std::ceil((arrives - link.slave_start_ns) / slave_period));
    double tick_at = link.slave_start_ns + static_cast<double>(j) * slave_period + slave_late(rng);
    if (tick_at < arrives) tick_at += slave_period, ++j;  // woke before it came: the next tick takes it
    if (j == last_tick && !in_flight.empty()) in_flight.pop_back();  // overwritten before its tick
    last_tick = j;
    in_flight.push_back({tick_at + link.down_ns, tick_at - arrives, sent, j});
    deadline += kPeriod + static_cast<double>(shift);
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
double share_over(const std::vector<double>& v, double limit) {
  return static_cast<double>(std::count_if(v.begin(), v.end(), [&](double x) { return x > limit; })) /
         static_cast<double>(v.size());
}

TEST(PhaseLock, ASlaveThatSendsNoWaitsLeavesItFreeRunningAndSaysWhy) {
  Link link;
  LockRun run;
  simulate(link, 2000, run, 0, 1, /*send_waits=*/false);
  EXPECT_EQ(run.lock.state(), LockState::kFree);
  EXPECT_EQ(run.lock.problem(), LockProblem::kNoTiming);
}

TEST(PhaseLock, WithADeadbandTheMissingWaitsAreNamedAsTheDeadbandsNotAnOldSlaves) {
  Link link;
  LockRun run;
  run.lock.set_deadbanded(true);
  simulate(link, 2000, run, 0, 1, /*send_waits=*/false);
  EXPECT_EQ(run.lock.state(), LockState::kFree);
  EXPECT_EQ(run.lock.problem(), LockProblem::kSparseTiming);
  const std::string text = run.lock.report(true).text();
  EXPECT_NE(text.find("the deadband leaves too few timed demands"), std::string::npos) << text;
  EXPECT_EQ(text.find("1.4 or older"), std::string::npos) << text;
}

TEST(PhaseLock, LocksAndTheDemandsArriveJustBeforeTheSlavesTick) {
  Link link;
  LockRun run;
  simulate(link, 5000, run, 2000);
  EXPECT_EQ(run.lock.state(), LockState::kLocked);
  EXPECT_GT(run.first_lock_tick, 0u);
  EXPECT_LT(run.first_lock_tick, 500u);
  // The wait is the margin, not the free-running half period: within a few jitters of it.
  const double m = median(run.waits);
  EXPECT_GT(m, 0.3 * run.lock.margin_ns());
  EXPECT_LT(m, 2.0 * run.lock.margin_ns());
  EXPECT_LT(run.lock.margin_ns(), 0.1 * kPeriod);
  // Almost no demand misses its tick (a miss waits a whole period).
  EXPECT_LT(share_over(run.waits, kPeriod / 2), 0.01);
}

TEST(PhaseLock, TracksASlaveWhoseClockRuns100PpmFast) {
  Link link;
  link.slave_ppm = 100;  // the slave's ticks come 100 ns earlier each period
  LockRun run;
  simulate(link, 30'000, run, 10'000);
  EXPECT_EQ(run.lock.state(), LockState::kLocked);
  EXPECT_NEAR(run.lock.slave_clock_ppm(), 100.0, 15.0);
  EXPECT_LT(median(run.waits), 2.0 * run.lock.margin_ns());
  EXPECT_LT(share_over(run.waits, kPeriod / 2), 0.01);
  // And a slow one.
  Link slow = link;
  slow.slave_ppm = -100;
  LockRun run_slow;
  simulate(slow, 30'000, run_slow, 10'000);
  EXPECT_EQ(run_slow.lock.state(), LockState::kLocked);
  EXPECT_NEAR(run_slow.lock.slave_clock_ppm(), -100.0, 15.0);
}

TEST(PhaseLock, StaysStableWhenTheRoundTripIsManyPeriods) {
  // 40 ms each way: every wait the master learns is 80 corrections old. Without subtracting the shifts in
  // flight, a proportional gain of 0.2 over 80 periods of delay oscillates and never settles.
  Link link;
  link.up_ns = link.down_ns = 40 * kPeriod;
  link.slave_ppm = 100;
  LockRun run;
  simulate(link, 30'000, run, 15'000);
  EXPECT_EQ(run.lock.state(), LockState::kLocked);
  EXPECT_LT(median(run.waits), 2.0 * run.lock.margin_ns());
  EXPECT_LT(share_over(run.waits, kPeriod / 2), 0.01);
}

TEST(PhaseLock, TheMarginGrowsWithTheJitter) {
  Link quiet, noisy;
  noisy.master_jitter_ns = noisy.slave_jitter_ns = 40'000;
  LockRun a, b;
  simulate(quiet, 8000, a, 4000);
  simulate(noisy, 8000, b, 4000, 2);
  EXPECT_EQ(a.lock.state(), LockState::kLocked);
  EXPECT_EQ(b.lock.state(), LockState::kLocked);
  EXPECT_GT(b.lock.margin_ns(), 2.0 * a.lock.margin_ns());
  // The wider margin is what keeps the noisy link's misses rare.
  EXPECT_LT(share_over(b.waits, kPeriod / 2), 0.03);
}

// A slave that steps a demand on arrival within its window (slave/realtime_engine.hpp) makes an early demand
// cost nothing: the margin is then half the window, and the misses fall, unless the jitter needs more.
TEST(PhaseLock, WithTheSlavesWindowTheMarginIsHalfOfItUnlessTheJitterNeedsMore) {
  constexpr std::uint64_t kWindow = 250'000;
  Link tailed, noisy;
  tailed.master_jitter_ns = tailed.slave_jitter_ns = 15'000;
  noisy.master_jitter_ns = noisy.slave_jitter_ns = 40'000;
  LockRun plain, windowed, noisy_plain, noisy_windowed;
  windowed.lock = noisy_windowed.lock = PhaseLock(static_cast<std::uint64_t>(kPeriod), kWindow);
  simulate(tailed, 20000, plain, 4000);
  simulate(tailed, 20000, windowed, 4000);
  simulate(noisy, 8000, noisy_plain, 4000, 2);
  simulate(noisy, 8000, noisy_windowed, 4000, 2);
  for (const LockRun* r : {&plain, &windowed, &noisy_plain, &noisy_windowed})
    ASSERT_EQ(r->lock.state(), LockState::kLocked) << r->lock.report(true).text();
  EXPECT_LT(plain.lock.margin_ns(), kWindow / 2);
  EXPECT_EQ(windowed.lock.margin_ns(), kWindow / 2);
  EXPECT_NEAR(median(windowed.waits), kWindow / 2, 0.2 * kWindow / 2);
  std::printf("misses: %llu without the window, %llu with it; noisy margins %.0f and %.0f us\n",
              static_cast<unsigned long long>(plain.lock.misses()),
              static_cast<unsigned long long>(windowed.lock.misses()), noisy_plain.lock.margin_ns() * 1e-3,
              noisy_windowed.lock.margin_ns() * 1e-3);
  EXPECT_LT(windowed.lock.misses() * 4, plain.lock.misses());
  // Jitter that needs a wider margin than half the window gets it.
  EXPECT_GT(noisy_windowed.lock.margin_ns(), kWindow / 2);
  EXPECT_NEAR(noisy_windowed.lock.margin_ns(), noisy_plain.lock.margin_ns(),
              0.2 * noisy_plain.lock.margin_ns());
}

TEST(PhaseLock, TheSlavesWindowIsReadFromItsWelcomeAndAnImplausibleOneIsIgnored) {
  protocol::Welcome w;
  w.control_period_ns = 1'000'000;
  EXPECT_EQ(slave_demand_window_ns(w), 0u);  // an older slave, or one that waits for its tick
  w.parameters = {{"mass_kg", 0.05}, {"demand_window_s", 250e-6}, {"max_demand", 9.0}};
  EXPECT_EQ(slave_demand_window_ns(w), 250'000u);
  for (const double bad : {-1e-6, 600e-6, 1e9}) {
    w.parameters[1].second = bad;
    EXPECT_EQ(slave_demand_window_ns(w), 0u) << bad << " s";
  }
}

TEST(PhaseLock, GivesUpAndFreeRunsWhenArrivalsJitterByMostOfAPeriod) {
  Link link;
  link.master_jitter_ns = link.slave_jitter_ns = 400'000;
  LockRun run;
  simulate(link, PhaseLock::kAcquireLimit + 2000, run, 0, 3);
  EXPECT_EQ(run.lock.state(), LockState::kFree);
  EXPECT_EQ(run.lock.problem(), LockProblem::kTooNoisy);
}

TEST(PhaseLock, ReacquiresAfterARestartAtAnotherPhase) {
  Link link;
  LockRun run;
  simulate(link, 3000, run, 3000);
  ASSERT_EQ(run.lock.state(), LockState::kLocked);
  // A reconnect to a slave whose tick is elsewhere now.
  run.lock.restart();
  EXPECT_EQ(run.lock.state(), LockState::kFree);
  Link moved = link;
  moved.slave_start_ns = 0.81 * kPeriod;
  LockRun again;
  again.lock = run.lock;
  simulate(moved, 3000, again, 1500, 4);
  EXPECT_EQ(again.lock.state(), LockState::kLocked);
  EXPECT_EQ(again.lock.locks(), 2u);
  EXPECT_LT(median(again.waits), 2.0 * again.lock.margin_ns());
}

}  // namespace
}  // namespace forcelink::master
