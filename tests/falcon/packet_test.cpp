// The firmware's packets against bytes worked out by hand from the format (master/falcon/falcon_packet.hpp).
#include <gtest/gtest.h>

#include <string>

#include "master/falcon/falcon_packet.hpp"

using namespace forcelink::master::falcon;

namespace {
Packet bytes(const std::string& s) {
  Packet p{};
  for (std::size_t i = 0; i < kPacketSize; ++i) p[i] = static_cast<std::uint8_t>(s.at(i));
  return p;
}
}  // namespace

TEST(FalconPacket, ACommandEncodesNibbleByNibbleLeastSignificantFirst) {
  // Motor 1 = 0x1234 → nibbles 4,3,2,1 → 'E','D','C','B'; motor 2 = −1 = 0xFFFF → 'PPPP'; motor 3 = 0 →
  // 'AAAA'; info = red LED 0x8 | homing 0x1 = 0x9 → 'J'; byte 14 'A'.
  Command c;
  c.motor = {0x1234, -1, 0};
  c.leds = kLedRed;
  c.homing = true;
  EXPECT_EQ(encode(c), bytes("<EDCBPPPPAAAAJA>"));
  const auto back = decode_command(bytes("<EDCBPPPPAAAAJA>"));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->motor, c.motor);
  EXPECT_EQ(back->leds, kLedRed);
  EXPECT_TRUE(back->homing);
}

TEST(FalconPacket, AStatusCarriesEncodersButtonsAndHomingBits) {
  // Encoders 0x00FF → 'PPAA', 0x8000 (−32768) → 'AAAI', 0x0010 → 'ABAA'; info = homed 0b101 << 4 |
  // buttons 0b0011 = 0x53 → 0x41 + 0x53 = 0x94.
  std::string s = "<PPAAAAAIABAA?A>";
  s[13] = static_cast<char>(0x94);
  const auto st = decode_status(bytes(s));
  ASSERT_TRUE(st);
  EXPECT_EQ(st->encoder, (std::array<std::int16_t, 3>{0x00FF, -32768, 0x0010}));
  EXPECT_EQ(st->buttons, 0x3);
  EXPECT_EQ(st->homed, 0x5);
  EXPECT_FALSE(st->all_homed());
  EXPECT_EQ(encode(*st), bytes(s));
}

TEST(FalconPacket, CorruptPacketsAreRefused) {
  EXPECT_FALSE(decode_status(bytes("[PPAAAAAIABAAAA>")));  // framing
  EXPECT_FALSE(decode_status(bytes("<PPAAAAAIABAAAA]")));
  EXPECT_FALSE(decode_status(bytes("<PPAQAAAIABAAAA>")));  // 'Q' is no nibble
  EXPECT_FALSE(decode_status(bytes("<PPAAAAAIABAAAB>")));  // the unused byte must be 'A'
  std::string s = "<PPAAAAAIABAA?A>";
  s[13] = static_cast<char>(0xC1);  // info beyond its 7 bits
  EXPECT_FALSE(decode_status(bytes(s)));
  EXPECT_FALSE(decode_command(bytes("<AAAAAAAAAAAAQA>")));  // LEDs/homing must be one nibble
}

TEST(FalconPacket, TheStreamResynchronisesAndCountsWhatItSkips) {
  PacketStream<Status> stream(&decode_status);
  const Packet good = encode(Status{{1, 2, 3}, 0, 7});
  Packet bad = good;
  bad[4] = 'z';
  std::vector<std::uint8_t> wire{'x', 'y'};
  wire.insert(wire.end(), bad.begin(), bad.end());
  wire.insert(wire.end(), good.begin(), good.end());
  int seen = 0;
  // Fed in awkward pieces, as USB packets cut it.
  for (std::size_t at = 0; at < wire.size(); at += 5)
    stream.feed(std::span(wire).subspan(at, std::min<std::size_t>(5, wire.size() - at)),
                [&](const Status& s) {
                  ++seen;
                  EXPECT_EQ(s.encoder[2], 3);
                  EXPECT_TRUE(s.all_homed());
                });
  EXPECT_EQ(seen, 1);
  EXPECT_EQ(stream.corrupt(), 1u);
  EXPECT_GE(stream.skipped_bytes(), 2u);
}
