// The perceptual deadband on the wire (protocol 1.8, docs/DATA_REDUCTION.md): a master's real-time client
// sends a 1.8 slave what its deadband decides — the very decisions the lockstep DeadbandLink makes for the
// same demands — and a 1.7 or older slave every demand; a slave's keep-alives keep a master informed while its F_e
// holds, the master's keep the slave's watchdog quiet while its demand holds, and a master that goes silent
// is still caught; a 1.7, 1.6 or 1.5 controller gets every tick, and such a slave every demand. Each test takes under 2 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <functional>
#include <cmath>
#include <thread>
#include <vector>

#include "common/net/handshake.hpp"
#include "common/trial/deadband_link.hpp"
#include "master/link/realtime_client.hpp"
#include "master/trial/trial.hpp"
#include "slave/in_process_link.hpp"
#include "support/process_helpers.hpp"  // kSanitized
#include "support/slave_fixture.hpp"

namespace forcelink {
namespace {

using namespace std::chrono_literals;
using protocol::MessageType;

DeadbandConfig wire_ten_percent() {
  DeadbandConfig c;
  c.k = 0.10;
  return c;
}

/// A real-time slave of protocol 1.`minor` that welcomes one controller and records the type of every frame
/// it sends, until its Bye.
class RecordingSlave {
 public:
  explicit RecordingSlave(std::uint8_t minor)
      : minor_(minor), acceptor_(io_, {boost::asio::ip::make_address("127.0.0.1"), 0}) {
    thread_ = std::thread([this] { serve(); });
  }
  ~RecordingSlave() {
    if (thread_.joinable()) thread_.join();
  }
  [[nodiscard]] boost::asio::ip::tcp::endpoint endpoint() const { return acceptor_.local_endpoint(); }
  /// The stream frames' types, in order, once the master's Bye or close has ended the connection (read
  /// before, they raced its thread's writes: ThreadSanitizer saw it).
  std::vector<std::uint8_t> types_until_the_end() {
    if (thread_.joinable()) thread_.join();
    return types_;
  }

