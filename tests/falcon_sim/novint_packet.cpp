#include "tests/falcon_sim/novint_packet.hpp"

namespace forcelink::falcon_sim {

namespace {
constexpr std::uint8_t kStart = '<', kEnd = '>', kZero = 0x41;

void put_int16(Packet& p, std::size_t at, std::int16_t value) {
  const auto bits = static_cast<std::uint16_t>(value);
  for (std::size_t k = 0; k < 4; ++k) p[at + k] = static_cast<std::uint8_t>(kZero + ((bits >> (4 * k)) & 0xF));
}

std::int16_t get_int16(const Packet& p, std::size_t at) {
  std::uint16_t bits = 0;
  for (std::size_t k = 0; k < 4; ++k)
    bits = static_cast<std::uint16_t>(bits | (((p[at + k] - kZero) & 0xF) << (4 * k)));
  return static_cast<std::int16_t>(bits);
}
}  // namespace

Packet encode_report(const FalconReport& r) {
  Packet p{};
  p[0] = kStart;
  for (std::size_t leg = 0; leg < 3; ++leg) put_int16(p, 1 + 4 * leg, r.encoder[leg]);
  p[13] = static_cast<std::uint8_t>(kZero + ((r.buttons & 0xF) | ((r.homed & 0x7) << 4)));
  p[14] = static_cast<std::uint8_t>(kZero + (r.byte14 & 0xF));
  p[15] = kEnd;
  return p;
}

std::optional<HostCommand> CommandReader::push(std::uint8_t byte) {
  if (byte == kStart) {
    frame_[0] = byte;
    filled_ = 1;
    return std::nullopt;
  }
  if (filled_ == 0) return std::nullopt;
  frame_[filled_++] = byte;
  if (filled_ < kPacketBytes) return std::nullopt;
  filled_ = 0;
  if (byte != kEnd) return std::nullopt;
  HostCommand c;
  for (std::size_t leg = 0; leg < 3; ++leg) c.motor[leg] = get_int16(frame_, 1 + 4 * leg);
  const auto control = static_cast<std::uint8_t>(frame_[13] - kZero);
  c.leds = static_cast<std::uint8_t>(control & 0x0E);
  c.homing = (control & 0x01) != 0;
  return c;
}

}  // namespace forcelink::falcon_sim
