// A sample whose own frame never left (the real-time stream's newest-frame-replaces-older paths: a keep-alive
// taking an unsent sample's place in the latest-value slot, the direct writer's drop) still reaches the
// receiver within one keep-alive interval, because since protocol 1.8 the keep-alive carries the last sample
// sent (common/codec/deadband_messages.hpp, docs/DATA_REDUCTION.md). Each keep-alive here goes through the
// 1.8 wire (encode, decode) as the daemons' would.
#include <gtest/gtest.h>

#include <optional>

#include "common/codec/deadband_messages.hpp"
#include "protocol/codec.hpp"

namespace forcelink {
namespace {

using Send = PerceptualDeadband::Send;
constexpr std::uint32_t kKeepAliveTicks = 10;  // 10 ms at 1 kHz

DeadbandConfig lossy_ten_percent() {
  DeadbandConfig c;
  c.k = 0.10;
  c.floor = 0.01;
  c.keepalive_ms = 10;
  return c;
}

/// The keep-alive as a peer of 1.`minor` decodes it.
protocol::KeepAlive over_the_wire(const protocol::KeepAlive& k, std::uint8_t minor) {
  const auto bytes = protocol::encode(k, {1, 1, 0, minor});
  protocol::FrameDecoder decoder;
  decoder.feed(bytes);
  const auto d = protocol::decode(decoder.header(), decoder.payload());
  EXPECT_TRUE(d.ok()) << d.detail;
  return std::get<protocol::KeepAlive>(d.message);
}

/// One direction of a link whose channel loses the sample frames it is told to: the sender decides, the
/// receiver holds what arrives. Returns how many ticks after the lost sample the receiver first held it
/// (nullopt: not within `ticks`).
template <class Message, class Make>
std::optional<int> ticks_until_held(Make make, int lost_tick, int ticks, std::uint8_t minor = 8) {
  DeadbandSender<Message> sender(lossy_ten_percent(), 1000);
  std::optional<Message> held;
  Message lost{};
  for (int k = 0; k < ticks; ++k) {
    const Message m = make(k);
    const Send s = sender.offer(m);
    if (k == lost_tick) {
      EXPECT_EQ(s, Send::kSample) << "the script must send a sample on the lost tick";
      lost = m;
      continue;  // replaced before it left: the receiver never sees this frame
    }
    if (s == Send::kSample) held = m;
    if (s == Send::kKeepAlive) hold_keep_alive(held, over_the_wire(sender.keep_alive(m), minor));
    if (k > lost_tick && held && deadband_channel(*held) == deadband_channel(lost)) return k - lost_tick;
  }
  return std::nullopt;
}

/// F_s steps from 0.5 N to 2 N on tick 30 and holds: one sample, then silence and keep-alives.
protocol::ForceDemand stepping_demand(int k) {
  protocol::ForceDemand d;
  d.force_n = {k < 30 ? 0.5 : 2.0, 0, 0};
  d.master_position_m = {1e-3 * k, 0, 0};
  d.engaged = true;
  return d;
}

/// F_e: the scalpel touches the skin on tick 30 (a flag and the force change together) and stays.
protocol::EnvFeedback touching_feedback(int k) {
  protocol::EnvFeedback f;
  f.in_contact = k >= 30;
  f.env_force_n = {0, 0, f.in_contact ? 1.5 : 0.0};
  f.depth_m = f.in_contact ? 0.002 : 0.0;
  f.slave_tick = static_cast<std::uint64_t>(k) + 1;
  return f;
}

TEST(LostSample, ADemandWhoseFrameIsReplacedArrivesWithinOneKeepAliveInterval) {
  const auto after = ticks_until_held<protocol::ForceDemand>(stepping_demand, 30, 200);
  ASSERT_TRUE(after.has_value()) << "the lost demand never reached the slave: it holds 0.5 N for good";
  EXPECT_LE(*after, static_cast<int>(kKeepAliveTicks));
}

TEST(LostSample, AFeedbackWhoseFrameIsReplacedArrivesWithinOneKeepAliveIntervalWithItsFlags) {
  DeadbandSender<protocol::EnvFeedback> sender(lossy_ten_percent(), 1000);
  std::optional<protocol::EnvFeedback> held;
  for (int k = 0; k <= 30 + static_cast<int>(kKeepAliveTicks); ++k) {
    const protocol::EnvFeedback f = touching_feedback(k);
    const Send s = sender.offer(f);
    if (s == Send::kSample && k != 30) held = f;  // tick 30's sample (the touch) is lost
    if (s == Send::kKeepAlive) hold_keep_alive(held, over_the_wire(sender.keep_alive(f), 8));
  }
  ASSERT_TRUE(held.has_value());
  EXPECT_TRUE(held->in_contact) << "the touch never reached the master";
  EXPECT_EQ(held->env_force_n, (protocol::Vec3{0, 0, 1.5}));
  EXPECT_EQ(held->depth_m, 0.002);
  EXPECT_EQ(held->slave_tick, 31u + kKeepAliveTicks) << "the keep-alive's own fields are current";
}

TEST(LostSample, ASessionsFirstSampleLostIsHeldFromTheFirstKeepAlive) {
  const auto after = ticks_until_held<protocol::ForceDemand>(stepping_demand, 0, 50);
  ASSERT_TRUE(after.has_value()) << "a receiver that never got the first sample held nothing";
  EXPECT_LE(*after, static_cast<int>(kKeepAliveTicks));
}

TEST(LostSample, A17KeepAliveCarriesNoSampleSoA17PeerIsNotDeadbanded) {
  // What a 1.7 peer would get: the 92-byte keep-alive without the sample, with which the loss is for good —
  // the reason both daemons serve a 1.7 peer every tick.
  EXPECT_FALSE(ticks_until_held<protocol::ForceDemand>(stepping_demand, 30, 200, 7).has_value());
}

}  // namespace
}  // namespace forcelink
