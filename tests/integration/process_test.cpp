// forcelink-master and forcelink-slave as real processes: killed, stalled and restarted under a running
// real-time trial, with the recording as the witness of what the operator felt.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analysis/recording.hpp"
#include "common/app/child_process.hpp"
#include "common/net/frame_socket.hpp"
#include "common/net/handshake.hpp"
#include "support/process_helpers.hpp"

namespace forcelink {
namespace {

using namespace std::chrono_literals;
using Process = ChildProcess;
using testing::binary;
using testing::temp_file;

struct Daemons {
  std::uint16_t port = free_port();
  std::string address = "127.0.0.1:" + std::to_string(port);
  std::unique_ptr<Process> slave;

  void start_slave(const std::string& log_level = "warn") {
    slave = std::make_unique<Process>(
        std::vector<std::string>{binary("slave/forcelink-slave"), "--listen", address, "--log-level", log_level},
        temp_file("slave_" + std::to_string(port) + ".log"));
    ASSERT_TRUE(wait_for_port(port, 5s)) << slave->log();
  }
  /// Until a master has control (a slave started at "info" logs it): a fault injected before the link is up
  /// tests nothing, and a loaded host can take seconds to start a master.
  void wait_for_control() const {
    ASSERT_TRUE(testing::wait_for_log(*slave, "takes control", 20s)) << slave->log();
  }
  [[nodiscard]] pid_t slave_pid() const { return slave->pid(); }
  std::unique_ptr<Process> start_master(const std::string& record, double duration_s) {
    return std::make_unique<Process>(
        std::vector<std::string>{binary("master/forcelink-master"), "--slave", address, "--record", record,
                                 "--duration", std::to_string(duration_s), "--log-level", "warn"},
        temp_file("master_" + std::to_string(port) + ".log"));
  }
};

/// The first row without a healthy link after the link was first up (0: none).
std::size_t first_outage(const analysis::Recording& rec) {
  std::size_t i = 0;
  while (i < rec.rows.size() && !rec.rows[i].link_ok) ++i;
  for (; i < rec.rows.size(); ++i)
    if (!rec.rows[i].link_ok) return i;
  return 0;
}

/// [s] from the first row that held the last fresh feedback to row `lost`, on the master's clock. A row's
/// age_us is its tick's time minus the echoed send time of the feedback it held, so while one feedback is
/// held (the slave's position unchanged, the age not falling) the age grows by the true time between rows.
/// t_s counts deadlines instead: a tick preempted after it woke is recorded at its deadline's time, which
/// once made a 25 ms silence read as 31 ms.
double silence_before(const analysis::Recording& rec, std::size_t lost) {
  const auto age_s = [&](std::size_t i) { return rec.rows[i].age_us * 1e-6; };
  const auto same_feedback = [&](std::size_t i) {
    return rec.rows[i].slave_position_m == rec.rows[i - 1].slave_position_m && age_s(i - 1) >= 0 &&
           age_s(i) >= age_s(i - 1);
  };
  std::size_t fresh = lost - 1;
  while (fresh > 0 && same_feedback(fresh)) --fresh;
  // Row `lost` still holds that feedback after a stall; after a closed connection it holds none (age −1),
  // and the last tick before it is one period earlier.
  if (age_s(lost) >= 0) return age_s(lost) - age_s(fresh);
  return age_s(lost - 1) - age_s(fresh) + (rec.rows[lost].t_s - rec.rows[lost - 1].t_s);
}

/// The master's watchdog judged row by row: the row before `lost` rendered on feedback no older than the
/// watchdog, and row `lost` (zero force) holds none or older feedback. So force stopped on the first tick
/// that found the feedback stale, however late a loaded host ran that tick: a wall-clock bound on the
/// silence would count the host's delay too (a preempted tick once read 34 ms against 26).
void expect_stops_on_the_first_stale_row(const analysis::Recording& rec, std::size_t lost) {
  constexpr double kWatchdogS = 0.025;
  const double before = rec.rows[lost - 1].age_us * 1e-6, at = rec.rows[lost].age_us * 1e-6;
  EXPECT_TRUE(rec.rows[lost - 1].link_ok);
  EXPECT_GE(before, 0.0) << "row " << lost - 1 << " rendered without feedback";
  EXPECT_LE(before, kWatchdogS + 1e-9) << "row " << lost - 1 << " rendered on stale feedback";
  if (at >= 0) {
    EXPECT_GT(at, kWatchdogS - 1e-9) << "row " << lost << " dropped feedback the watchdog allows";
  }
  std::printf("silence before the zero: %.1f ms (the watchdog's 25 plus the host's delay)\n",
              1e3 * silence_before(rec, lost));
}

// SIGHUP (the terminal closed) ends the trial as SIGTERM does; it used to kill the master (129, last row
// cut).
TEST(Processes, RecordingIsCompleteAfterSigtermOrSighup) {
  for (const int sig : {SIGTERM, SIGHUP}) {
    Daemons d;
    d.start_slave();
    const std::string csv = temp_file("signal" + std::to_string(sig) + ".csv");
    auto master = d.start_master(csv, 30);
    std::this_thread::sleep_for(1500ms);
    master->signal(sig);
    ASSERT_EQ(master->wait(5s), 0) << master->log();
    const auto log = master->log();
    EXPECT_NE(log.find("trial: signal"), std::string::npos) << log;
    const auto at = log.find("ticks ");
    ASSERT_NE(at, std::string::npos) << log;
    const unsigned long ticks = std::stoul(log.substr(at + 6));
    const auto rec = analysis::read_recording(csv);
    EXPECT_FALSE(rec.facts.truncated_last_row);
    EXPECT_EQ(rec.rows.size(), ticks);  // one row per tick, none lost
    EXPECT_EQ(rec.facts.ended_by, "signal");
    // forcelink-analyze says so: the trial's time is not a completion time.
    Process analyze({binary("analysis/forcelink-analyze"), csv, "--json"}, temp_file("analyze.log"));
    ASSERT_EQ(analyze.wait(10s), 0) << analyze.log();
    EXPECT_NE(analyze.log().find("\"ended_by\": \"signal\""), std::string::npos) << analyze.log();
    EXPECT_NE(analyze.log().find("\"task_finished\": false"), std::string::npos) << analyze.log();
  }
}

TEST(Processes, RecordingSurvivesSigkillLosingAtMostTheLastFlush) {
  Daemons d;
  d.start_slave();
  const std::string csv = temp_file("sigkill.csv");
  auto master = d.start_master(csv, 30);
  // Until the file holds a second of the trial (a loaded host took more than the 2 s once slept here to get
  // a sanitized master that far), then the kill.
  double seen_s = 0;
  for (int i = 0; i < 300 && seen_s <= 1.0; ++i) {
    std::this_thread::sleep_for(100ms);
    try {
      const analysis::Recording so_far = analysis::read_recording(csv);
      if (!so_far.rows.empty()) seen_s = so_far.rows.back().t_s;
    } catch (const std::exception&) {  // not yet written, or a header still in the buffer
    }
  }
  ASSERT_GT(seen_s, 1.0) << master->log();
  master->signal(SIGKILL);
  master->wait(5s);
  analysis::Recording rec;
  ASSERT_NO_THROW(rec = analysis::read_recording(csv));  // every complete row parses
  ASSERT_FALSE(rec.rows.empty());
  EXPECT_GE(rec.rows.back().t_s, seen_s);  // nothing flushed before the kill is lost
  EXPECT_EQ(rec.facts.ended_by, "");  // no end line: analysis says the ending is unknown
}

// A recording of 20 times the rows must not need more memory to analyze: rows are streamed. (Reading the
// whole file, as before, took twice its size.)
TEST(Processes, AnalyzeStreamsARecordingInMemoryIndependentOfItsLength) {
  const auto recording = [](const std::string& name, int rows) {
    const std::string path = temp_file(name);
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fprintf(f, "%s\n", kTrialCsvHeader.data());
    TrialRow r;
    r.contact = 1;
    for (int k = 0; k < rows; ++k) {
      r.t_s = 0.001 * (k + 1);
      r.slave_position_m = {-0.004 + 1e-7 * k, 0.05 * std::sin(r.t_s), 0.05 * std::cos(r.t_s)};
      r.master_position_m = r.slave_position_m;
      r.rtt_us = 123.456789;
      write_trial_row(f, r);
    }
    std::fprintf(f, "%s%s\n", kEndedByPrefix.data(), "task finished");
    std::fclose(f);
    return path;
  };
  const std::string small = recording("small.csv", 20'000), large = recording("large.csv", 400'000);
  const auto peak_kb = [](const std::string& csv) {
    Process analyze({binary("analysis/forcelink-analyze"), csv}, temp_file("analyze.log"));
    EXPECT_EQ(analyze.wait(60s), 0) << analyze.log();
    return analyze.peak_rss_kb();
  };
  const long small_kb = peak_kb(small), large_kb = peak_kb(large);
  std::printf("peak RSS of forcelink-analyze: %ld kB for 20 000 rows, %ld kB for 400 000 rows\n", small_kb,
              large_kb);
  EXPECT_GT(std::filesystem::file_size(large), 50'000'000u);
  EXPECT_LT(large_kb, small_kb + 4096) << "small " << small_kb << " kB, large " << large_kb << " kB";
  std::filesystem::remove(small);
  std::filesystem::remove(large);
}

TEST(Processes, MasterRendersZeroWhenTheSlaveDiesAndResumesOnlyAtRestAfterARestart) {
  Daemons d;
  d.start_slave("info");
  const std::string csv = temp_file("slave_killed.csv");
  auto master = d.start_master(csv, 6);
  ASSERT_NO_FATAL_FAILURE(d.wait_for_control());
  std::this_thread::sleep_for(1000ms);
  d.slave->signal(SIGKILL);
  d.slave->wait(5s);
  std::this_thread::sleep_for(1000ms);
  d.start_slave();  // the same address: the master reconnects with backoff
  ASSERT_EQ(master->wait(15s), 0) << master->log();
  const auto rec = analysis::read_recording(csv);

  const std::size_t lost = first_outage(rec);
  ASSERT_GT(lost, 0u) << "the master never noticed the slave dying";
  // Zero force on the operator from that very row on, for as long as the link is down.
  std::size_t back = lost;
  while (back < rec.rows.size() && !rec.rows[back].link_ok) {
    for (double f : rec.rows[back].operator_force_n) ASSERT_EQ(f, 0.0) << "row " << back;
    ++back;
  }
  ASSERT_LT(back, rec.rows.size()) << "the master never reconnected";
  expect_stops_on_the_first_stale_row(rec, lost);
  // After the reconnect the master aligns first and engages only with the handle at rest (|c·v| < 0.2 N).
  std::size_t enabled = back;
  while (enabled < rec.rows.size() && rec.rows[enabled].engagement != 2) {
    for (double f : rec.rows[enabled].demand_n) ASSERT_EQ(f, 0.0);
    ++enabled;
  }
  ASSERT_LT(enabled, rec.rows.size()) << "never engaged again";
  // The demand the engagement judged, c·v of the filtered velocity: the recorded v_m is the unfiltered one
  // the passivity ports see (issue 38), noisier, and read 0.206 and 0.211 N as c·|v_m| on a loaded host.
  const auto& f = rec.rows[enabled].demand_n;
  EXPECT_LT(std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]), 0.2);
}

