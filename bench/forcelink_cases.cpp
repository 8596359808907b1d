#include "forcelink_cases.hpp"

#include <signal.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include "common/app/child_process.hpp"
#include "common/error.hpp"
#include "common/net/frame_socket.hpp"
#include "common/net/handshake.hpp"
#include "common/net/tls.hpp"
#include "kernel_counts.hpp"
#include "master/link/realtime_client.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "master/trial/master_config.hpp"
#include "master/trial/realtime_trial.hpp"
#include "master/trial/trial.hpp"
#include "slave/in_process_link.hpp"
#include "slave/server.hpp"
#include "view/view_thread.hpp"

namespace forcelink::bench {
namespace {

using namespace protocol;
using std::chrono::milliseconds;

/// A slave server on its own io thread in this process, on a kernel-chosen loopback port.
class LocalSlave {
 public:
  explicit LocalSlave(slave::SlaveConfig config = {}) : server_(io_, config, loopback(0)) {
    server_.start();
    thread_ = std::thread([this] { io_.run(); });
  }
  ~LocalSlave() { stop(); }
  void stop() {
    if (!thread_.joinable()) return;
    boost::asio::post(io_, [this] {
      server_.stop("benchmark over");
      io_.stop();
    });
    thread_.join();
  }
  [[nodiscard]] boost::asio::ip::tcp::endpoint endpoint() const { return loopback(server_.port()); }
  /// Valid after stop().
  [[nodiscard]] const LatencyHistogram& loop_lateness() { return server_.engine().loop().lateness(); }
  [[nodiscard]] bool priority_applied() { return server_.engine().loop().priority_applied(); }

 private:
  boost::asio::io_context io_;
  slave::Server server_;
  std::thread thread_;
};

struct ReplayCount {
  std::uint64_t steps = 0;
  double seconds = 0;
};

/// Whole scripted-operator trials, one after another, until the wall-clock budget is spent.
ReplayCount replay(const std::function<std::unique_ptr<LockstepLink>()>& connect, double seconds) {
  ReplayCount c;
  const master::MasterConfig config;
  const std::uint64_t start = monotonic_ns();
  for (Deadline d(seconds); !d.passed();) {
    auto link = connect();
    const double dt = 1.0 / config.rate_hz;
    master::TrialParts parts = master::make_trial_parts(config, link->welcome(), dt);
    master::TrialOptions options;
    options.dt = dt;
    c.steps += master::run_lockstep(*link, parts, options).ticks;
  }
  c.seconds = static_cast<double>(monotonic_ns() - start) * 1e-9;
  return c;
}

/// A real-time controller's demands for `seconds`, at 1 kHz on absolute deadlines, as a master's loop sends.
void send_demands_at_1khz(FrameSocket& controller, double seconds) {
  std::uint64_t next = monotonic_ns();
  for (Deadline d(seconds); !d.passed();) {
    controller.send(ForceDemand{{0.1, 0, 0}, {}, {}});
    next += 1'000'000;
    sleep_until_ns(next);
  }
}

/// Whether /proc/cpuinfo's flags name AES-NI ("aes"): then AES-GCM is the cipher to want.
bool cpu_has_aes_ni() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("flags", 0) == 0) return (line + " ").find(" aes ") != std::string::npos;
  return false;
}

}  // namespace

json forcelink_round_trip(double seconds) {
  KernelCounts counts;  // before the slave: its threads are counted as the slave's side
  LocalSlave slave;
  master::TcpLockstepLink link(slave.endpoint(), 1000.0, "bench");
  const ForceDemand demand{{0.1, 0.2, -0.1}, {0.01, 0.0, 0.0}, {0.0, 0.05, 0.0}};
  LatencyHistogram rtt;
  const std::uint64_t start = monotonic_ns();
  for (Deadline d(seconds); !d.passed();) {
    const std::uint64_t t0 = monotonic_ns();
    link.exchange(demand, t0);
    rtt.add(monotonic_ns() - t0);
  }
  const double elapsed = static_cast<double>(monotonic_ns() - start) * 1e-9;
  counts.start();  // the counted pass, after the timed one (counting slows system calls)
  for (std::uint64_t k = 0; k < kCountedRoundTrips; ++k) link.exchange(demand, monotonic_ns());
  counts.stop();
  counts.count_idle();
  json j = distribution_us(rtt);
  j["round_trips_per_s"] = static_cast<double>(rtt.count()) / elapsed;
  j["kernel_counts"] = counts.per_round_trip(kCountedRoundTrips, "master", "slave");
  j["request_bytes"] = encode(demand, {}).size();
  j["reply_bytes"] = encode(EnvFeedback{}, {}).size();
  return j;
}

