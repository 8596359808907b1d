// The master's end of a deadbanding slave's stream over TCP (docs/DATA_REDUCTION.md): a 1.8 keep-alive's
// sample is held even when no EnvFeedback came before it (a session's first sample lost), its echo does not
// enter the round-trip statistics as an answer, and the master's watchdog allows the slave's keep-alive
// interval as its Welcome states it, on top of its own. About 1 s.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include <boost/asio.hpp>

#include "common/codec/deadband_messages.hpp"
#include "common/trial/link_welcome.hpp"
#include "master/link/realtime_client.hpp"
#include "master/trial/trial.hpp"
#include "protocol/codec.hpp"

namespace forcelink {
namespace {

using namespace std::chrono_literals;

DeadbandConfig receiver_ten_percent() {
  DeadbandConfig c;
  c.k = 0.10;
  c.keepalive_ms = 10;
  return c;
}

protocol::Welcome deadbanding_welcome(std::uint8_t minor, double keepalive_ms) {
  protocol::Welcome w;
  w.version = {1, minor};
  w.control_period_ns = 1'000'000;
  w.environment_name = "scalpel_skin";
  LinkWelcome link;
  DeadbandConfig c = receiver_ten_percent();
  c.keepalive_ms = keepalive_ms;
  link.set_feedback_deadband(c);
  const char* names[] = {"deadband_k", "deadband_floor", "deadband_keepalive_s"};
  const double values[] = {link.deadband_k, link.deadband_floor, link.deadband_keepalive_s};
  for (int i = 0; i < 3; ++i) w.parameters.emplace_back(names[i], values[i]);
  return w;
}

/// A real-time slave that welcomes one controller with `welcome`, then sends it `script`, one frame each time
/// the test calls next(), until the controller's Bye.
class ScriptedDeadbandSlave {
 public:
  ScriptedDeadbandSlave(protocol::Welcome welcome, std::vector<protocol::Message> script)
      : welcome_(std::move(welcome)),
        script_(std::move(script)),
        acceptor_(io_, {boost::asio::ip::make_address("127.0.0.1"), 0}) {
    thread_ = std::thread([this] { serve(); });
  }
  ~ScriptedDeadbandSlave() {
    socket_.close();
    thread_.join();
  }
  [[nodiscard]] boost::asio::ip::tcp::endpoint endpoint() const { return acceptor_.local_endpoint(); }
  [[nodiscard]] bool welcomed() const { return welcomed_.load(); }
  /// Sends the script's next frame.
  void next() {
    const std::uint8_t minor = welcome_.version.minor;
    const auto bytes = protocol::encode(script_.at(sent_), {++sequence_, 1, 0, minor});
    ++sent_;
    boost::asio::write(socket_, boost::asio::buffer(bytes));
  }

 private:
  void serve() {
    socket_ = acceptor_.accept();
    protocol::FrameDecoder decoder;
    std::array<std::uint8_t, 4096> buf{};
    boost::system::error_code ec;
    const std::size_t n = socket_.read_some(boost::asio::buffer(buf), ec);  // the Hello
    if (ec) return;
    decoder.feed(std::span<const std::uint8_t>(buf.data(), n));
    const auto bytes = protocol::encode(welcome_, {0, 0, 0, welcome_.version.minor});
    boost::asio::write(socket_, boost::asio::buffer(bytes));
    welcomed_.store(true);
  }