 private:
  void serve() {
    boost::asio::ip::tcp::socket s = acceptor_.accept();
    protocol::FrameDecoder decoder;
    std::array<std::uint8_t, 4096> buf{};
    for (;;) {
      boost::system::error_code ec;
      const std::size_t n = s.read_some(boost::asio::buffer(buf), ec);
      if (ec) return;
      std::span<const std::uint8_t> in(buf.data(), n);
      while (!in.empty()) {
        in = in.subspan(decoder.feed(in));
        if (decoder.status() != protocol::FrameDecoder::Status::kFrameReady) break;
        const auto d = protocol::decode(decoder.header(), decoder.payload());
        const std::uint8_t type = decoder.header().type;
        if (std::holds_alternative<protocol::Hello>(d.message)) {
          protocol::Welcome w;
          w.version = {1, minor_};
          w.control_period_ns = 1'000'000;
          w.environment_name = "scalpel_skin";
          const auto bytes = protocol::encode(w, {0, 0, 0, minor_});
          boost::asio::write(s, boost::asio::buffer(bytes));
        } else if (std::holds_alternative<protocol::Bye>(d.message)) {
          return;
        } else {
          types_.push_back(type);
        }
        decoder.next();
      }
    }
  }
  std::uint8_t minor_;
  std::vector<std::uint8_t> types_;
  boost::asio::io_context io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::thread thread_;
};

/// A demand that holds, ramps, steps and wanders: every kind of tick a deadband meets.
protocol::ForceDemand scripted_demand(int k) {
  protocol::ForceDemand d;
  const double t = k * 1e-3;
  double f = 0;
  if (k >= 50 && k < 150) f = 0.02 * (k - 50);     // a ramp to 2 N
  if (k >= 150 && k < 250) f = 2.0;                 // a plateau
  if (k >= 250) f = 1.0 + 0.5 * std::sin(20 * t);  // a wander
  d.force_n = {f, 0.1 * f, 0};
  d.master_position_m = {t, 0, 0};
  d.engaged = k >= 20;
  return d;
}

/// The frame types a deadband sender decides on for the scripted demands (what DeadbandLink does).
std::vector<std::uint8_t> decided(int ticks) {
  DeadbandSender<protocol::ForceDemand> sender(wire_ten_percent(), 1000);
  std::vector<std::uint8_t> out;
  for (int k = 0; k < ticks; ++k) switch (sender.offer(scripted_demand(k))) {
      case PerceptualDeadband::Send::kSample:
        out.push_back(static_cast<std::uint8_t>(MessageType::kForceDemand));
        break;
      case PerceptualDeadband::Send::kKeepAlive:
        out.push_back(static_cast<std::uint8_t>(MessageType::kKeepAlive));
        break;
      case PerceptualDeadband::Send::kNothing:
        break;
    }
  return out;
}

/// What a real-time client with the deadband sends a slave of 1.`minor` for the scripted demands, one a
/// millisecond as its loop would.
std::vector<std::uint8_t> sent_to(std::uint8_t minor, int ticks) {
  RecordingSlave slave(minor);
  {
    master::RealtimeClient client(slave.endpoint(), "master", 1000, 1.0, nullptr, wire_ten_percent());
    client.start();
    EXPECT_TRUE(client.wait_connected(2s)) << client.error();
    // Until the direct writer opens, demands go through the network thread's latest-value slot, where a
    // loaded host could let one replace another: this test counts every frame.
    std::this_thread::sleep_for(100ms);
    for (int k = 0; k < ticks; ++k) {
      client.send(scripted_demand(k));
      std::this_thread::sleep_for(1ms);
    }
    client.stop("done");
  }
  return slave.types_until_the_end();
}

TEST(DeadbandOnTheWire, AMasterSendsA18SlaveExactlyTheLockstepDecisionsAndA17OrOlderSlaveEveryDemand) {
  constexpr int kTicks = 400;
  const auto expected = decided(kTicks);
  EXPECT_LT(expected.size(), kTicks / 3u) << "the script must leave most ticks silent";
  EXPECT_EQ(sent_to(8, kTicks), expected);
  const std::vector<std::uint8_t> every_demand(kTicks, static_cast<std::uint8_t>(MessageType::kForceDemand));
  // 1.7's keep-alive carries no sample: every demand too.
  for (const std::uint8_t minor : {7, 6, 5}) EXPECT_EQ(sent_to(minor, kTicks), every_demand) << "1." << int(minor);
}

TEST(DeadbandOnTheWire, TheLockstepLinkCountsTheSameDecisions) {
  // The DeadbandLink over an in-process slave without its own deadband: its demand counts are the sender's.
  slave::InProcessLink inner(slave::SlaveConfig{}, 1000);
  DeadbandLink link(inner, wire_ten_percent(), 1000);
  for (int k = 0; k < 400; ++k) link.exchange(scripted_demand(k), 0);
  const auto expected = decided(400);
  const auto count = [&](MessageType t) {
    return static_cast<std::uint64_t>(std::count(expected.begin(), expected.end(), static_cast<std::uint8_t>(t)));
  };
  EXPECT_EQ(link.counts().demand_samples, count(MessageType::kForceDemand));
  EXPECT_EQ(link.counts().demand_keepalives, count(MessageType::kKeepAlive));
  EXPECT_EQ(link.counts().feedback_frames(), 400u) << "a slave without a deadband answers every tick";
}

/// Reads the slave's frames for `span`, counting each kind; `zeroed` says whether any said the demand was
/// zeroed, `ticks` the slave ticks they spanned.
struct Heard {
  int feedback = 0, keepalives = 0;
  bool zeroed = false;
  bool last_zeroed = false;        // what the newest frame said of the demand (a 1.8 keep-alive says it too)
  std::uint32_t last_echo = 0;     // the newest frame's echo sequence: the master frame the slave applied
  std::uint64_t first_tick = 0, last_tick = 0;
};
Heard hear(FrameSocket& s, std::chrono::milliseconds span, const std::function<void()>& each_10ms = {}) {
  Heard h;
  const auto end = std::chrono::steady_clock::now() + span;
  auto next_send = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() < end) {
    if (each_10ms && std::chrono::steady_clock::now() >= next_send) {
      each_10ms();
      next_send += 10ms;
    }
    auto m = s.receive(1ms);
    if (!m) continue;
    std::uint64_t tick = 0;
    if (const auto* fb = std::get_if<protocol::EnvFeedback>(&m->message)) {
      ++h.feedback;
      h.zeroed |= fb->demand_zeroed;
      h.last_zeroed = fb->demand_zeroed;
      h.last_echo = fb->echo_sequence;
      tick = fb->slave_tick;
    } else if (const auto* k = std::get_if<protocol::KeepAlive>(&m->message)) {
      ++h.keepalives;
      if (k->sample) h.last_zeroed = k->sample->demand_zeroed;
      h.last_echo = k->echo_sequence;
      tick = k->slave_tick;
    } else {
      continue;
    }
    if (h.first_tick == 0) h.first_tick = tick;
    h.last_tick = tick;
  }
  return h;
}

std::unique_ptr<FrameSocket> controller_of_minor(testing::SlaveFixture& slave, std::uint8_t minor) {
  auto s = slave.connect();
  protocol::Hello hello = make_hello(protocol::Role::kController, protocol::Mode::kRealtime, 0, "master");
  hello.version.minor = minor;
  s->send(hello);
  EXPECT_EQ(testing::expect_message<protocol::Welcome>(*s).version.minor, minor);
  s->set_peer_minor(minor);
  return s;
}

TEST(DeadbandOnTheWire, KeepAlivesKeepTheSlavesWatchdogQuietAndASilentMasterIsStillCaught) {
  // This thread is the master: its keep-alives every 10 ms must reach a 25 ms watchdog. In the ASan tree
  // beside the plain suite's load it once missed that (the slave's watchdog tripped in the warm-up); the
  // stream after a trip is AfterTheSlavesWatchdogTrips… below. The plain tree runs it.
  if (testing::kSanitized) GTEST_SKIP() << "not run under a sanitizer: its master thread's timing is the test";
  slave::SlaveConfig config;
  config.deadband = wire_ten_percent();
  testing::SlaveFixture slave(config);
  auto s = controller_of_minor(slave, 8);
  protocol::ForceDemand hold;  // the scalpel at rest in the air: F_e stays 0 N, inside the floor
  hold.engaged = true;
  s->send(hold);
  // Before the first demand arrived the slave held zero (and said so): let that pass first.
  hear(*s, 100ms, [&] { s->send(keep_alive_of(hold, 0)); });
  // 600 ms of the master's keep-alives only, one every 10 ms: its demand holds, the watchdog (25 ms) stays
  // quiet, and the slave's F_e holds too, so it sends little but keep-alives.
  const Heard quiet = hear(*s, 600ms, [&] { s->send(keep_alive_of(hold, 0)); });
  EXPECT_FALSE(quiet.zeroed) << "the slave's watchdog tripped on a live master's sparse stream";
  const auto ticks = quiet.last_tick - quiet.first_tick;
  ASSERT_GT(ticks, 100u);
  EXPECT_GT(quiet.keepalives, 0);
  EXPECT_LT(quiet.feedback + quiet.keepalives, static_cast<int>(ticks / 4))
      << quiet.feedback << " samples and " << quiet.keepalives << " keep-alives over " << ticks << " ticks";
  // The master falls silent without closing: the watchdog zeroes the demand, and the slave sends that at once
  // as a sample (a flag changed), not hidden behind its deadband.
  const Heard silent = hear(*s, 1000ms);
  EXPECT_TRUE(silent.zeroed) << "the slave's watchdog never tripped on a silent master";
  s->send(protocol::Bye{"done"});
}

TEST(DeadbandOnTheWire, AfterTheSlavesWatchdogTripsBothDirectionsResumeWithTheMastersKeepAlives) {
  // The master (this thread) keeps its demand with keep-alives, stops for 40 ms — past the slave's 25 ms
  // watchdog — and goes on: the slave zeroes the demand and says so, keeps its own keep-alives coming, and
  // applies the master's again once they resume (docs/DATA_REDUCTION.md, "After a watchdog trip").
  slave::SlaveConfig config;
  config.deadband = wire_ten_percent();
  testing::SlaveFixture slave(config);
  auto s = controller_of_minor(slave, 8);
  protocol::ForceDemand hold;  // at rest in the air: F_e holds at 0 N, so the slave sends keep-alives
  hold.engaged = true;
  protocol::KeepAlive alive = keep_alive_of(hold, 0);
  alive.sample = held_sample_of(hold);
  s->send(hold);
  const Heard before = hear(*s, 200ms, [&] { s->send(alive); });
  ASSERT_GT(before.last_echo, 0u) << "the slave never applied the master's frames";
  const Heard stopped = hear(*s, 40ms);
  const Heard resumed = hear(*s, 400ms, [&] { s->send(alive); });
  EXPECT_TRUE(stopped.zeroed || resumed.zeroed) << "40 ms of silence did not trip a 25 ms watchdog";
  // The slave's stream goes on after its trip: keep-alives while the direct writer is open; once a loaded
  // host has made it fall back to the network thread, whole feedback frames in their place (as over TLS;
  // docs/DATA_REDUCTION.md, "Known limits"). One full-suite run saw 0 keep-alives here, never alone.
  EXPECT_GT(resumed.keepalives + resumed.feedback, 1)
      << "the slave's stream stopped after its watchdog tripped: " << resumed.feedback << " samples, "
      << resumed.keepalives << " keep-alives in 400 ms";
  std::printf("after the trip: %d samples and %d keep-alives in 400 ms\n", resumed.feedback, resumed.keepalives);
  EXPECT_GT(resumed.last_echo, before.last_echo) << "the slave applied none of the resumed keep-alives";
  EXPECT_FALSE(resumed.last_zeroed) << "the slave still holds the demand at zero after the master resumed";
  s->send(protocol::Bye{"done"});
}

TEST(DeadbandOnTheWire, ASlaveAppliesTheDemandA18KeepAliveCarriesWhenTheFirstSampleWasLost) {
  // A master whose first demand frame was replaced before it left (the direct writer opening) sends only
  // keep-alives while its F_s holds: since 1.8 each carries that demand, and the slave applies it.
  testing::SlaveFixture slave(slave::SlaveConfig{});
  auto s = controller_of_minor(slave, 8);
  protocol::ForceDemand push;
  push.force_n = {1.0, 0, 0};  // 1 N along the skin, the scalpel in the air: it moves
  push.engaged = true;
  DeadbandSender<protocol::ForceDemand> sender(wire_ten_percent(), 1000);
  ASSERT_EQ(sender.offer(push), PerceptualDeadband::Send::kSample);  // the sample this test never sends
  const protocol::KeepAlive alive = sender.keep_alive(push);
  ASSERT_TRUE(alive.sample.has_value());
  bool applied = false;
  double speed = 0;
  const auto end = std::chrono::steady_clock::now() + 500ms;
  auto next_send = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() < end && !(applied && speed > 0)) {
    if (std::chrono::steady_clock::now() >= next_send) {
      s->send(alive);
      next_send += 10ms;
    }
    auto m = s->receive(1ms);
    const auto* fb = m ? std::get_if<protocol::EnvFeedback>(&m->message) : nullptr;
    if (fb == nullptr || fb->echo_sequence == 0) continue;
    applied = !fb->demand_zeroed;
    speed = fb->slave_velocity_mps[0];
  }
  EXPECT_TRUE(applied) << "the slave never applied a demand: it held nothing from the keep-alives";
  EXPECT_GT(speed, 0) << "1 N along the skin did not move the scalpel";
  s->send(protocol::Bye{"done"});
}

TEST(DeadbandOnTheWire, ADeadbandingSlaveServesA17A16OrA15ControllerEveryTick) {
  slave::SlaveConfig config;
  config.deadband = wire_ten_percent();
  for (const std::uint8_t minor : {7, 6, 5}) {
    testing::SlaveFixture slave(config);  // one each: no wait for the slave to let the first one go
    auto s = controller_of_minor(slave, minor);
    protocol::ForceDemand hold;
    hold.engaged = true;
    const Heard heard = hear(*s, 300ms, [&] {
      for (int i = 0; i < 10; ++i) s->send(hold);  // an older master has no keep-alive: it sends every tick
    });
    EXPECT_EQ(heard.keepalives, 0) << "1." << int(minor);
    const auto ticks = heard.last_tick - heard.first_tick + 1;
    ASSERT_GT(ticks, 100u);
    EXPECT_GE(heard.feedback, static_cast<int>(0.9 * static_cast<double>(ticks)))
        << heard.feedback << " frames over " << ticks << " ticks to a controller of 1." << int(minor);
    s->send(protocol::Bye{"done"});
  }
}

}  // namespace
}  // namespace forcelink