TEST(Processes, MasterRendersZeroWithinTheWatchdogWhenTheSlaveStalls) {
  Daemons d;
  d.start_slave("info");
  const std::string csv = temp_file("slave_stalled.csv");
  auto master = d.start_master(csv, 4);
  ASSERT_NO_FATAL_FAILURE(d.wait_for_control());
  std::this_thread::sleep_for(1000ms);
  d.slave->signal(SIGSTOP);  // the socket stays open, nothing is read or written
  std::this_thread::sleep_for(500ms);
  d.slave->signal(SIGCONT);
  ASSERT_EQ(master->wait(10s), 0) << master->log();
  const auto rec = analysis::read_recording(csv);
  const std::size_t lost = first_outage(rec);
  ASSERT_GT(lost, 0u) << "the watchdog never tripped";
  for (double f : rec.rows[lost].operator_force_n) EXPECT_EQ(f, 0.0);
  // Not before the watchdog's time either: row `lost` holds feedback older than the watchdog (checked in
  // there). The rows' silence is only printed: it is measured from the last fresh feedback's own row, whose
  // age a late tick raises (19.84 ms once, against the 20 ms this test used to assert).
  expect_stops_on_the_first_stale_row(rec, lost);
}

TEST(Processes, SlaveExitsCleanlyOnSigterm) {
  Daemons d;
  d.start_slave();
  d.slave->signal(SIGTERM);
  EXPECT_EQ(d.slave->wait(5s), 0) << d.slave->log();
}