  std::atomic<bool> welcomed_{false};
  protocol::Welcome welcome_;
  std::vector<protocol::Message> script_;
  std::size_t sent_ = 0;
  std::uint32_t sequence_ = 0;
  boost::asio::io_context io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::ip::tcp::socket socket_{io_};
  std::thread thread_;
};

/// The client's feedback once a new one is there (or the last one after 1 s).
master::RealtimeLink::Feedback next_feedback(master::RealtimeClient& client) {
  const auto end = std::chrono::steady_clock::now() + 1s;
  bool fresh = false;
  master::RealtimeLink::Feedback f = client.feedback(&fresh);
  while (!fresh && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(1ms);
    f = client.feedback(&fresh);
  }
  return f;
}

TEST(DeadbandMasterReceiver, HoldsA18KeepAlivesSampleAsItsFirstAndCountsOnlyAnswersAsRoundTrips) {
  // The slave's first sample (in contact, 1.5 N into the skin) never left; its keep-alive 30 ticks later
  // carries it. Then a sample on the tick that applied the echoed demand (its wait), then one a tick later.
  protocol::EnvFeedback touch;
  touch.env_force_n = {0, 0, 1.5};
  touch.in_contact = true;
  touch.depth_m = 0.002;
  touch.slave_tick = 10;
  DeadbandSender<protocol::EnvFeedback> sender(receiver_ten_percent(), 1000);
  ASSERT_EQ(sender.offer(touch), PerceptualDeadband::Send::kSample);
  protocol::EnvFeedback later = touch;
  for (int k = 0; k < 29; ++k) sender.offer(later);
  later.slave_tick = 40;
  later.echo_sequence = 3;
  later.echo_timestamp_ns = 1000;
  protocol::KeepAlive alive = sender.keep_alive(later);
  ASSERT_EQ(alive.held_ticks, 29u);
  protocol::EnvFeedback answer = later;
  answer.env_force_n = {0, 0, 3.0};
  answer.slave_tick = 41;
  answer.echo_sequence = 4;
  answer.echo_timestamp_ns = 2000;
  answer.demand_wait_ns = 300'000;
  protocol::EnvFeedback unanswered = answer;
  unanswered.env_force_n = {0, 0, 4.5};
  unanswered.slave_tick = 42;
  unanswered.echo_sequence = 5;
  unanswered.echo_timestamp_ns = 3000;
  unanswered.demand_wait_ns = protocol::kNoDemandWait;
  ScriptedDeadbandSlave slave(deadbanding_welcome(8, 10), {alive, answer, unanswered});
  master::RealtimeClient client(slave.endpoint(), "master", 1000, 1.0, nullptr, receiver_ten_percent());
  client.start();
  ASSERT_TRUE(client.wait_connected(2s)) << client.error();
  while (!slave.welcomed()) std::this_thread::sleep_for(1ms);

  slave.next();
  const auto held = next_feedback(client);
  ASSERT_TRUE(held.valid) << "a keep-alive carrying the first sample was not held";
  EXPECT_EQ(held.message.env_force_n, (protocol::Vec3{0, 0, 1.5}));
  EXPECT_TRUE(held.message.in_contact);
  EXPECT_EQ(held.message.depth_m, 0.002);
  EXPECT_EQ(held.message.slave_tick, 40u);
  EXPECT_EQ(held.hold_us, 29 * 1000.0);
  EXPECT_FALSE(held.answers_echo) << "a keep-alive's echo entered the round trips";

  slave.next();
  const auto answered = next_feedback(client);
  EXPECT_EQ(answered.message.echo_sequence, 4u);
  EXPECT_TRUE(answered.answers_echo) << "a sample on the tick that applied its demand is an answer";
  EXPECT_EQ(answered.hold_us, 0);

  slave.next();
  const auto late = next_feedback(client);
  EXPECT_EQ(late.message.echo_sequence, 5u);
  EXPECT_FALSE(late.answers_echo) << "a deadbanded sample sent after its demand's tick is no answer";

  // Both keep-alive intervals, the master's and the slave's (its Welcome), on top of the watchdog.
  EXPECT_EQ(client.silence_allowance_ns(), 20'000'000u);
  client.stop("done");
}

TEST(DeadbandMasterReceiver, ASlaveWhoseKeepAliveIsNotShorterThanTheMastersWatchdogIsRefused) {
  master::MasterConfig config;
  config.watchdog_ms = 25;
  EXPECT_NO_THROW(master::check_deadband_agrees(config, deadbanding_welcome(8, 10)));
  try {
    master::check_deadband_agrees(config, deadbanding_welcome(8, 30));
    FAIL() << "a slave silent for 30 ms by design against a 25 ms watchdog was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("30 ms"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("watchdog_ms: 25"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace forcelink
