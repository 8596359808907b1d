// forcelink-view and forcelink-master --view as real processes under the floods of issue 35 (items 2 to 4),
// with real sockets from this process: the page loads and an OpenIGTLink client gets its TRANSFORM while
// both servers are flooded with connections that never complete a request and never read (≈ 8 s); a
// Foxglove client that sends {"op":"x"} in a loop and never reads is dropped and its address refused at
// accept while it cools down (greeted 3 times in 5 s, not 170), while the master's memory grows by less than
// 10 MB and its watchdog trips no more than in the same trial without it (counted: the trial's own line;
// ≈ 11 s for both trials).
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <deque>
#include <fstream>
#include <iterator>
#include <optional>
#include <regex>
#include <thread>

#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include "common/app/child_process.hpp"
#include "support/process_helpers.hpp"
#include "support/source_dir.hpp"

using namespace forcelink;
using namespace std::chrono_literals;
using forcelink::testing::binary;
using forcelink::testing::source_file;
using forcelink::testing::temp_file;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = boost::asio::ip::tcp;

namespace {

/// A plain loopback socket to `port` (-1: refused), with `first` written at once.
int connect_to(std::uint16_t port, const std::string& first = "") {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  if (!first.empty() && ::send(fd, first.data(), first.size(), MSG_NOSIGNAL) < 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// Connections opened at `per_second`, each writing `first` (or nothing) and then neither writing nor
/// reading; the newest `held` are kept open, the older closed, until the flood is destroyed.
class Flood {
 public:
  Flood(std::uint16_t port, std::string first, int per_second, std::size_t held)
      : thread_([this, port, first = std::move(first), per_second, held] {
          std::deque<int> open;
          while (!stop_) {
            if (const int fd = connect_to(port, first); fd >= 0) open.push_back(fd), ++opened_;
            while (open.size() > held) ::close(open.front()), open.pop_front();
            std::this_thread::sleep_for(std::chrono::microseconds(1'000'000 / per_second));
          }
          for (const int fd : open) ::close(fd);
        }) {}
  ~Flood() {
    stop_ = true;
    thread_.join();
  }
  [[nodiscard]] int opened() const { return opened_; }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<int> opened_{0};
  std::thread thread_;
};

/// One HTTP GET's status (0: closed without an answer); the body's size in `bytes`.
int get(std::uint16_t port, const std::string& target, std::size_t& bytes) {
  const int fd = connect_to(port, "GET " + target + " HTTP/1.1\r\nHost: localhost\r\n\r\n");
  if (fd < 0) return 0;
  timeval limit{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &limit, sizeof limit);
  std::string response;
  char buf[65536];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;)
    response.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  const auto body = response.find("\r\n\r\n");
  bytes = body == std::string::npos ? 0 : response.size() - body - 4;
  return response.rfind("HTTP/1.1 ", 0) == 0 ? std::stoi(response.substr(9, 3)) : 0;
}

/// The page as a browser loads it: its five files, then its WebSocket's Welcome. Empty when it loaded.
std::string load_page(std::uint16_t port) {
  for (const char* file : {"/", "/view.css", "/view.js", "/three/three.module.js", "/three/three.core.js"}) {
    std::size_t bytes = 0;
    if (const int status = get(port, file, bytes); status != 200 || bytes == 0)
      return std::string(file) + ": status " + std::to_string(status) + ", " + std::to_string(bytes) +
             " bytes";
  }
  try {
    boost::asio::io_context ctx;
    websocket::stream<tcp::socket> ws(ctx);
    ws.next_layer().connect({boost::asio::ip::make_address("127.0.0.1"), port});
    ws.handshake("localhost", "/ws");
    beast::flat_buffer b;
    ws.read(b);
    if (beast::buffers_to_string(b.data()).find("\"welcome\"") == std::string::npos) return "/ws: no welcome";
  } catch (const std::exception& e) {
    return std::string("/ws: ") + e.what();
  }
  return "";
}

/// An OpenIGTLink client as Slicer with an outgoing node: it sends a STATUS header (no body), then reads.
/// Empty when its first message is a TRANSFORM "forcelink_tip".
std::string igtl_client(std::uint16_t port) {
  std::string header(58, '\0');
  header[1] = 1;
  std::memcpy(&header[2], "STATUS", 6);
  const int fd = connect_to(port, header);
  if (fd < 0) return "refused";
  timeval limit{5, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &limit, sizeof limit);
  char got[58];
  std::size_t have = 0;
  for (ssize_t n; have < sizeof got && (n = ::recv(fd, got + have, sizeof got - have, 0)) > 0;)
    have += static_cast<std::size_t>(n);
  ::close(fd);
  if (have < sizeof got) return "closed after " + std::to_string(have) + " bytes";
  if (std::string(got + 2, 9) != "TRANSFORM") return "first message is not a TRANSFORM";
  return "";
}

long rss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return 0;
}

/// A number the trial's line gives after `key` ("missed 3" → 3; -1: no such line).
long trial_count(const std::string& log, const std::string& key) {
  std::smatch m;
  return std::regex_search(log, m, std::regex(key + " ([0-9]+)")) ? std::stol(m[1]) : -1;
}

/// argv as it is, or at device priority (SCHED_FIFO, where this process may).
std::vector<std::string> priority(std::vector<std::string> argv, bool device_priority) {
  return device_priority ? forcelink::testing::at_device_priority(std::move(argv)) : argv;
}

struct Slave {
  std::uint16_t port = free_port();
  std::string address = "127.0.0.1:" + std::to_string(port);
  ChildProcess process;
  explicit Slave(bool device_priority = false)
      : process(priority({binary("slave/forcelink-slave"), "--config", source_file("configs/slave-scalpel.yaml"),
                          "--listen", address, "--log-level", "warn"},
                         device_priority),
                temp_file("flood_slave_" + std::to_string(port) + ".log")) {
    EXPECT_TRUE(wait_for_port(port, 5s)) << process.log();
  }
};

}  // namespace