TEST(Processes, ABadConfigExitsWithStatus2NamingFileLineAndKey) {
  struct Case {
    std::string program, text, expected;
  };
  const std::vector<Case> cases = {
      {"slave/forcelink-slave", "rate_hz: 1000\nwatchdog_ms: -5\n", ":2: key 'watchdog_ms'"},
      {"slave/forcelink-slave", "rate_hz: 1000\nlisten: 127.0.0.1\n", ":2: key 'listen': expected HOST:PORT"},
      {"master/forcelink-master", "\nslave: 127.0.0.1:70000\n", ":2: key 'slave': port must be a number"},
      // Well formed but not resolvable: found when the daemon starts, still named by file and key.
      {"slave/forcelink-slave", "listen: no-such-host.invalid:7700\n", ".yaml:1: key 'listen': cannot resolve"},
  };
  for (const Case& c : cases) {
    const std::string cfg = testing::temp_text("bad.yaml", c.text);
    Process p({binary(c.program), "--config", cfg}, temp_file("bad.log"));
    EXPECT_EQ(p.wait(10s), 2) << c.text;
    EXPECT_NE(p.log().find(cfg), std::string::npos) << p.log();
    EXPECT_NE(p.log().find(c.expected), std::string::npos) << p.log();
  }
}

}  // namespace
}  // namespace forcelink