json tls_round_trip(double seconds, const std::string& source_dir) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("forcelink-bench-tls-" + std::to_string(::getpid()));
  const std::string certs =
      source_dir + "/scripts/certs '" + dir.string() + "' --controller bench >/dev/null";
  if (std::system(certs.c_str()) != 0) return {{"skipped", "scripts/certs failed (openssl missing?)"}};
  const auto file = [&](const char* name) { return (dir / name).string(); };
  slave::SlaveConfig config;
  config.tls.settings = {file("ca.pem"), file("slave.pem"), file("slave.key"), ""};
  config.tls.roles = {{"bench", slave::Permission::kControl}};
  // Before the slaves: their threads are the slave's side. Each arm's counts over its rounds alone.
  KernelCounts counts_clear, counts_tls;
  LocalSlave clear, tls_slave(config);
  const auto tls = make_tls_client({file("ca.pem"), file("bench.pem"), file("bench.key"), ""}, "127.0.0.1");
  const ForceDemand demand{{0.1, 0.2, -0.1}, {0.01, 0.0, 0.0}, {0.0, 0.05, 0.0}};
  LatencyHistogram rtt_clear, rtt_tls, connect_clear, connect_tls;
  std::string cipher;
  // Six rounds, the two alternating, so that a machine's drift falls on both alike.
  for (int round = 0; round < 6; ++round) {
    const bool over_tls = round % 2 == 1;
    const auto t_connect = monotonic_ns();
    master::TcpLockstepLink link(over_tls ? tls_slave.endpoint() : clear.endpoint(), 1000.0, "bench",
                                 milliseconds(2000), over_tls ? tls.get() : nullptr);
    (over_tls ? connect_tls : connect_clear).add(monotonic_ns() - t_connect);
    if (over_tls) cipher = link.tls_cipher();
    for (Deadline d(seconds / 6); !d.passed();) {
      const std::uint64_t t0 = monotonic_ns();
      link.exchange(demand, t0);
      (over_tls ? rtt_tls : rtt_clear).add(monotonic_ns() - t0);
    }
    KernelCounts& counts = over_tls ? counts_tls : counts_clear;
    counts.start();  // the counted pass, after the timed one (counting slows system calls)
    for (std::uint64_t k = 0; k < kCountedRoundTrips / 3; ++k) link.exchange(demand, monotonic_ns());
    counts.stop();
    counts.count_idle();
  }
  for (int i = 0; i < 20; ++i)  // more connections, for the handshake's distribution
    for (const bool over_tls : {false, true}) {
      const auto t = monotonic_ns();
      master::TcpLockstepLink link(over_tls ? tls_slave.endpoint() : clear.endpoint(), 1000.0, "bench",
                                   milliseconds(2000), over_tls ? tls.get() : nullptr);
      (over_tls ? connect_tls : connect_clear).add(monotonic_ns() - t);
    }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  const auto ms = [](const LatencyHistogram& h) { return static_cast<double>(h.quantile(0.5)) * 1e-6; };
  json out = {{"tls", distribution_us(rtt_tls)},
              {"clear", distribution_us(rtt_clear)},
              {"connect_tls_p50_ms", ms(connect_tls)},
              {"connect_clear_p50_ms", ms(connect_clear)}};
  out["cipher"] = cipher;
  out["cpu_has_aes_ni"] = cpu_has_aes_ni();
  out["tls"]["kernel_counts"] = counts_tls.per_round_trip(kCountedRoundTrips / 3 * 3, "master", "slave");
  out["clear"]["kernel_counts"] = counts_clear.per_round_trip(kCountedRoundTrips / 3 * 3, "master", "slave");
  out["p50_ratio"] = ratio(out["tls"]["p50_us"], out["clear"]["p50_us"]);
  out["p99_ratio"] = ratio(out["tls"]["p99_us"], out["clear"]["p99_us"]);
  out["connect_p50_ratio"] = ratio(out["connect_tls_p50_ms"], out["connect_clear_p50_ms"]);
  return out;
}

