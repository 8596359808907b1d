// The perceptual deadband as the daemons run it (docs/DATA_REDUCTION.md): forcelink-master and
// forcelink-slave in real time over loopback on the default scalpel task with the shipped floors, k = 10 %
// both ways, over 12 s (about 13 s): no watchdog trip; from the slave's own count at least 85 % fewer
// feedback frames; the master's demand frames exactly what the codec decides on its recorded F_s (the share
// over the whole task is scripts/deadband-trial's, below 12 s it is the trajectory's). d and x are printed, not bounded here: over a short real-time trial
// they are not reproducible to 10 % even at k = 0 (two k = 0 pairs run side by side read d 13.2 and 6.5 mm,
// x 8.80 and 8.76 mm), so "within 10 % of k = 0" is held on the deterministic trials of the ten operators
// (DeadbandStudy.TenPercentKeepsTheTenOperatorsDAndXWithinTenPercentOfKZero). Then the slave killed
// mid-trial: no row without feedback renders force, and the trial ends in such rows (about 3 s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>

#include "analysis/metrics.hpp"
#include "analysis/recording.hpp"
#include "common/app/child_process.hpp"
#include "common/codec/deadband_messages.hpp"
#include "common/model/task.hpp"
#include "common/net/frame_socket.hpp"
#include "common/trial/deadband_link.hpp"
#include "master/control/master_controller.hpp"
#include "support/host_stall_witness.hpp"
#include "support/process_helpers.hpp"

namespace forcelink {
namespace {

using namespace std::chrono_literals;
using Process = ChildProcess;
using testing::binary;
using testing::temp_file;
using testing::temp_text;

// The floors of configs/master-scalpel.yaml and configs/slave-scalpel.yaml (docs/DATA_REDUCTION.md).
constexpr double kMasterFloor = 0.01, kSlaveFloor = 0.005;

/// One master and its slave, both with `deadband: {k: K}` (0: the configs without it).
struct Pair {
  explicit Pair(double k) : k_(k) {}
  [[nodiscard]] double k() const { return k_; }
  std::uint16_t port = free_port();
  std::string address = "127.0.0.1:" + std::to_string(port);
  std::string csv = temp_file("deadband_" + std::to_string(port) + ".csv");
  std::unique_ptr<Process> slave, master;

  void start(double duration_s) {
    const std::string k = "  k: " + std::to_string(k_) + "\n";
    const std::string master_yaml = "deadband:\n" + k + "  floor: " + std::to_string(kMasterFloor) + "\n";
    const std::string slave_yaml = "deadband:\n" + k + "  floor: " + std::to_string(kSlaveFloor) + "\n";
    // Both daemons at device priority where the run may (root, as CI): a lab runs them so, and beside a busy
    // loop per core (`--stress`) at normal priority they missed 164 deadlines and the watchdog tripped twice.
    using forcelink::testing::at_device_priority;
    slave = std::make_unique<Process>(at_device_priority({binary("slave/forcelink-slave"), "--config",
                                                          temp_text("deadband_slave.yaml", slave_yaml),
                                                          "--listen", address, "--log-level", "info"}),
                                      temp_file("deadband_slave_" + std::to_string(port) + ".log"));
    ASSERT_TRUE(wait_for_port(port, 5s)) << slave->log();
    master = std::make_unique<Process>(
        at_device_priority({binary("master/forcelink-master"), "--config",
                            temp_text("deadband_master.yaml", master_yaml), "--slave", address, "--record",
                            csv, "--duration", std::to_string(duration_s), "--log-level", "warn"}),
        temp_file("deadband_master_" + std::to_string(port) + ".log"));
  }

