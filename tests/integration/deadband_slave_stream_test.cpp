// The slave's side of the perceptual deadband as its real-time loop runs it (docs/DATA_REDUCTION.md): the
// frames slave::RealtimeFeedback writes to a 1.8 controller for a scripted F_e are exactly the decisions the
// lockstep DeadbandLink's sender makes for the same feedback, and a controller of 1.7, 1.6 or 1.5 gets every
// tick.
// The master's side is DeadbandOnTheWire.AMasterSendsA18SlaveExactlyTheLockstepDecisions… About 1 s.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include <boost/asio.hpp>

#include "common/codec/deadband_messages.hpp"
#include "common/net/frame_connection.hpp"
#include "common/net/frame_socket.hpp"
#include "slave/realtime_feedback.hpp"

namespace forcelink {
namespace {

using namespace std::chrono_literals;
using protocol::MessageType;

/// A contact that comes, presses, wanders and leaves: every kind of tick the slave's deadband meets.
protocol::EnvFeedback scripted_feedback(int k) {
  protocol::EnvFeedback fb;
  double f = 0;
  if (k >= 60 && k < 160) f = 0.03 * (k - 60);                     // pressing in, to 3 N
  if (k >= 160 && k < 300) f = 3.0 + 0.4 * std::sin(0.05 * k);    // a wandering cut
  fb.env_force_n = {0.05 * f, 0.02 * f, f};
  fb.in_contact = k >= 60 && k < 300;
  fb.slave_position_m = {0, 0, -1e-5 * k};
  fb.slave_tick = static_cast<std::uint64_t>(k) + 1;
  return fb;
}

DeadbandConfig slave_deadband() {
  DeadbandConfig c;
  c.k = 0.10;
  c.floor = 0.005;  // configs/slave-scalpel.yaml's
  return c;
}

/// The frame types the lockstep sender decides on for the scripted feedback (what DeadbandLink does).
std::vector<std::uint8_t> lockstep_decisions(int ticks) {
  DeadbandSender<protocol::EnvFeedback> sender(slave_deadband(), 1000);
  std::vector<std::uint8_t> out;
  for (int k = 0; k < ticks; ++k) {
    const auto s = sender.offer(scripted_feedback(k));
    if (s == PerceptualDeadband::Send::kSample) out.push_back(static_cast<std::uint8_t>(MessageType::kEnvFeedback));
    if (s == PerceptualDeadband::Send::kKeepAlive) out.push_back(static_cast<std::uint8_t>(MessageType::kKeepAlive));
  }
  return out;
}

/// What the slave's real-time feedback path writes to a controller of 1.`minor` for the scripted feedback,
/// one step a millisecond from this thread (the stepping thread's role), read back from the socket.
std::vector<std::uint8_t> written_to(std::uint8_t minor, int ticks, int* not_direct) {
  boost::asio::io_context io;
  boost::asio::ip::tcp::acceptor acceptor(io, {boost::asio::ip::make_address("127.0.0.1"), 0});
  FrameSocket controller(acceptor.local_endpoint(), 2s);
  controller.set_peer_minor(minor);
  auto connection = std::make_shared<FrameConnection>(acceptor.accept());
  connection->set_peer_minor(minor);
  connection->start({[](const protocol::FrameHeader&, protocol::Message&&) {},
                     [](protocol::ProtocolError, const std::string&, const protocol::FrameHeader&) {},
                     [](const std::string&) {}});
  std::atomic<int> handed_over{0};  // frames the direct writer did not take (the network thread would send)
  slave::RealtimeFeedback feedback(io, [&](const slave::PublishedFeedback& p) {
    if (!p.sent_to_controller) handed_over.fetch_add(1);
  });
  feedback.set_deadband(slave_deadband(), 1000);
  feedback.start();
  boost::asio::post(io, [&] { connection->enable_direct(); });
  std::thread network([&] { io.run(); });
  std::atomic<bool> published{false};
  std::vector<std::uint8_t> types;  // read as they come, so the kernel's buffers never fill
  std::thread reader([&] {
    for (;;) {
      auto m = controller.receive(200ms);
      if (m) types.push_back(m->header.type);
      else if (published.load()) return;
    }
  });
  for (int i = 0; i < 200 && !connection->direct_open(); ++i) std::this_thread::sleep_for(5ms);
  EXPECT_TRUE(connection->direct_open());
  feedback.set_direct_controller(connection);
  for (int k = 0; k < ticks; ++k) {
    feedback.publish(scripted_feedback(k));
    std::this_thread::sleep_for(1ms);
  }
  feedback.set_direct_controller(nullptr);
  published = true;
  reader.join();
  boost::asio::post(io, [&] {
    feedback.close();
    connection->close("done");
  });
  network.join();
  *not_direct = handed_over.load();
  return types;
}

TEST(DeadbandSlaveStream, A18ControllerGetsExactlyTheLockstepDecisionsAndOlderOnesEveryTick) {
  constexpr int kTicks = 400;
  const auto expected = lockstep_decisions(kTicks);
  ASSERT_LT(expected.size(), kTicks / 3u) << "the script must leave most ticks silent";
  int not_direct = 0;
  EXPECT_EQ(written_to(8, kTicks, &not_direct), expected);
  EXPECT_EQ(not_direct, 0);
  const std::vector<std::uint8_t> every_tick(kTicks, static_cast<std::uint8_t>(MessageType::kEnvFeedback));
  for (const std::uint8_t minor : {7, 6, 5}) {  // 1.7's keep-alive carries no sample: every tick too
    EXPECT_EQ(written_to(minor, kTicks, &not_direct), every_tick) << "a controller of 1." << int(minor);
    EXPECT_EQ(not_direct, 0);
  }
}

}  // namespace
}  // namespace forcelink
