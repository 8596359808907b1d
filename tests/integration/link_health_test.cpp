// Link health under congestion and dead peers, with real processes and real sockets: force from fresh data
// only, bounded queues down to the kernel, a controller slot that frees itself, observers that cannot crowd
// out control, accept errors that back off, a shutdown with a deadline. Where the failure needs two hosts
// (a pulled cable, a throttled link) the daemons run in two network namespaces joined by a veth pair.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "analysis/recording.hpp"
#include "common/app/child_process.hpp"
#include "common/net/frame_socket.hpp"
#include "common/net/handshake.hpp"
#include "support/netns.hpp"
#include "support/process_helpers.hpp"

namespace forcelink {
namespace {

using namespace std::chrono_literals;
using testing::binary;
using testing::NetnsPair;
using testing::temp_file;
using testing::temp_text;
using Clock = std::chrono::steady_clock;

constexpr double kWatchdogUs = 25'000;  // the default watchdog_ms of both daemons

boost::asio::ip::tcp::endpoint loopback(std::uint16_t port) {
  return {boost::asio::ip::make_address("127.0.0.1"), port};
}

std::unique_ptr<ChildProcess> start_slave(const std::vector<std::string>& argv, const std::string& log) {
  return std::make_unique<ChildProcess>(argv, temp_file(log));
}

std::vector<std::string> slave_argv(const std::string& listen, const std::string& config = "") {
  std::vector<std::string> a{binary("slave/forcelink-slave"), "--listen", listen, "--allow-remote",
                             "--insecure"};
  if (!config.empty()) a.insert(a.end(), {"--config", config});
  return a;
}

std::vector<std::string> master_argv(const std::string& slave, const std::string& record, double duration_s) {
  return {binary("master/forcelink-master"), "--slave",     slave, "--record", record, "--duration",
          std::to_string(duration_s),        "--log-level", "warn"};
}

/// Tries to take control of the slave at `endpoint` every 100 ms until a Welcome comes or `limit` passes.
/// Returns the time it took, or nothing.
std::optional<Clock::duration> time_to_control(const boost::asio::ip::tcp::endpoint& endpoint,
                                               Clock::duration limit) {
  const auto start = Clock::now();
  while (Clock::now() - start < limit) {
    try {
      FrameSocket s(endpoint, 500ms);
      s.send(make_hello(protocol::Role::kController, protocol::Mode::kRealtime, 0, "second-master"));
      if (auto reply = s.receive(500ms)) {
        if (std::holds_alternative<protocol::Welcome>(reply->message)) return Clock::now() - start;
      }
    } catch (const std::exception&) {
    }
    std::this_thread::sleep_for(100ms);
  }
  return std::nullopt;
}

// --- age, not arrival --------------------------------------------------------------------------------------

TEST(LinkHealth, AThrottledLinkNeverRendersForceOnStaleData) {
  NetnsPair net;
  if (!net.ok()) GTEST_SKIP() << "network namespaces unavailable: " << net.why_not();
  // 1 Mbit/s each way is less than the 1 kHz stream needs: the link congests, and its queues delay data.
  ASSERT_TRUE(net.throttle(net.a(), "rate 1mbit burst 8kb latency 50ms"));
  ASSERT_TRUE(net.throttle(net.b(), "rate 1mbit burst 8kb latency 50ms"));
  const std::string address = NetnsPair::kAddressB + ":7700";
  auto slave = start_slave(net.exec_in(net.b(), slave_argv(address)), "throttled_slave.log");
  std::this_thread::sleep_for(500ms);
  const std::string csv = temp_file("throttled.csv");
  ChildProcess master(net.exec_in(net.a(), master_argv(address, csv, 4)), temp_file("throttled_master.log"));
  ASSERT_EQ(master.wait(20s), 0) << master.log();
  const auto rec = analysis::read_recording(csv);
  std::size_t stale = 0;
  for (std::size_t i = 0; i < rec.rows.size(); ++i) {
    const auto& r = rec.rows[i];
    const bool old = r.age_us < 0 || r.age_us > kWatchdogUs;
    stale += old;
    if (old) {
      EXPECT_EQ(r.link_ok, 0) << "row " << i << " counts " << r.age_us << " us old feedback as fresh";
      for (double f : r.operator_force_n) ASSERT_EQ(f, 0.0) << "row " << i << ": force on stale data";
    }
  }
  EXPECT_GT(stale, 0u) << "the throttle never delayed the feedback past the watchdog: the test shows nothing";
  EXPECT_NE(master.log().find("stale renders 0"), std::string::npos) << master.log();
}

TEST(LinkHealth, AMasterPausedBySigstopDoesNotEngageOnOldFeedback) {
  const std::uint16_t port = free_port();
  auto slave = start_slave(slave_argv("127.0.0.1:" + std::to_string(port)), "paused_slave.log");
  ASSERT_TRUE(wait_for_port(port, 5s)) << slave->log();
  const std::string csv = temp_file("paused.csv");
  ChildProcess master(master_argv("127.0.0.1:" + std::to_string(port), csv, 7), temp_file("paused.log"));
  std::this_thread::sleep_for(2s);
  master.signal(SIGSTOP);
  std::this_thread::sleep_for(3s);  // the slave's feedback piles up in the master's socket meanwhile
  master.signal(SIGCONT);
  ASSERT_EQ(master.wait(15s), 0) << master.log();
  const auto rec = analysis::read_recording(csv);
  // The row after the pause: the loop skipped the deadlines it slept through, and its time says so.
  const auto resumed =
      std::find_if(rec.rows.begin(), rec.rows.end(), [](const auto& r) { return r.missed > 1000; });
  ASSERT_NE(resumed, rec.rows.end()) << "no row records the pause";
  EXPECT_GT(resumed->t_s - (resumed - 1)->t_s, 2.5) << "t_s must be the true time";
  for (auto it = resumed; it != rec.rows.end() && it - resumed < 2000; ++it) {
    if (it->engagement == 2) {
      EXPECT_TRUE(it->age_us >= 0 && it->age_us <= kWatchdogUs)
          << "row " << (it - rec.rows.begin()) << " engaged on " << it->age_us << " us old feedback";
    }
    if (it->age_us < 0 || it->age_us > kWatchdogUs) {
      for (double f : it->operator_force_n) ASSERT_EQ(f, 0.0);
    }
  }
  EXPECT_EQ(resumed->engagement, 0) << "the first tick after the pause acted on the backlog";
  EXPECT_GT(rec.rows.back().t_s, 6.9) << "--duration is wall time";
}

// --- closing means closed ----------------------------------------------------------------------------------

struct PulledCable {
  NetnsPair net;
  std::string address = NetnsPair::kAddressB + ":7700";
  std::unique_ptr<ChildProcess> slave, master;