namespace forcelink {
namespace {

using testing::kSanitized;

std::string proc_status(pid_t pid, const std::string& key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + ":", 0) == 0) return line.substr(key.size() + 1);
  return "";
}

/// The signals a process has handlers for (SigCgt in /proc/PID/status), bit n−1 for signal n.
unsigned long long signals_caught(pid_t pid) {
  const std::string mask = proc_status(pid, "SigCgt");
  return mask.empty() ? 0 : std::stoull(mask, nullptr, 16);
}

long proc_number(pid_t pid, const std::string& key) {
  return std::stol(proc_status(pid, key));
}
std::size_t open_fds(pid_t pid) {
  std::size_t n = 0;
  for ([[maybe_unused]] auto& e : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd"))
    ++n;
  return n;
}

TEST(Processes, SlaveZeroesTheDemandWhenTheMasterIsKilledAndAcceptsAnother) {
  Daemons d;
  d.start_slave();
  auto master = d.start_master(temp_file("killed_master.csv"), 30);
  std::this_thread::sleep_for(1500ms);
  // An observer watches the slave's feedback while the master dies.
  FrameSocket watcher({boost::asio::ip::make_address("127.0.0.1"), d.port}, 2000ms);
  watcher.send(make_hello(protocol::Role::kObserver, protocol::Mode::kRealtime, 0, "watcher"));
  master->signal(SIGKILL);
  master->wait(5s);
  const auto killed = std::chrono::steady_clock::now();
  bool zeroed = false;
  while (!zeroed && std::chrono::steady_clock::now() - killed < 2s)
    if (auto m = watcher.receive(100ms))
      if (auto* fb = std::get_if<protocol::EnvFeedback>(&m->message)) zeroed = fb->demand_zeroed;
  EXPECT_TRUE(zeroed) << "the slave kept applying a dead master's demand";
  // The controller slot is free again.
  FrameSocket next({boost::asio::ip::make_address("127.0.0.1"), d.port}, 2000ms);
  next.send(make_hello(protocol::Role::kController, protocol::Mode::kLockstep, 0, "next"));
  auto reply = next.receive(2000ms);
  ASSERT_TRUE(reply.has_value());
  EXPECT_NO_THROW(accept_welcome(reply->message));
}

TEST(Processes, ASlowObserverNeitherDelaysTheControllerNorGrowsTheSlave) {
  Daemons d;
  d.start_slave();
  // An observer that never reads a byte.
  FrameSocket lazy({boost::asio::ip::make_address("127.0.0.1"), d.port}, 2000ms);
  lazy.send(make_hello(protocol::Role::kObserver, protocol::Mode::kRealtime, 0, "never-reads"));
  std::this_thread::sleep_for(500ms);
  const long rss_before = proc_number(d.slave_pid(), "VmRSS");
  const std::string csv = temp_file("slow_observer.csv");
  auto master = d.start_master(csv, 4);
  ASSERT_EQ(master->wait(15s), 0) << master->log();
  const long rss_after = proc_number(d.slave_pid(), "VmRSS");
  const auto rec = analysis::read_recording(csv);
  std::size_t healthy = 0;
  for (const auto& r : rec.rows) healthy += r.link_ok;
  // The controller's link stayed healthy: a slave that waited on the observer would starve it of every
  // feedback, while a loaded host's stalls past the 25 ms watchdog cost it some rows (15 % beside another
  // suite), so more than half of the rows are fresh. And the slave did not queue frames for the observer:
  // its memory grew by less than 1 MB over 4000 ticks of 129-byte feedback (0.5 MB unbounded).
  EXPECT_GT(healthy, rec.rows.size() / 2);
  if (kSanitized)
    GTEST_SKIP() << "RSS is not comparable under a sanitizer (ASan keeps freed memory in quarantine)";
  EXPECT_LT(rss_after - rss_before, 1024) << rss_before << " kB -> " << rss_after << " kB";
}

TEST(Processes, ConnectionChurnLeaksNoFileDescriptorsThreadsOrMemory) {
  Daemons d;
  d.start_slave();
  const pid_t pid = d.slave_pid();
  auto cycle = [&](int i) {
    FrameSocket s({boost::asio::ip::make_address("127.0.0.1"), d.port}, 2000ms);
    s.send(
        make_hello(protocol::Role::kController, protocol::Mode::kLockstep, 0, "churn-" + std::to_string(i)));
    auto reply = s.receive(2000ms);
    ASSERT_TRUE(reply.has_value());
    accept_welcome(reply->message);
    s.send(protocol::Bye{"churn"});
  };
  for (int i = 0; i < 50; ++i) cycle(i);  // warm-up: allocator pools, lazily created state
  std::this_thread::sleep_for(200ms);
  const std::size_t fds = open_fds(pid);
  const long threads = proc_number(pid, "Threads"), rss = proc_number(pid, "VmRSS");
  for (int i = 0; i < 1000; ++i) cycle(i);
  std::this_thread::sleep_for(300ms);  // let the slave close its ends
  EXPECT_EQ(open_fds(pid), fds);
  EXPECT_EQ(proc_number(pid, "Threads"), threads);
  if (kSanitized)
    GTEST_SKIP() << "RSS is not comparable under a sanitizer (ASan keeps freed memory in quarantine)";
  EXPECT_LT(proc_number(pid, "VmRSS") - rss, 512) << "kB after 1000 cycles";
}

TEST(Processes, AFullDiskStopsTheRecordingAndNothingElse) {
  Daemons d;
  d.start_slave();
  auto master = d.start_master("/dev/full", 2);  // every write fails with ENOSPC
  EXPECT_EQ(master->wait(15s), 1);               // the master says the recording failed ...
  const auto log = master->log();
  EXPECT_NE(log.find("recording to /dev/full stopped"), std::string::npos) << log;
  // ... after a whole trial: ended by its time limit (the seconds printed are the loop's clock, 2.01 s once on a
  // host that missed 669 deadlines, so they are not compared)
  EXPECT_NE(log.find("trial: time limit after 2."), std::string::npos) << log;
}

}  // namespace
}  // namespace forcelink

