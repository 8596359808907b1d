#pragma once
// The Novint firmware's framing, as libnifalcon documents it (FalconFirmwareNovintSDK.h, .cpp): 16 bytes each
// way, '<', fourteen payload bytes, '>'. Payload bytes are a value plus 0x41 ('A'): bytes 1–12 carry three
// int16 as four nibbles each, least significant first; byte 13 is one byte (host: LEDs | homing mode in bit 0;
// Falcon: buttons in bits 0–3, homed legs in bits 4–6); byte 14 is unknown. The twin's own codec: the
// firmware side of it (commands in, status out).
#include <array>
#include <cstdint>
#include <optional>

namespace forcelink::falcon_sim {

inline constexpr std::size_t kPacketBytes = 16;
using Packet = std::array<std::uint8_t, kPacketBytes>;

/// One command from the host, as the firmware reads it.
struct HostCommand {
  std::array<std::int16_t, 3> motor{};  ///< motor commands, firmware units
  std::uint8_t leds = 0;                ///< green 0x2, blue 0x4, red 0x8
  bool homing = false;                  ///< homing mode (bit 0 of byte 13)
};

/// One status packet to the host.
struct FalconReport {
  std::array<std::int16_t, 3> encoder{};  ///< encoder counts
  std::uint8_t buttons = 0;               ///< bits 0–3
  std::uint8_t homed = 0;                 ///< bits 0–2: legs homed (sent only in homing mode)
  std::uint8_t byte14 = 0;                ///< the unknown byte's value (0–15 as a nibble, sent + 0x41)
};

[[nodiscard]] Packet encode_report(const FalconReport& r);

/// Reads the host's byte stream: a command per complete '<' … '>' frame. A '<' always starts a frame, so
/// the stream resynchronises after a lost or garbled byte; nibbles are masked as the firmware would.
class CommandReader {
 public:
  [[nodiscard]] std::optional<HostCommand> push(std::uint8_t byte);

 private:
  Packet frame_{};
  std::size_t filled_ = 0;  // 0: waiting for '<'
};

}  // namespace forcelink::falcon_sim
