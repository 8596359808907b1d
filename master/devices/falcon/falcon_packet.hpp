#pragma once
// The packets of the Falcon's firmware (the one Novint's drivers load; its format as libnifalcon documents
// it, docs/DEVICES.md "Packets"). Both ways a packet is 16 bytes: '<', fourteen payload bytes, '>'. Each
// payload byte carries one nibble plus 0x41 ('A'…'P'), so the framing bytes never occur inside:
//   bytes 1–12   three 16-bit signed values, four nibbles each, least significant first
//                (host → Falcon: motor commands; Falcon → host: encoder counts)
//   byte 13      host → Falcon: LEDs (green 0x2, blue 0x4, red 0x8) | homing mode 0x1
//                Falcon → host: grip buttons (low nibble) | homed legs << 4 (bits 4–6); the one byte whose
//                value exceeds a nibble
//   byte 14      unused: the host sends 'A'; the firmware's value is not documented (libnifalcon ignores it)
// A status is read as libnifalcon reads it (FalconFirmwareNovintSDK.cpp): only the framing is required, each
// nibble is (byte − 'A') & 0xF, byte 13 is taken as it comes. What the format does not define — a payload
// byte outside 'A'…'P', byte 13 above 0xC0, byte 14 other than 'A' — is marked in Status::irregular, so
// the driver counts and reports it instead of dropping the packet.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace forcelink::master::falcon {

inline constexpr std::size_t kPacketSize = 16;
using Packet = std::array<std::uint8_t, kPacketSize>;

enum Led : std::uint8_t { kLedGreen = 0x2, kLedBlue = 0x4, kLedRed = 0x8 };

struct Command {
  std::array<std::int16_t, 3> motor{};  ///< firmware units (docs/DEVICES.md, "Motors")
  std::uint8_t leds = 0;                ///< Led bits
  bool homing = false;                  ///< homing mode: the firmware zeroes a leg's count at its index mark
};

/// What a status packet held that the firmware's documented format does not define (Status::irregular).
enum Irregular : std::uint8_t {
  kIrregularNibble = 0x1,  ///< a byte of 1–12 outside 'A'…'P' (masked to its low nibble)
  kIrregularInfo = 0x2,    ///< byte 13 outside 'A'…0xC0 (buttons and homed bits masked out of it)
  kIrregularByte14 = 0x4,  ///< byte 14 not 'A'
};

struct Status {
  std::array<std::int16_t, 3> encoder{};  ///< quadrature counts of the three motors
  std::uint8_t buttons = 0;               ///< grip buttons, bit per button
  std::uint8_t homed = 0;                 ///< bit i: leg i has found its index mark (reported in homing mode)
  std::uint8_t irregular = 0;             ///< Irregular bits: read anyway, counted by the driver
  std::uint8_t byte14 = 'A';              ///< byte 14 as it came (undocumented)
  [[nodiscard]] bool all_homed() const { return (homed & 0x7) == 0x7; }
};

Packet encode(const Command& c);
Packet encode(const Status& s);  ///< what the firmware sends (the simulated Falcon uses it)
/// Empty unless `p` is a well-formed command: framing, every payload byte in range (the host's own format).
std::optional<Command> decode_command(std::span<const std::uint8_t, kPacketSize> p);
/// Empty only when `p` is not framed: '<' first, '>' 16th, neither inside (a byte lost or gained on the
/// line). Everything else is read as libnifalcon reads it, what is irregular marked (Status::irregular).
std::optional<Status> decode_status(std::span<const std::uint8_t, kPacketSize> p);

/// Cuts a byte stream into packets: a '<' starts one, its 16th byte must be '>'. Bytes that do not frame
/// or decode are dropped up to the next '<' and counted (corrupt(), skipped_bytes()), never returned.
template <class T>
class PacketStream {
 public:
  using Decoder = std::optional<T> (*)(std::span<const std::uint8_t, kPacketSize>);
  explicit PacketStream(Decoder decode) : decode_(decode) {}
  /// Appends bytes; calls on(T) for each whole packet they complete.
  template <class F>
  void feed(std::span<const std::uint8_t> bytes, F&& on) {
    buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
    std::size_t i = 0;
    while (i < buffer_.size()) {
      if (buffer_[i] != '<') {
        ++skipped_bytes_;
        ++i;
        continue;
      }
      if (buffer_.size() - i < kPacketSize) break;
      const auto p = std::span<const std::uint8_t, kPacketSize>(buffer_.data() + i, kPacketSize);
      if (auto t = decode_(p)) {
        on(*t);
        i += kPacketSize;
      } else {
        ++corrupt_;
        ++i;  // resynchronise on the next '<'
      }
    }
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(i));
  }
  void clear() { buffer_.clear(); }
  [[nodiscard]] std::uint64_t corrupt() const { return corrupt_; }
  [[nodiscard]] std::uint64_t skipped_bytes() const { return skipped_bytes_; }

 private:
  Decoder decode_;
  std::vector<std::uint8_t> buffer_;
  std::uint64_t corrupt_ = 0;
  std::uint64_t skipped_bytes_ = 0;
};

}  // namespace forcelink::master::falcon