namespace forcelink {
namespace {

TEST(Processes, ANonLoopbackListenAddressNeedsAllowRemoteAndTlsOrInsecure) {
  // 20 s to refuse: a safety deadline (a sanitized slave beside busy loops once took more than 5 s).
  Process refused({binary("slave/forcelink-slave"), "--listen", "0.0.0.0:" + std::to_string(free_port())},
                  temp_file("remote_refused.log"));
  EXPECT_EQ(refused.wait(20s), 2);
  EXPECT_NE(refused.log().find("--allow-remote"), std::string::npos) << refused.log();

  Process clear({binary("slave/forcelink-slave"), "--listen", "0.0.0.0:" + std::to_string(free_port()),
                 "--allow-remote"},
                temp_file("remote_clear.log"));
  EXPECT_EQ(clear.wait(20s), 2);
  EXPECT_NE(clear.log().find("over TLS only"), std::string::npos) << clear.log();
  EXPECT_NE(clear.log().find("--insecure"), std::string::npos) << clear.log();

  const std::uint16_t port = free_port();
  Process allowed({binary("slave/forcelink-slave"), "--listen", "0.0.0.0:" + std::to_string(port),
                   "--allow-remote", "--insecure"},
                  temp_file("remote_allowed.log"));
  ASSERT_TRUE(wait_for_port(port, 5s)) << allowed.log();
  allowed.signal(SIGTERM);
  EXPECT_EQ(allowed.wait(5s), 0);
  EXPECT_NE(allowed.log().find("IN THE CLEAR"), std::string::npos) << allowed.log();
}

}  // namespace
}  // namespace forcelink

