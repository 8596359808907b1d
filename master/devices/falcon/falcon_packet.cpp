#include "master/devices/falcon/falcon_packet.hpp"

#include <algorithm>

namespace forcelink::master::falcon {

namespace {
constexpr std::uint8_t kOffset = 0x41;

void put_values(Packet& p, const std::array<std::int16_t, 3>& values) {
  for (int i = 0; i < 3; ++i) {
    const auto u = static_cast<std::uint16_t>(values[i]);
    for (int n = 0; n < 4; ++n)
      p[1 + 4 * i + n] = static_cast<std::uint8_t>(((u >> (4 * n)) & 0xF) + kOffset);
  }
}

bool nibble(std::uint8_t b) {
  return b >= kOffset && b <= kOffset + 0xF;
}

/// The three values of bytes 1–12, each nibble (byte − 'A') & 0xF; returns whether every byte was a nibble
/// character.
bool get_values(std::span<const std::uint8_t, kPacketSize> p, std::array<std::int16_t, 3>& values) {
  bool regular = true;
  for (int i = 0; i < 3; ++i) {
    std::uint16_t u = 0;
    for (int n = 0; n < 4; ++n) {
      const std::uint8_t b = p[1 + 4 * i + n];
      regular = regular && nibble(b);
      u = static_cast<std::uint16_t>(u | (((b - kOffset) & 0xF) << (4 * n)));
    }
    values[i] = static_cast<std::int16_t>(u);
  }
  return regular;
}

/// '<' first, '>' last, and neither inside: a framing byte inside means the line lost or gained a byte.
bool framed(std::span<const std::uint8_t, kPacketSize> p) {
  if (p[0] != '<' || p[15] != '>') return false;
  return std::none_of(p.begin() + 1, p.end() - 1, [](std::uint8_t b) { return b == '<' || b == '>'; });
}

Packet blank() {
  Packet p;
  p.fill(kOffset);
  p[0] = '<';
  p[15] = '>';
  return p;
}
}  // namespace

Packet encode(const Command& c) {
  Packet p = blank();
  put_values(p, c.motor);
  p[13] = static_cast<std::uint8_t>(((c.leds & 0xE) | (c.homing ? 1 : 0)) + kOffset);
  return p;
}

Packet encode(const Status& s) {
  Packet p = blank();
  put_values(p, s.encoder);
  p[13] = static_cast<std::uint8_t>((((s.homed & 0x7) << 4) | (s.buttons & 0xF)) + kOffset);
  return p;
}

std::optional<Command> decode_command(std::span<const std::uint8_t, kPacketSize> p) {
  Command c;
  if (!framed(p) || p[14] != kOffset || !get_values(p, c.motor) || !nibble(p[13])) return std::nullopt;
  const std::uint8_t info = p[13] - kOffset;
  c.leds = info & 0xE;
  c.homing = (info & 1) != 0;
  return c;
}

std::optional<Status> decode_status(std::span<const std::uint8_t, kPacketSize> p) {
  if (!framed(p)) return std::nullopt;
  Status s;
  if (!get_values(p, s.encoder)) s.irregular |= kIrregularNibble;
  if (p[13] < kOffset || p[13] - kOffset > 0x7F) s.irregular |= kIrregularInfo;
  const auto info = static_cast<std::uint8_t>(p[13] - kOffset);  // as libnifalcon: modulo 256, then masked
  s.buttons = static_cast<std::uint8_t>(info & 0xF);
  s.homed = static_cast<std::uint8_t>((info >> 4) & 0x7);
  s.byte14 = p[14];
  if (p[14] != kOffset) s.irregular |= kIrregularByte14;
  return s;
}

}  // namespace forcelink::master::falcon
