#pragma once
// Message ⇄ frame. Encoding writes into a caller-owned buffer (no allocation for ForceDemand/EnvFeedback);
// decoding validates every field (finite, in range, known enumerators, string lengths) before a message
// leaves this layer, so nothing past it ever sees an unchecked value from the wire.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "protocol/frame.hpp"
#include "protocol/messages.hpp"

namespace forcelink::protocol {

struct FrameMeta {
  std::uint32_t sequence = 0;
  std::uint64_t timestamp_ns = 0;  ///< [ns] sender's monotonic clock
  std::uint8_t flags = 0;
  /// The minor version the session negotiated: fields newer than it are left out, so an older peer's
  /// strict decoder still reads every frame (docs/PROTOCOL.md, "Versions").
  std::uint8_t peer_minor = kVersionMinor;
};

/// Encodes one whole frame into `out` (at least kMaxFrameSize bytes is always enough).
/// Returns its size, or 0 if `out` is too small or a text field exceeds its maximum.
std::size_t encode(const Message& message, const FrameMeta& meta, std::span<std::uint8_t> out) noexcept;

/// Convenience for tests and tools: the frame as a new vector (empty on failure).
std::vector<std::uint8_t> encode(const Message& message, const FrameMeta& meta = {});

struct DecodeResult {
  ProtocolError error = ProtocolError::kNone;
  bool ignored = false;  ///< an unknown type with the may-ignore flag: skip it, no error
  Message message;
  std::string detail;  ///< which field was wrong, for logs; empty when error == kNone
  [[nodiscard]] bool ok() const { return error == ProtocolError::kNone && !ignored; }
};

/// Decodes and validates the payload of a frame the FrameDecoder has accepted.
DecodeResult decode(const FrameHeader& header, std::span<const std::uint8_t> payload);

}  // namespace forcelink::protocol