  /// A slave (idle timeout 2 s) on host b, a real-time master on host a; then a's cable is pulled.
  void start() {
    const std::string config = temp_text("pulled.yaml", "idle_timeout_s: 2\n");
    slave = start_slave(net.exec_in(net.b(), slave_argv(address, config)), "pulled_slave.log");
    std::this_thread::sleep_for(500ms);
    master = std::make_unique<ChildProcess>(
        net.exec_in(net.a(), master_argv(address, temp_file("pulled.csv"), 30)),
        temp_file("pulled_master.log"));
    // Until the master holds control (seconds on a loaded machine), then a little feedback on the way.
    ASSERT_TRUE(testing::wait_for_log(*slave, "takes control", 10s)) << slave->log() << master->log();
    std::this_thread::sleep_for(300ms);
    ASSERT_TRUE(net.set_link(net.a(), false));
  }
};

TEST(LinkHealth, AHalfOpenControllerFreesTheSlotWithinTheIdleTimeoutPlusOneSecond) {
  PulledCable cable;
  if (!cable.net.ok()) GTEST_SKIP() << "network namespaces unavailable: " << cable.net.why_not();
  ASSERT_NO_FATAL_FAILURE(cable.start());
  // A second master on the slave's own host tries to take control from the moment the cable is pulled.
  std::optional<Clock::duration> took;
  std::thread second([&] {
    if (cable.net.enter(cable.net.b()))
      took = time_to_control({boost::asio::ip::make_address(NetnsPair::kAddressB), 7700}, 6s);
  });
  second.join();
  ASSERT_TRUE(took.has_value()) << "the dead controller kept the slot:\n" << cable.slave->log();
  EXPECT_LE(std::chrono::duration<double>(*took).count(), 2.0 + 1.0) << cable.slave->log();
}

TEST(LinkHealth, SigtermEndsASlaveWhoseControllerIsUnreachableWithinOneSecond) {
  PulledCable cable;
  if (!cable.net.ok()) GTEST_SKIP() << "network namespaces unavailable: " << cable.net.why_not();
  ASSERT_NO_FATAL_FAILURE(cable.start());
  std::this_thread::sleep_for(300ms);  // feedback piles up towards the dead peer
  const auto sent = Clock::now();
  cable.slave->signal(SIGTERM);
  const int status = cable.slave->wait(3s);
  const double took = std::chrono::duration<double>(Clock::now() - sent).count();
  EXPECT_EQ(status, 0) << cable.slave->log();
  EXPECT_LT(took, 1.0) << cable.slave->log();
}

// --- control first -----------------------------------------------------------------------------------------

void raise_descriptor_limit(rlim_t wanted) {
  rlimit r{};
  ::getrlimit(RLIMIT_NOFILE, &r);
  r.rlim_cur = std::min(std::max(r.rlim_cur, wanted), r.rlim_max);
  ::setrlimit(RLIMIT_NOFILE, &r);
}

TEST(LinkHealth, ObserversThatNeverReadCannotCrowdOutTheController) {
  raise_descriptor_limit(4096);
  const std::uint16_t port = free_port();
  auto slave = start_slave(slave_argv("127.0.0.1:" + std::to_string(port)), "crowd_slave.log");
  ASSERT_TRUE(wait_for_port(port, 5s)) << slave->log();
  std::vector<std::unique_ptr<FrameSocket>> crowd;
  for (int i = 0; i < 1500; ++i) {
    crowd.push_back(std::make_unique<FrameSocket>(loopback(port), 2000ms));
    crowd.back()->send(make_hello(protocol::Role::kObserver, protocol::Mode::kRealtime, 0, "never-reads"));
  }
  std::this_thread::sleep_for(1s);
  const std::string csv = temp_file("crowd.csv");
  ChildProcess master(master_argv("127.0.0.1:" + std::to_string(port), csv, 3),
                      temp_file("crowd_master.log"));
  ASSERT_EQ(master.wait(20s), 0) << master.log();  // it got its Welcome
  const auto rec = analysis::read_recording(csv);
  // Ran to its end on the recording's clock (a loaded host skips deadlines, so fewer rows than 3000).
  ASSERT_GT(rec.rows.size(), 1000u);
  EXPECT_GT(rec.rows.back().t_s, 2.9);
  std::size_t fresh = 0;
  std::vector<double> rtt;
  for (std::size_t i = 100; i < rec.rows.size(); ++i) {  // after the handshake's first round trips
    fresh += rec.rows[i].link_ok;
    rtt.push_back(rec.rows[i].rtt_us);
  }
  // Fresh: feedback younger than the master's watchdog, the link's own criterion. Crowded out, the controller
  // would get none; a loaded host's stalls cost it some (12 % beside another suite), so more than half. The
  // round trip is printed, not bounded: a loaded host sets it (bench/ measures it against a baseline).
  EXPECT_GT(static_cast<double>(fresh), 0.5 * static_cast<double>(rtt.size()));
  std::nth_element(rtt.begin(), rtt.begin() + static_cast<std::ptrdiff_t>(rtt.size() / 2), rtt.end());
  std::printf("median round trip beside 1500 observers: %.0f us\n", rtt[rtt.size() / 2]);
  EXPECT_NE(slave->log().find("server full"), std::string::npos) << "observers past the cap were not refused";
}

TEST(LinkHealth, AnObserverThatPausesGetsTheLatestStateNotABacklog) {
  const std::uint16_t port = free_port();
  auto slave = start_slave(slave_argv("127.0.0.1:" + std::to_string(port)), "pause_observer.log");
  ASSERT_TRUE(wait_for_port(port, 5s)) << slave->log();
  FrameSocket view(loopback(port), 2000ms);
  view.set_receive_buffer(4096);  // a live view keeps its own queue short; the slave must keep its own too
  view.send(make_hello(protocol::Role::kObserver, protocol::Mode::kRealtime, 0, "pausing-view"));
  ASSERT_TRUE(view.receive(2000ms).has_value());  // the Welcome
  std::this_thread::sleep_for(3s);                // not reading
  std::uint64_t previous = 0;
  std::size_t backlog = 0;
  for (int i = 0; i < 20000; ++i) {
    auto m = view.receive(1000ms);
    ASSERT_TRUE(m.has_value());
    const auto* fb = std::get_if<protocol::EnvFeedback>(&m->message);
    if (!fb) continue;
    if (previous != 0 && fb->slave_tick > previous + 1000) break;  // the jump over the pause: fresh data
    previous = fb->slave_tick;
    ++backlog;
  }
  EXPECT_LT(backlog, 200u) << "frames of the past delivered after a 3 s pause (3000 with unbounded queues)";
}

TEST(LinkHealth, RunningOutOfDescriptorsBacksOffAndKeepsServing) {
  const std::uint16_t port = free_port();
  // One host's connections before their Hello are 16 by default (max_pending_per_source), and a 17th closes
  // the oldest: the flood of one host below could then never exhaust 40 descriptors. Its budget is raised so
  // that the 80 connections are held, as from many hosts.
  const std::string config = testing::temp_text("emfile_slave.yaml", "max_pending_per_source: 64\n");
  const std::string cmd = "ulimit -n 40 && exec " + binary("slave/forcelink-slave") + " --config " + config +
                          " --listen 127.0.0.1:" + std::to_string(port);
  ChildProcess slave({"/bin/sh", "-c", cmd}, temp_file("emfile_slave.log"));
  ASSERT_TRUE(wait_for_port(port, 5s)) << slave.log();
  FrameSocket watcher(loopback(port), 2000ms);
  watcher.send(make_hello(protocol::Role::kObserver, protocol::Mode::kRealtime, 0, "watcher"));
  ASSERT_TRUE(watcher.receive(2000ms).has_value());
  std::vector<std::unique_ptr<FrameSocket>> flood;
  for (int i = 0; i < 80; ++i) flood.push_back(std::make_unique<FrameSocket>(loopback(port), 2000ms));
  // 1000 frames of the session it had, counted (at least 1 s of the slave's 1 kHz loop, however slowly a
  // loaded host delivers them); meanwhile a slave spinning on accept errors would take a whole core.
  const double cpu_before = testing::cpu_seconds(slave.pid());
  const auto t0 = Clock::now();
  std::size_t frames = 0;
  while (frames < 1000 && Clock::now() - t0 < 20s)
    if (auto m = watcher.receive(100ms)) frames += std::holds_alternative<protocol::EnvFeedback>(m->message);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu = testing::cpu_seconds(slave.pid()) - cpu_before;
  EXPECT_EQ(frames, 1000u) << "the session it had was not served meanwhile";
  EXPECT_LT(cpu, 0.5 * wall) << "the slave spun on accept errors (" << wall << " s of wall time)";
  const std::string log = slave.log();
  std::size_t lines = 0;
  for (std::size_t at = 0; (at = log.find("accept failed", at)) != std::string::npos; ++at) ++lines;
  EXPECT_GE(lines, 1u) << "the test never ran the slave out of descriptors:\n" << log;
  EXPECT_LE(static_cast<double>(lines), wall + 2.0) << "accept errors are logged at most once a second";
}

// --- observers after a lockstep controller -----------------------------------------------------------------

TEST(LinkHealth, ObserversGetTheRealtimeStreamBackAfterALockstepController) {
  const std::uint16_t port = free_port();
  auto slave = start_slave(slave_argv("127.0.0.1:" + std::to_string(port)), "lockstep_then_rt.log");
  ASSERT_TRUE(wait_for_port(port, 5s)) << slave->log();
  FrameSocket view(loopback(port), 2000ms);
  view.send(make_hello(protocol::Role::kObserver, protocol::Mode::kRealtime, 0, "view"));
  {
    FrameSocket replay(loopback(port), 2000ms);
    replay.send(make_hello(protocol::Role::kController, protocol::Mode::kLockstep, 0, "replay"));
    ASSERT_TRUE(replay.receive(2000ms).has_value());
    for (int i = 0; i < 10; ++i) {
      replay.send(protocol::ForceDemand{});
      ASSERT_TRUE(replay.receive(2000ms).has_value());
    }
    replay.send(protocol::Bye{"done"});
  }
  std::this_thread::sleep_for(200ms);
  // 300 frames of the real-time stream, counted (however slowly a loaded host delivers them).
  std::size_t realtime = 0;
  const auto t0 = Clock::now();
  while (realtime <= 300 && Clock::now() - t0 < 20s)
    if (auto m = view.receive(100ms))
      if (const auto* fb = std::get_if<protocol::EnvFeedback>(&m->message)) realtime += fb->slave_tick > 10;
  EXPECT_GT(realtime, 300u) << slave->log();
}

}  // namespace
}  // namespace forcelink