namespace forcelink {
namespace {

TEST(Processes, ARecordingPipeClosedByItsReaderStopsTheRecordingNotTheTrial) {
  Daemons d;
  d.start_slave();
  const std::string log = temp_file("pipe_master.log");
  const std::string cmd = "set -o pipefail; " + binary("master/forcelink-master") + " --slave " + d.address +
                          " --duration 2 --record /dev/stdout 2>" + log + " | head -c 2000 >/dev/null";
  Process p({"/bin/bash", "-c", cmd}, temp_file("pipe_shell.log"));
  EXPECT_EQ(p.wait(15s), 1);  // the master's own status (1: the recording failed), not 141 (SIGPIPE)
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("recording to /dev/stdout stopped"), std::string::npos) << text;
}

// The device is configured before any network step (master/device.hpp, the lifecycle): with no slave
// listening, what is wrong with the device is what the user is told, not a refused connection.
TEST(Processes, AMissingFirmwareFileIsReportedBeforeTheSlaveIsReachedAndExitsWith2) {
  const std::uint16_t port = free_port();  // nothing listens there
  const std::string firmware = temp_file("no_such_falcon_firmware.bin");
  std::filesystem::remove(firmware);
  const std::string cfg = testing::temp_text(
      "falcon_missing_firmware.yaml", "device:\n  kind: falcon\n  firmware_file: " + firmware + "\n");
  for (const char* mode : {"--lockstep", "--log-level=info"}) {  // both trials configure first
    Process master({binary("master/forcelink-master"), "--config", cfg, "--slave",
                    "127.0.0.1:" + std::to_string(port), mode},
                   temp_file("falcon_missing_firmware.log"));
    EXPECT_EQ(master.wait(10s), 2) << master.log();  // a configuration error
    EXPECT_NE(master.log().find("device.firmware_file " + firmware + ": cannot be read"), std::string::npos)
        << master.log();
    EXPECT_EQ(master.log().find("refused"), std::string::npos) << master.log();
  }
}

TEST(Processes, AMissingComediNodeIsReportedBeforeTheSlaveIsReached) {
  const std::uint16_t port = free_port();
  const std::string cfg = testing::temp_text("analog_missing_board.yaml",
                                             "device:\n  kind: analog_arm\n  board: /dev/comedi57\n");
  Process master({binary("master/forcelink-master"), "--config", cfg, "--slave",
                  "127.0.0.1:" + std::to_string(port), "--lockstep"},
                 temp_file("analog_missing_board.log"));
  EXPECT_EQ(master.wait(10s), 3) << master.log();  // a device error (kDevice, common/app/cli.hpp), as when a board fails to open
  EXPECT_NE(master.log().find("/dev/comedi57"), std::string::npos) << master.log();
  EXPECT_EQ(master.log().find("refused"), std::string::npos) << master.log();
}

TEST(Processes, SigtermWhileConnectingEndsTheMasterAtOnceWithoutControl) {
  const std::uint16_t port = free_port();  // nothing listens there: the master keeps trying
  Process master({binary("master/forcelink-master"), "--slave", "127.0.0.1:" + std::to_string(port)},
                 temp_file("connecting.log"));
  // Once it catches SIGTERM (its handlers are the first thing it installs), not after a fixed sleep: a
  // loaded host once took more than 500 ms to get a sanitized master that far, and the default action won.
  for (int i = 0; i < 1000 && !(signals_caught(master.pid()) & (1ull << (SIGTERM - 1))); ++i)
    std::this_thread::sleep_for(10ms);
  std::this_thread::sleep_for(300ms);  // into its connection attempts
  master.signal(SIGTERM);
  EXPECT_EQ(master.wait(3s), 0) << master.log();  // "at once": within a safety deadline load cannot fail
  EXPECT_NE(master.log().find("signal before the trial started"), std::string::npos) << master.log();
}

}  // namespace
}  // namespace forcelink
