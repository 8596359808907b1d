#pragma once
#include <cstdint>
#include <string_view>

namespace forcelink::protocol {

/// Every way a byte stream or a message can be wrong. Each has its own code so that a receiver, a log and a
/// test can tell them apart (docs/PROTOCOL.md, "Errors").
enum class ProtocolError : std::uint8_t {
  kNone = 0,
  kBadMagic,            ///< the first four bytes of a frame are not "FLNK"
  kIncompatibleMajor,   ///< the frame's major version differs from ours
  kPayloadTooLarge,     ///< the header announces more than kMaxPayload bytes (refused before any allocation)
  kBadCrc,              ///< the CRC-32C over header and payload does not match
  kTruncatedPayload,    ///< the payload ends before all of the message's fields are read
  kTrailingBytes,       ///< the payload has bytes after the message's last field
  kUnknownMessageType,  ///< a type this version does not know, without the may-ignore flag
  kNonFiniteValue,      ///< a NaN or infinite number where a physical quantity is expected
  kValueOutOfRange,     ///< a finite number beyond the field's documented range
  kInvalidEnum,         ///< a role, mode or code outside its listed values
  kStringTooLong,       ///< a text field longer than its documented maximum
  kReservedFlags,       ///< a header flag bit that this version reserves (bits 1–7) is set
};

/// A short, stable, human-readable name for the error ("bad CRC", "payload too large", ...).
std::string_view describe(ProtocolError e) noexcept;

}  // namespace forcelink::protocol