json replay_throughput(double seconds) {
  LocalSlave slave;
  const auto tcp = replay(
      [&] { return std::make_unique<master::TcpLockstepLink>(slave.endpoint(), 1000.0, "bench"); }, seconds);
  const auto mem =
      replay([] { return std::make_unique<slave::InProcessLink>(slave::SlaveConfig{}, 1000.0); }, seconds);
  return {{"tcp_steps_per_s", static_cast<double>(tcp.steps) / tcp.seconds},
          {"in_process_steps_per_s", static_cast<double>(mem.steps) / mem.seconds},
          {"tcp_steps", tcp.steps},
          {"in_process_steps", mem.steps}};
}

namespace {

struct RealtimeRun {
  master::TrialSummary summary;
  LatencyHistogram slave_lateness;
};

/// A real-time trial of the scripted operator against a slave in this process over loopback, `seconds`
/// long; `alongside` runs on a thread of its own for the trial's length (a baseline meeting the same load).
RealtimeRun realtime_trial(double seconds, int priority, master::LoopPhase phase,
                           const std::function<void()>& alongside = {}) {
  slave::SlaveConfig slave_config;
  slave_config.realtime_priority = priority;
  LocalSlave slave(slave_config);
  master::MasterConfig config;
  master::RealtimeClient client(slave.endpoint(), "bench", config.rate_hz, config.reconnect_max_s);
  client.start();
  if (!client.wait_connected(std::chrono::seconds(5))) throw NetworkError(client.error());
  const double dt = 1.0 / config.rate_hz;
  master::TrialParts parts = master::make_trial_parts(config, client.welcome(), dt);
  master::TrialOptions options;
  options.dt = dt;
  options.max_duration_s = seconds;
  std::thread beside;
  if (alongside) beside = std::thread(alongside);
  RealtimeRun run;
  run.summary =
      master::run_realtime(client, parts, options, {config.rate_hz, config.watchdog_ms, priority, phase});
  if (beside.joinable()) beside.join();
  client.stop("benchmark over");
  slave.stop();
  run.slave_lateness = slave.loop_lateness();
  return run;
}

}  // namespace