TEST(ViewUnderFlood, ThePageLoadsAndAnIgtlClientGetsItsTransformWhileBothServersAreFlooded) {
  Slave slave;
  const std::uint16_t view_port = free_port(), igtl_port = free_port();
  ChildProcess view({binary("view/forcelink-view"), "--slave", slave.address, "--listen",
                     "127.0.0.1:" + std::to_string(view_port), "--igtl",
                     "127.0.0.1:" + std::to_string(igtl_port), "--web", source_file("view/web")},
                    temp_file("flood_view.log"));
  ASSERT_TRUE(wait_for_port(view_port, 10s)) << view.log();
  ASSERT_TRUE(wait_for_port(igtl_port, 10s)) << view.log();
  {
    // 200 connections a second to each server (issue 35's slowloris: 130), 300 of each held open: more than
    // the page's 64 slots and the bridge's 8.
    Flood http(view_port, "GET / HTTP/1.1\r\nHost: x\r\n", 200, 300);  // never the blank line
    Flood igtl(igtl_port, "", 200, 300);                               // never a byte, never a read
    std::this_thread::sleep_for(1s);
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(load_page(view_port), "") << "page load " << i;
      EXPECT_EQ(igtl_client(igtl_port), "") << "OpenIGTLink client " << i;
      std::this_thread::sleep_for(200ms);
    }
    EXPECT_GT(http.opened(), 300);
    EXPECT_GT(igtl.opened(), 300);
  }
  // The flood's log lines are throttled: a summary a second per kind, not a line a connection.
  const std::string log = view.log();
  EXPECT_LT(std::count(log.begin(), log.end(), '\n'), 200) << log.substr(0, 4000);
  view.signal(SIGTERM);
  EXPECT_EQ(view.wait(5s), 0) << view.log();
}

namespace {
/// Sends {"op":"x"} in a loop and never reads, subscribed to every channel; reconnects when dropped.
/// Counts how often it was dropped.
class FoxgloveFlood {
 public:
  explicit FoxgloveFlood(std::uint16_t port)
      : thread_([this, port] {
          while (!stop_) {
            try {
              flood_once(port);
            } catch (const std::exception&) {  // refused, or the handshake failed: the master is ending
              std::this_thread::sleep_for(50ms);
            }
          }
        }) {}
  ~FoxgloveFlood() {
    stop_ = true;
    thread_.join();
  }
  [[nodiscard]] int dropped() const { return dropped_; }