 private:
  double k_;
};

/// The numbers a summary line names after `label`, e.g. "ticks 6000".
std::vector<unsigned long long> numbers_after(const std::string& log, const std::string& pattern) {
  std::smatch m;
  std::vector<unsigned long long> out;
  if (!std::regex_search(log, m, std::regex(pattern))) return out;
  for (std::size_t i = 1; i < m.size(); ++i) out.push_back(std::stoull(m[i].str()));
  return out;
}

analysis::TrialMetrics metrics_of(const std::string& csv) {
  return analysis::compute_metrics(analysis::read_recording(csv).rows, TaskConfig{});
}

/// What the master's F_s codec (k, the shipped floor, the default keep-alive interval, 1 kHz) sends for the
/// F_s and engagement of each row of a recording, as the real-time link offers them.
DeadbandCounts demand_codec_on(const std::string& csv, double k) {
  DeadbandConfig config;
  config.k = k;
  config.floor = kMasterFloor;
  DeadbandSender<protocol::ForceDemand> codec(config, 1000.0);
  for (const TrialRow& row : analysis::read_recording(csv).rows) {
    protocol::ForceDemand d;
    d.force_n = row.demand_n;
    d.engaged = row.engagement == static_cast<std::uint8_t>(master::Engagement::kEnabled);
    (void)codec.offer(d);
  }
  DeadbandCounts c;
  c.ticks = codec.codec().ticks();
  c.demand_samples = codec.codec().samples();
  c.demand_keepalives = codec.codec().keepalives();
  return c;
}

/// Whether the trial's watchdog trips are the host's doing: it held a core at least as long as the link's
/// margin (the 25 ms watchdog less the 10 ms keep-alive interval a healthy sparse link may already be
/// silent for). Such a trial gives no verdict; a trip without such a hold fails the test.
bool trips_explained_by_the_host(const std::string& log, const testing::HostStallWitness& witness,
                                 int attempt) {
  constexpr auto kLinkMargin = 15ms;
  if (numbers_after(log, R"(watchdog trips (\d+))") == std::vector<unsigned long long>{0}) return false;
  if (witness.longest_stall() < kLinkMargin) return false;
  std::printf("attempt %d: the host held a core for %lld ms and the watchdog tripped: no verdict\n", attempt,
              static_cast<long long>(witness.longest_stall().count() / 1000));
  return true;
}

TEST(DeadbandProcesses, TenPercentInRealTimeSendsTheCodecsDecisionsAndNoWatchdogTrips) {
  // The approach at the start sends more than the cut: 8 s of it read 85.2 % in lockstep, 12 s 85.9 %.
  constexpr double kSeconds = 12;
  constexpr int kAttempts = 3;
  for (int attempt = 1;; ++attempt) {
    testing::HostStallWitness witness;
    Pair sparse(0.10);
    ASSERT_NO_FATAL_FAILURE(sparse.start(kSeconds));
    ASSERT_EQ(sparse.master->wait(30s), 0) << sparse.master->log();
    const std::string log = sparse.master->log();
    std::printf("%s\n", log.c_str());
    if (trips_explained_by_the_host(log, witness, attempt)) {
      sparse.slave->signal(SIGTERM);
      if (attempt < kAttempts) continue;
      GTEST_SKIP() << "in each of " << kAttempts << " attempts the host held a core past the link's margin";
    }
    // The master's own counts: its demands, and the slave's frames as they arrived.
    const auto ticks = numbers_after(log, R"(ticks (\d+))");
    const auto demands = numbers_after(log, R"(demands (\d+) samples \+ (\d+) keep-alives)");
    const auto feedback = numbers_after(log, R"(feedback (\d+) \+ (\d+))");
    ASSERT_EQ(ticks.size(), 1u) << log;
    ASSERT_EQ(demands.size(), 2u) << log;
    ASSERT_EQ(feedback.size(), 2u) << log;
    EXPECT_GT(ticks[0], 5000u) << "the trial ran too short to say anything";
    // Master -> slave: the real-time codec's frames are the codec's decisions on the F_s and engagement the
    // master recorded, tick by tick. The share they drop is not bounded over these 12 s: it is the
    // trajectory's (how long the operator's F_s stays small beside its motor noise), and the real-time
    // trajectory differs run to run — seven runs read 84.2 to 85.9 % — while over the whole task it is 86.1
    // and 86.3 % (`scripts/deadband-trial`, docs/DATA_REDUCTION.md) and 86.6 % over the ten operators'
    // deterministic trials, where `DeadbandStudy.*` holds it to 85 %.
    const DeadbandCounts replayed = demand_codec_on(sparse.csv, sparse.k());
    EXPECT_EQ(demands[0], replayed.demand_samples);
    EXPECT_EQ(demands[1], replayed.demand_keepalives);
    EXPECT_EQ(ticks[0], replayed.ticks);
    EXPECT_EQ(numbers_after(log, R"(watchdog trips (\d+))"), std::vector<unsigned long long>{0});
    // The slave's own count of what it sent, logged when the master left.
    ASSERT_TRUE(testing::wait_for_log(*sparse.slave, "F_e deadband:", 5s)) << sparse.slave->log();
    const auto sent = numbers_after(sparse.slave->log(),
                                    R"(F_e deadband: (\d+) ticks, (\d+) samples and (\d+) keep-alives)");
    ASSERT_EQ(sent.size(), 3u) << sparse.slave->log();
    EXPECT_LE(sent[1] + sent[2], sent[0] * 15 / 100) << "slave -> master: fewer than 85 % dropped";
    EXPECT_LE(feedback[0] + feedback[1], sent[1] + sent[2]) << "the master heard more than the slave sent";
    const analysis::TrialMetrics m = metrics_of(sparse.csv);
    std::printf(
        "k = 10 %%: d %.3f mm, x %.3f mm; frames %llu + %llu demands over %llu master ticks, %llu + %llu "
        "feedback over %llu slave ticks\n",
        m.mean_d_mm, m.mean_x_mm, demands[0], demands[1], ticks[0], sent[1], sent[2], sent[0]);
    sparse.slave->signal(SIGTERM);
    return;
  }
}

TEST(DeadbandProcesses, KillingTheSlaveMidTrialZeroesTheRenderedForceOnTheFirstRowWithoutFeedback) {
  Pair p(0.10);
  ASSERT_NO_FATAL_FAILURE(p.start(3));
  ASSERT_TRUE(testing::wait_for_log(*p.slave, "takes control", 20s)) << p.slave->log();
  std::this_thread::sleep_for(1000ms);
  p.slave->signal(SIGKILL);
  p.slave->wait(5s);
  ASSERT_EQ(p.master->wait(15s), 0) << p.master->log();
  const auto rec = analysis::read_recording(p.csv);
  ASSERT_FALSE(rec.rows.empty());
  ASSERT_FALSE(rec.rows.back().link_ok) << "the master never noticed the slave dying";
  // The loss: the run of rows without feedback that the trial ends in (a loaded host may have let the
  // feedback age past the watchdog for a few rows before, and come back).
  std::size_t lost = rec.rows.size();
  while (lost > 0 && !rec.rows[lost - 1].link_ok) --lost;
  ASSERT_GT(lost, 0u) << "no row ever had feedback";
  // The last row before the loss acted on feedback within the watchdog and the master's own keep-alive
  // silence (25 + 10 ms); no row without feedback renders any force, from the loss on and anywhere before.
  EXPECT_GE(rec.rows[lost - 1].age_us, 0.0);
  EXPECT_LE(rec.rows[lost - 1].age_us, 35e3);
  std::size_t earlier_gaps = 0;  // rows without feedback between the first with it and the loss
  bool had_feedback = false;
  for (std::size_t i = 0; i < rec.rows.size(); ++i) {
    had_feedback |= rec.rows[i].link_ok;
    if (rec.rows[i].link_ok) continue;
    earlier_gaps += had_feedback && i < lost ? 1 : 0;
    for (double f : rec.rows[i].operator_force_n) ASSERT_EQ(f, 0.0) << "row " << i;
  }
  std::printf("rows after the loss: %zu, all at zero force (and %zu rows without feedback before it)\n",
              rec.rows.size() - lost, earlier_gaps);
}

}  // namespace
}  // namespace forcelink