json realtime_round_trip(double seconds, bool phase_lock, int priority) {
  const master::TrialSummary summary =
      realtime_trial(seconds, priority, phase_lock ? master::LoopPhase::kLock : master::LoopPhase::kFree)
          .summary;
  json j = distribution_us(summary.rtt);
  // The round trips that waited for a tick (a demand that came after its tick waits the period): what
  // decides the p99 once they are more than 1 % (docs/LATENCY.md, "What bounds the p99").
  constexpr std::uint64_t kHalfPeriodNs = 500'000;  // of the trial's 1 kHz (MasterConfig's rate)
  j["round_trips_over_half_a_period"] = summary.rtt.count_above(kHalfPeriodNs);
  const master::PhaseReport& p = *summary.phase;
  j["phase"] = {{"state", master::to_string(p.state)},
                {"error_p50_us", static_cast<double>(p.error_ns.quantile(0.5)) * 1e-3},
                {"error_p99_us", static_cast<double>(p.error_ns.quantile(0.99)) * 1e-3},
                {"margin_us", p.margin_ns * 1e-3},
                {"misses", p.misses},
                {"slave_clock_ppm", p.slave_clock_ppm}};
  j["priority_applied"] = summary.priority_applied;
  return j;
}

json loop_timing(double seconds, const std::function<json()>& baseline, int priority) {
  // The bare loop runs at the same time, so it meets the same load from the daemons' threads.
  json bare;
  const RealtimeRun run =
      realtime_trial(seconds, priority, master::LoopPhase::kLock, [&] { bare = baseline(); });
  const master::TrialSummary& summary = run.summary;
  json master = distribution_us(summary.lateness);
  master["late_ticks"] = summary.late_ticks;
  json slave_loop = distribution_us(run.slave_lateness);
  json rtt = distribution_us(summary.rtt);
  return {{"bare", bare},        {"master", master},     {"slave", slave_loop},
          {"realtime_rtt", rtt}, {"priority", priority}, {"priority_applied", summary.priority_applied}};
}

json scale_sessions(int sessions, double seconds) {
  slave::SlaveConfig config;
  config.sessions = slave::Sessions::kIndependent;
  LocalSlave slave(config);
  std::vector<LatencyHistogram> rtt(static_cast<std::size_t>(sessions));
  std::vector<std::thread> threads;
  const std::uint64_t start = monotonic_ns();
  for (int i = 0; i < sessions; ++i)
    threads.emplace_back([&, i] {
      master::TcpLockstepLink link(slave.endpoint(), 1000.0, "bench-" + std::to_string(i));
      const ForceDemand demand{{0.1, 0.0, 0.0}, {}, {}};
      for (Deadline d(seconds); !d.passed();) {
        const std::uint64_t t0 = monotonic_ns();
        link.exchange(demand, t0);
        rtt[static_cast<std::size_t>(i)].add(monotonic_ns() - t0);
      }
    });
  for (auto& t : threads) t.join();
  const double elapsed = static_cast<double>(monotonic_ns() - start) * 1e-9;
  std::uint64_t steps = 0;
  std::vector<double> p99;
  for (const auto& h : rtt) {
    steps += h.count();
    p99.push_back(static_cast<double>(h.quantile(0.99)) * 1e-3);
  }
  std::sort(p99.begin(), p99.end());
  return {{"sessions", sessions},
          {"steps_per_s", static_cast<double>(steps) / elapsed},
          {"session_p99_us_median", p99[p99.size() / 2]},
          {"session_p99_us_max", p99.back()}};
}

json scale_observers(int observers, double seconds) {
  LocalSlave slave;
  std::atomic<bool> done{false};
  std::vector<std::thread> readers;
  std::vector<std::unique_ptr<FrameSocket>> sockets;
  for (int i = 0; i < observers; ++i) {
    auto s = std::make_unique<FrameSocket>(slave.endpoint(), milliseconds(2000));
    s->send(make_hello(Role::kObserver, Mode::kRealtime, 0, "observer-" + std::to_string(i)));
    sockets.push_back(std::move(s));
  }
  for (auto& s : sockets)
    readers.emplace_back([&done, sock = s.get()] {
      try {
        while (!done.load()) sock->receive(milliseconds(50));
      } catch (const std::exception&) {
      }
    });
  FrameSocket controller(slave.endpoint(), milliseconds(2000));
  controller.send(make_hello(Role::kController, Mode::kRealtime, 0, "bench-controller"));
  LatencyHistogram rtt, one_way;
  std::thread reader([&] {
    std::uint64_t last = 0;
    try {
      while (!done.load()) {
        auto m = controller.receive(milliseconds(50));
        if (!m) continue;
        const std::uint64_t now = monotonic_ns();
        auto* fb = std::get_if<EnvFeedback>(&m->message);
        if (!fb) continue;
        // One way: from the slave encoding this tick's feedback to the controller holding it (one clock
        // here).
        one_way.add(now - m->header.timestamp_ns);
        if (fb->echo_timestamp_ns && fb->echo_timestamp_ns != last) {
          last = fb->echo_timestamp_ns;
          rtt.add(now - fb->echo_timestamp_ns);
        }
      }
    } catch (const std::exception&) {
    }
  });
  send_demands_at_1khz(controller, seconds);
  done.store(true);
  reader.join();
  for (auto& t : readers) t.join();
  json j = distribution_us(rtt);
  j["observers"] = observers;
  j["feedback_one_way"] = distribution_us(one_way);
  return j;
}

/// The slave loop's lateness with `browsers` views open — WebSocket clients each reading the 60 Hz states of
/// one view server that watches the slave through one observer session, as one forcelink-view serves five
/// browser tabs — while a real-time controller drives the slave at 1 kHz; the slave's loop at SCHED_FIFO
/// `priority` (0: normal scheduling). Against none in the same run (docs/PERFORMANCE.md §10).
ViewLoad view_load(int browsers, double seconds, int priority) {
  using tcp = boost::asio::ip::tcp;
  namespace websocket = boost::beast::websocket;
  slave::SlaveConfig config;
  config.realtime_priority = priority;
  LocalSlave slave(config);

  std::unique_ptr<SlaveWatcher> watcher;
  std::unique_ptr<view::WatcherSource> source;
  std::unique_ptr<view::ViewThread> server;
  if (browsers > 0) {
    watcher = std::make_unique<SlaveWatcher>(slave.endpoint(), 120.0, "bench-view");
    source = std::make_unique<view::WatcherSource>(*watcher);
    view::ViewOptions o;
    o.listen = loopback(0);
    o.web_root = std::filesystem::temp_directory_path();
    server = std::make_unique<view::ViewThread>(o, *source);
  }
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> messages{0};
  std::vector<std::thread> readers;
  for (int i = 0; i < browsers; ++i)
    readers.emplace_back([&, port = server->port()] {
      try {
        boost::asio::io_context ctx;
        websocket::stream<tcp::socket> ws(ctx);
        ws.next_layer().connect({boost::asio::ip::make_address("127.0.0.1"), port});
        ws.handshake("localhost", "/ws");
        while (!done.load()) {
          boost::beast::flat_buffer b;
          ws.read(b);
          ++messages;
        }
        ws.close(websocket::close_code::normal);
      } catch (const std::exception&) {
      }
    });

  // A real-time controller at 1 kHz on absolute deadlines, as a master's loop.
  FrameSocket controller(slave.endpoint(), milliseconds(2000));
  controller.send(make_hello(Role::kController, Mode::kRealtime, 0, "bench-controller"));
  std::thread drain([&] {
    try {
      while (!done.load()) controller.receive(milliseconds(50));
    } catch (const std::exception&) {
    }
  });
  send_demands_at_1khz(controller, seconds);
  done.store(true);
  drain.join();
  for (auto& r : readers) r.join();  // each read ends with the next state, at most 1/60 s away
  server.reset();
  watcher.reset();
  slave.stop();
  return {slave.loop_lateness(), static_cast<double>(messages.load()) / seconds / std::max(browsers, 1),
          slave.priority_applied()};
}

json footprint(const std::string& build_dir, const std::string& master_config, double seconds) {
  const std::uint16_t port = free_port();
  const std::string address = "127.0.0.1:" + std::to_string(port);
  const auto dir = std::filesystem::temp_directory_path();
  ChildProcess slave({build_dir + "/slave/forcelink-slave", "--listen", address, "--log-level", "warn"},
                     (dir / "forcelink-bench-slave.log").string());
  wait_for_port(port, std::chrono::seconds(5));
  ChildProcess master({build_dir + "/master/forcelink-master", "--config", master_config, "--slave", address,
                       "--duration", std::to_string(seconds), "--log-level", "warn"},
                      (dir / "forcelink-bench-master.log").string());
  // A sample taken between fork and exec would read this process's memory, not the daemon's.
  auto is = [](pid_t pid, const std::string& comm_name) {  // the kernel keeps 15 characters of the name
    std::ifstream in("/proc/" + std::to_string(pid) + "/comm");
    std::string comm;
    std::getline(in, comm);
    return comm == comm_name.substr(0, 15);
  };
  auto status = [](pid_t pid, const std::string& key) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(in, line);)
      if (line.rfind(key, 0) == 0) return std::stod(line.substr(key.size() + 1)) / 1024.0;  // kB → MB
    return 0.0;
  };
  auto fds = [](pid_t pid) {
    std::size_t n = 0;
    std::error_code ec;
    for (auto it = std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec);
         it != std::filesystem::directory_iterator(); ++it)
      ++n;
    return n;
  };
  double slave_start = 0, master_start = 0, slave_end = 0, master_end = 0, slave_peak = 0, master_peak = 0;
  std::size_t slave_fds_start = 0, slave_fds_end = 0;
  const std::uint64_t t0 = monotonic_ns();
  bool sampled_start = false;
  while (master.running()) {
    if (!is(master.pid(), "forcelink-master") || !is(slave.pid(), "forcelink-slave")) {
      std::this_thread::sleep_for(milliseconds(10));
      continue;
    }
    const double t = static_cast<double>(monotonic_ns() - t0) * 1e-9;
    const double s = status(slave.pid(), "VmRSS"), m = status(master.pid(), "VmRSS");
    if (!sampled_start && t > std::min(5.0, seconds / 4)) {
      slave_start = s, master_start = m, slave_fds_start = fds(slave.pid());
      sampled_start = true;
    }
    if (m > 0) master_end = m, master_peak = std::max(master_peak, status(master.pid(), "VmHWM"));
    slave_end = s, slave_fds_end = fds(slave.pid());
    slave_peak = std::max(slave_peak, status(slave.pid(), "VmHWM"));
    std::this_thread::sleep_for(milliseconds(100));
  }
  slave.signal(SIGTERM);
  slave.wait(std::chrono::seconds(5));
  return {{"seconds", seconds},
          {"slave_peak_rss_mb", slave_peak},
          {"master_peak_rss_mb", master_peak},
          {"slave_rss_mb_start", slave_start},
          {"slave_rss_mb_end", slave_end},
          {"master_rss_mb_start", master_start},
          {"master_rss_mb_end", master_end},
          {"slave_fds_start", slave_fds_start},
          {"slave_fds_end", slave_fds_end}};
}

}  // namespace forcelink::bench
