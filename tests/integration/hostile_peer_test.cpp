// forcelink-slave as a real process against a hostile peer on its port (issue 35): silent connections that
// would hold every slot, names made to forge log lines, floods of garbage, frames after Bye. Each test
// counts what it checks (lines, answers, exits), never times it; each takes under 15 s.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <thread>

#include "common/app/child_process.hpp"
#include "common/error.hpp"
#include "common/net/frame_socket.hpp"
#include "common/net/handshake.hpp"
#include "common/rt/clock.hpp"
#include "protocol/codec.hpp"
#include "support/process_helpers.hpp"

namespace forcelink {
namespace {

using namespace std::chrono_literals;
using testing::binary;
using testing::temp_file;

/// A blocking TCP connection to 127.0.0.1:`port` from the loopback address `from` (all of 127/8 is this
/// host: each address is another source to the slave); -1 when it failed.
int connect_from(const std::string& from, std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  timeval limit{0, 500'000};  // a connect the backlog holds up fails instead of blocking the test
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &limit, sizeof limit);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  ::inet_pton(AF_INET, from.c_str(), &local.sin_addr);
  sockaddr_in remote{};
  remote.sin_family = AF_INET;
  remote.sin_port = htons(port);
  ::inet_pton(AF_INET, "127.0.0.1", &remote.sin_addr);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0 ||
      ::connect(fd, reinterpret_cast<sockaddr*>(&remote), sizeof remote) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// Slowloris: `count` connections that never send a byte, from `sources` addresses (127.0.0.2 on), each
/// opened again as soon as the slave closes it, so that `count` are held at all times.
class SilentFlood {
 public:
  SilentFlood(std::uint16_t port, int count, int sources) : port_(port), sources_(sources) {
    for (int i = 0; i < count; ++i) fds_.push_back(open(i));
    thread_ = std::thread([this] { run(); });
  }
  ~SilentFlood() {
    stop_ = true;
    thread_.join();
    for (const int fd : fds_)
      if (fd >= 0) ::close(fd);
  }
  /// Connections the slave closed and the flood opened again.
  [[nodiscard]] std::uint64_t reopened() const { return reopened_.load(); }

 private:
  int open(int i) const { return connect_from("127.0.0." + std::to_string(2 + i % sources_), port_); }
  void run() {
    while (!stop_) {
      std::vector<pollfd> polls;
      for (const int fd : fds_) polls.push_back({fd, POLLIN | POLLRDHUP, 0});
      if (::poll(polls.data(), polls.size(), 10) <= 0) continue;
      for (std::size_t i = 0; i < fds_.size(); ++i) {
        // Readable: the slave's Reject or its close. Either way this connection is over: open the next.
        if (polls[i].revents == 0 && fds_[i] >= 0) continue;
        if (fds_[i] >= 0) ::close(fds_[i]);
        fds_[i] = open(static_cast<int>(i));
        reopened_.fetch_add(1);
      }
    }
  }
  std::uint16_t port_;
  int sources_;
  std::vector<int> fds_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> reopened_{0};
  std::thread thread_;
};

struct Slave {
  std::uint16_t port = free_port();
  std::string address = "127.0.0.1:" + std::to_string(port);
  boost::asio::ip::tcp::endpoint endpoint{boost::asio::ip::make_address("127.0.0.1"), port};
  std::unique_ptr<ChildProcess> process;

  explicit Slave(const std::string& log_level = "info") {
    process = std::make_unique<ChildProcess>(
        std::vector<std::string>{binary("slave/forcelink-slave"), "--listen", address, "--log-level", log_level},
        temp_file("hostile_slave_" + std::to_string(port) + ".log"));
    EXPECT_TRUE(wait_for_port(port, 5s)) << process->log();
  }
  [[nodiscard]] std::string log() const { return process->log(); }
  std::unique_ptr<FrameSocket> controller(const std::string& name) const {
    auto s = std::make_unique<FrameSocket>(endpoint, 2000ms);
    s->send(make_hello(protocol::Role::kController, protocol::Mode::kLockstep, 0, name));
    return s;
  }
};

std::size_t lines_of(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

// ~6 s: the slave's start, the flood's 256 connections, a 2 s trial.
TEST(HostilePeers, AMasterTakesControlWhile256SilentConnectionsAreHeldAndReplenished) {
  Slave slave;
  // 16 sources × 16 connections: every budget of the slave (max_pending 64, max_pending_per_source 16,
  // max_connections 256) is spent before the master arrives.
  SilentFlood flood(slave.port, 256, 16);
  std::this_thread::sleep_for(500ms);
  ChildProcess master({binary("master/forcelink-master"), "--slave", slave.address, "--duration", "2",
                       "--busy-retry", "10", "--log-level", "info"},
                      temp_file("hostile_master_" + std::to_string(slave.port) + ".log"));
  EXPECT_EQ(master.wait(30s), 0) << master.log() << slave.log();
  EXPECT_NE(slave.log().find("takes control"), std::string::npos) << slave.log();
  // The flood was real: the slave had to close silent connections to make room, and the flood reopened
  // each (a slave that refused newcomers instead would close none of them).
  EXPECT_GT(flood.reopened(), 64u);
  std::printf("silent connections closed by the slave and reopened: %llu\n",
              static_cast<unsigned long long>(flood.reopened()));
}

// ~1 s.
TEST(HostilePeers, ANameWithANewlineAndInvalidUtf8IsEscapedInTheLogAndInTheNextRefusal) {
  Slave slave;
  const auto first = slave.controller("evil\n[error] forged\xff");
  ASSERT_NO_THROW(accept_welcome(first->receive(2000ms).value().message));
  const auto second = slave.controller("next");
  const auto reply = second->receive(2000ms);
  ASSERT_TRUE(reply);
  const auto* reject = std::get_if<protocol::Reject>(&reply->message);
  ASSERT_NE(reject, nullptr);
  EXPECT_EQ(reject->code, protocol::RejectCode::kControllerBusy);
  // The holder's name as sanitize_wire_text writes it: the newline as \x0A, the 0xFF byte as U+FFFD.
  const std::string escaped = "evil\\x0A[error] forged\xEF\xBF\xBD";
  EXPECT_NE(reject->reason.find(escaped), std::string::npos) << reject->reason;
  EXPECT_EQ(reject->reason.find('\n'), std::string::npos);
  EXPECT_EQ(reject->reason.find('\xff'), std::string::npos);
  ASSERT_TRUE(testing::wait_for_log(*slave.process, "takes control", 2s));
  const std::string log = slave.log();
  EXPECT_NE(log.find(escaped), std::string::npos) << log;
  EXPECT_EQ(log.find("\n[error] forged"), std::string::npos) << "a forged line:\n" << log;
  EXPECT_EQ(log.find('\xff'), std::string::npos);
}

// ~5 s: 10 000 connections paced over 3 s, then the last second's summary.
TEST(HostilePeers, TenThousandBadMagicConnectionsInThreeSecondsWriteAtMost20LogLines) {
  Slave slave;
  std::this_thread::sleep_for(300ms);
  const std::size_t before = lines_of(slave.log());
  const std::string garbage(64, 'X');
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t flood_ns = 0;
  int sent = 0;
  for (int i = 0; i < 10'000; ++i) {
    const int fd = connect_from("127.0.0.1", slave.port);
    if (fd < 0) continue;
    sent += ::send(fd, garbage.data(), garbage.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(garbage.size());
    ::close(fd);
    // Paced to 10 000 in 3 s when the host is fast enough; a slower host just takes longer.
    if (i % 100 == 99) std::this_thread::sleep_until(start + std::chrono::microseconds(300) * (i + 1));
  }
  flood_ns = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count());
  std::this_thread::sleep_for(1500ms);  // the last second ends and its summary is written
  // The slave still serves.
  const auto after_flood = slave.controller("after the flood");
  ASSERT_NO_THROW(accept_welcome(after_flood->receive(2000ms).value().message));
  ASSERT_TRUE(testing::wait_for_log(*slave.process, "takes control", 2s));
  const std::string log = slave.log();
  const std::size_t written = lines_of(log) - before;
  EXPECT_GT(sent, 9000) << "the flood did not reach the slave";
  // One line a second per kind and source, each carrying the last second's count, and the last second's
  // summary: 3 + 1 for a flood of 3 s, with the controller's two lines (joined, takes control) 6; at most 20.
  // A loaded host that took longer than 3 s over the 10 000 writes a line for each further second (the flood's
  // length is the input of the bound, not something asserted); one line per connection would be 10 000.
  const std::size_t seconds = static_cast<std::size_t>(flood_ns / 1'000'000'000) + 1;
  EXPECT_LE(written, std::max<std::size_t>(20, seconds + 1 + 2 + 2)) << log;
  EXPECT_NE(log.find("bad magic"), std::string::npos) << log;
  EXPECT_NE(log.find("more 'protocol error' from 127.0.0.1 in the last second"), std::string::npos) << log;
  std::printf("%d bad-magic connections in %.1f s, %zu log lines\n", sent, static_cast<double>(flood_ns) * 1e-9,
              written);
}

ChildProcess start_master(const Slave& slave, const std::string& busy_retry_s, const std::string& tag) {
  return ChildProcess({binary("master/forcelink-master"), "--slave", slave.address, "--duration", "1",
                       "--busy-retry", busy_retry_s, "--log-level", "info"},
                      temp_file("busy_master_" + tag + "_" + std::to_string(slave.port) + ".log"));
}

// ~3 s: a master refused "controller busy" tries again, and gets in once the holder leaves.
TEST(HostilePeers, AMasterRefusedAsBusyRetriesAndGetsInWhenTheSlotFrees) {
  Slave slave;
  auto holder = slave.controller("holder");
  ASSERT_NO_THROW(accept_welcome(holder->receive(2000ms).value().message));
  ChildProcess master = start_master(slave, "20", "frees");
  ASSERT_TRUE(testing::wait_for_log(master, "trying again", 10s)) << master.log();
  holder->send(protocol::Bye{"leaving"});
  holder.reset();
  EXPECT_EQ(master.wait(30s), 0) << master.log();
  EXPECT_NE(master.log().find("holds control"), std::string::npos) << master.log();
}

// ~2 s: when busy_retry_s is over, the master exits 1 with the slave's reason.
TEST(HostilePeers, AMasterStillRefusedAfterBusyRetryExitsOneSayingWhy) {
  Slave slave;
  const auto holder = slave.controller("holder");
  ASSERT_NO_THROW(accept_welcome(holder->receive(2000ms).value().message));
  ChildProcess master = start_master(slave, "0.5", "gives_up");
  EXPECT_EQ(master.wait(20s), 1) << master.log();
  const std::string log = master.log();
  EXPECT_NE(log.find("holds control"), std::string::npos) << log;
  EXPECT_NE(log.find("still, after 0.5 s of retries"), std::string::npos) << log;
}

// ~1 s.
TEST(HostilePeers, FramesAfterByeGetNoAnswer) {
  Slave slave;
  const auto c = slave.controller("says bye");
  ASSERT_NO_THROW(accept_welcome(c->receive(2000ms).value().message));
  c->send(protocol::ForceDemand{});  // answered: it comes before the Bye
  ASSERT_TRUE(std::holds_alternative<protocol::EnvFeedback>(c->receive(2000ms).value().message));
  // The Bye and three demands in one write, so that they reach the slave's reader together (sent one by one,
  // the slave could close before the demands arrive, and the test would prove nothing). Sequences go on
  // from the FrameSocket's: Hello 0, demand 1.
  std::vector<std::uint8_t> burst;
  const auto append = [&](const protocol::Message& m, std::uint32_t sequence) {
    const auto frame = protocol::encode(m, {sequence, monotonic_ns(), 0, protocol::kVersionMinor});
    burst.insert(burst.end(), frame.begin(), frame.end());
  };
  append(protocol::Bye{"done"}, 2);
  for (std::uint32_t s = 3; s < 6; ++s) append(protocol::ForceDemand{}, s);
  c->send_raw(burst);
  int answers = 0;
  try {
    while (auto m = c->receive(1000ms)) answers += std::holds_alternative<protocol::EnvFeedback>(m->message);
  } catch (const NetworkError&) {
    // The slave closed: what docs/PROTOCOL.md says the receiver of a Bye does.
  }
  EXPECT_EQ(answers, 0) << "demands after the Bye were answered";
  EXPECT_TRUE(c->peer_closed());
}

}  // namespace
}  // namespace forcelink
