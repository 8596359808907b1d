// The firmware's packets against bytes worked out by hand from the format (master/devices/falcon/falcon_packet.hpp).
#include <gtest/gtest.h>

#include <string>

#include "master/devices/falcon/falcon_packet.hpp"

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

TEST(FalconPacket, OnlyUnframedStatusPacketsAreRefused) {
  EXPECT_FALSE(decode_status(bytes("[PPAAAAAIABAAAA>")));  // framing
  EXPECT_FALSE(decode_status(bytes("<PPAAAAAIABAAAA]")));
  EXPECT_FALSE(decode_status(bytes("<PPAA<AAIABAAAA>")));   // a '<' inside: the line slipped a byte
  EXPECT_FALSE(decode_status(bytes("<PPAAAAAIAB>AAA>")));   // so does a '>' inside
  EXPECT_FALSE(decode_command(bytes("<AAAAAAAAAAAAQA>")));  // LEDs/homing must be one nibble
  EXPECT_FALSE(decode_command(bytes("<AAAAAAAAAAAAAB>")));  // and the host's byte 14 is 'A'
}

TEST(FalconPacket, AStatusIsReadAsLibnifalconReadsItAndWhatIsIrregularIsMarked) {
  // A regular packet has no mark.
  const auto regular = decode_status(bytes("<PPAAAAAIABAAAA>"));
  ASSERT_TRUE(regular);
  EXPECT_EQ(regular->irregular, 0);
  // 'Q' (0x51) is no nibble character: (0x51 − 0x41) & 0xF = 0, so encoder 1 = 0x00FF as with 'A' there.
  const auto q = decode_status(bytes("<PPAQAAAIABAAAA>"));
  ASSERT_TRUE(q);
  EXPECT_EQ(q->encoder[0], 0x00FF);
  EXPECT_EQ(q->irregular, kIrregularNibble);
  // Byte 14 'B': undocumented, read anyway, kept and marked.
  const auto b14 = decode_status(bytes("<PPAAAAAIABAAAB>"));
  ASSERT_TRUE(b14);
  EXPECT_EQ(b14->byte14, 'B');
  EXPECT_EQ(b14->irregular, kIrregularByte14);
  // Byte 13 0xC1: info 0x80 → buttons 0x0, homed (0x80 >> 4) & 7 = 0; beyond the format's 7 bits.
  std::string s = "<PPAAAAAIABAA?A>";
  s[13] = static_cast<char>(0xC1);
  const auto info = decode_status(bytes(s));
  ASSERT_TRUE(info);
  EXPECT_EQ(info->buttons, 0);
  EXPECT_EQ(info->homed, 0);
  EXPECT_EQ(info->irregular, kIrregularInfo);
  // Byte 13 0x30 (below 'A'): (0x30 − 0x41) mod 256 = 0xEF → buttons 0xF, homed 0x6.
  s[13] = 0x30;
  const auto low = decode_status(bytes(s));
  ASSERT_TRUE(low);
  EXPECT_EQ(low->buttons, 0xF);
  EXPECT_EQ(low->homed, 0x6);
  EXPECT_EQ(low->irregular, kIrregularInfo);
}

TEST(FalconPacket, TheStreamResynchronisesAndCountsWhatItSkips) {
  PacketStream<Status> stream(&decode_status);
  const Packet good = encode(Status{{1, 2, 3}, 0, 7});
  // A packet that lost its byte 4 on the line: its 16th byte is the next packet's '<', not '>'.
  std::vector<std::uint8_t> wire{'x', 'y'};
  wire.insert(wire.end(), good.begin(), good.begin() + 4);
  wire.insert(wire.end(), good.begin() + 5, good.end());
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