 private:
  void flood_once(std::uint16_t port) {
    boost::asio::io_context ctx;
    websocket::stream<tcp::socket> ws(ctx);
    ws.next_layer().connect({boost::asio::ip::make_address("127.0.0.1"), port});
    ws.set_option(websocket::stream_base::decorator([](websocket::request_type& req) {
      req.set(beast::http::field::sec_websocket_protocol, "foxglove.websocket.v1");
    }));
    ws.handshake("localhost", "/");
    std::string subscribe = R"({"op":"subscribe","subscriptions":[)";
    for (int c = 1; c <= 5; ++c)
      subscribe += (c > 1 ? "," : "") + std::string("{\"id\":") + std::to_string(c) +
                   ",\"channelId\":" + std::to_string(c) + "}";
    ws.write(boost::asio::buffer(subscribe + "]}"));
    boost::system::error_code ec;
    while (!stop_ && !ec) ws.write(boost::asio::buffer(std::string(R"({"op":"x"})")), ec);
    if (ec) ++dropped_;
  }
  std::atomic<bool> stop_{false};
  std::atomic<int> dropped_{0};
  std::thread thread_;
};

struct MasterRun {
  long missed = -1, watchdog = -1, rss_growth_kb = 0;
  int dropped = 0;
  std::string log;
};

/// The default scalpel master's config with its control loop at SCHED_FIFO 20 (`realtime_priority`), as a
/// lab runs it, and nothing else of the master raised: its view thread and the flooder then share the
/// cores' rest, and the count says what the view does to the loop, not what the host does.
std::string master_config_at_loop_priority() {
  std::ifstream in(source_file("configs/master-scalpel.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string key : {"task_file: ", "operator_file: "})  // its relative paths, made absolute
    if (const auto at = text.find(key); at != std::string::npos)
      text.insert(at + key.size(), source_file("configs") + "/");
  const std::string path = temp_file("flood_master.yaml");
  std::ofstream(path) << text << "realtime_priority: 20\n";
  return path;
}

/// A 5 s real-time scalpel trial of forcelink-master --view, its loop at real-time priority; with `flood`,
/// a FoxgloveFlood on its view from when the view is up to the trial's end.
MasterRun master_trial(const Slave& slave, bool flood) {
  const std::uint16_t view_port = free_port();
  ChildProcess master({binary("master/forcelink-master"), "--config", master_config_at_loop_priority(),
                       "--slave", slave.address, "--duration", "5", "--view",
                       "127.0.0.1:" + std::to_string(view_port), "--log-level", "warn"},
                      temp_file(std::string("flood_master_") + (flood ? "flooded" : "alone") + ".log"));
  MasterRun run;
  EXPECT_TRUE(wait_for_port(view_port, 10s)) << master.log();
  const long rss_start = rss_kb(master.pid());
  long rss_max = rss_start;
  {
    std::optional<FoxgloveFlood> f;
    if (flood) f.emplace(view_port);
    for (int i = 0; i < 60 && rss_kb(master.pid()) > 0; ++i) {  // until the trial ends (at most 12 s)
      rss_max = std::max(rss_max, rss_kb(master.pid()));
      std::this_thread::sleep_for(200ms);
    }
    if (f) run.dropped = f->dropped();
  }
  EXPECT_GE(master.wait(15s), 0) << master.log();
  run.log = master.log();
  run.missed = trial_count(run.log, "missed");
  run.watchdog = trial_count(run.log, "watchdog trips");
  run.rss_growth_kb = rss_max - rss_start;
  return run;
}
}  // namespace

TEST(ViewUnderFlood, AFoxgloveClientThatFloodsAndNeverReadsIsDroppedAndTheMasterNeitherGrowsNorTripsItsWatchdog) {
  Slave slave(/*device_priority=*/true);
  const MasterRun alone = master_trial(slave, false);
  const MasterRun flooded = master_trial(slave, true);
  std::printf(
      "alone: missed %ld, watchdog trips %ld; flooded: missed %ld, watchdog trips %ld, RSS +%ld kB, "
      "dropped %d times\n",
      alone.missed, alone.watchdog, flooded.missed, flooded.watchdog, flooded.rss_growth_kb, flooded.dropped);
  ASSERT_GE(alone.missed, 0) << alone.log;
  ASSERT_GE(flooded.missed, 0) << flooded.log;
  EXPECT_GE(flooded.dropped, 1) << "the flood was never dropped";
  if (!forcelink::testing::kSanitized) {  // under a sanitizer RSS keeps what was freed (170 drops, ASan: +227 MB)
    EXPECT_LT(flooded.rss_growth_kb, 10 * 1024) << flooded.log.substr(0, 4000);
  }
  // What the flood costs the master, counted: while its address cools down (1 s, then 2, then 4) the
  // flooder reconnecting in a loop is refused at accept, so in 5 s it is greeted and dropped three times
  // (at 0, 1 and 3 s), not 170 (a WebSocket handshake, a greeting and a drop each, 34 a second).
  EXPECT_LE(flooded.dropped, 4) << flooded.log.substr(0, 4000);
  // The missed deadlines are printed, not bounded. With the loop at SCHED_FIFO 20 they are the phase lock's
  // skips and the host's stalls, alike with and without the flood (over five gate runs each: alone 9 to 18,
  // flooded 3 to 17, and one flooded run of 113 with a 100-tick stall): two unflooded runs differ by as much.
  EXPECT_LE(flooded.watchdog, alone.watchdog + 1) << flooded.log.substr(0, 4000);
  // The master's log about the flood: a summary a second, not a line a message (issue 35: 233 MB in 30 s).
  EXPECT_LT(flooded.log.size(), 64u * 1024) << flooded.log.substr(0, 4000);
}
