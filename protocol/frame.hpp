#pragma once
// Framing: a 28-byte header (magic, version, type, flags, sequence, timestamp, payload length, CRC-32C)
// followed by the payload. docs/PROTOCOL.md, "Frame".
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "protocol/protocol_error.hpp"
#include "protocol/version.hpp"

namespace forcelink::protocol {

inline constexpr std::array<std::uint8_t, 4> kMagic = {'F', 'L', 'N', 'K'};
inline constexpr std::size_t kHeaderSize = 28;
inline constexpr std::size_t kMaxPayload = 64 * 1024;
inline constexpr std::size_t kMaxFrameSize = kHeaderSize + kMaxPayload;
/// Flag bit 0: a receiver that does not know the message type may skip the frame instead of failing.
inline constexpr std::uint8_t kFlagMayIgnore = 0x01;

struct FrameHeader {
  ProtocolVersion version;
  std::uint8_t type = 0;
  std::uint8_t flags = 0;
  std::uint32_t sequence = 0;
  std::uint64_t timestamp_ns = 0;  ///< [ns] sender's monotonic clock
  std::uint32_t payload_length = 0;
  std::uint32_t crc = 0;
};

/// Writes header and CRC in front of a payload already placed at frame[kHeaderSize ...].
/// `frame` must hold kHeaderSize + header.payload_length bytes. Returns the frame's size.
std::size_t seal_frame(FrameHeader header, std::span<std::uint8_t> frame) noexcept;

/// A streaming decoder: feed it bytes in any chunking, take whole frames out. Its buffer grows only to the
/// largest validated frame seen (at most kMaxFrameSize); steady traffic never allocates. After an error it
/// stays in error: the stream has lost its framing and the connection must close.
class FrameDecoder {
 public:
  enum class Status { kNeedMore, kFrameReady, kError };

  FrameDecoder();
  FrameDecoder(FrameDecoder&&) noexcept = default;
  FrameDecoder& operator=(FrameDecoder&&) noexcept = default;

  /// Consumes bytes until a frame is complete, an error is found, or the input ends.
  /// Returns how many bytes were consumed; feed the rest after taking the frame.
  std::size_t feed(std::span<const std::uint8_t> bytes) noexcept;

  [[nodiscard]] Status status() const noexcept { return status_; }
  [[nodiscard]] ProtocolError error() const noexcept { return error_; }
  /// Valid when status() == kFrameReady (and, for kIncompatibleMajor, the version fields).
  [[nodiscard]] const FrameHeader& header() const noexcept { return header_; }
  [[nodiscard]] std::span<const std::uint8_t> payload() const noexcept {
    return {buffer_.data() + kHeaderSize, header_.payload_length};
  }
  /// Drops the ready frame and starts on the next.
  void next() noexcept;

 private:
  void parse_header() noexcept;
  void fail(ProtocolError e) noexcept {
    status_ = Status::kError;
    error_ = e;
  }

  std::vector<std::uint8_t> buffer_;
  std::size_t filled_ = 0;
  FrameHeader header_{};
  bool have_header_ = false;
  Status status_ = Status::kNeedMore;
  ProtocolError error_ = ProtocolError::kNone;
};

}  // namespace forcelink::protocol
