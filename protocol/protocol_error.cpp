#include "protocol/protocol_error.hpp"

namespace forcelink::protocol {

std::string_view describe(ProtocolError e) noexcept {
  switch (e) {
    case ProtocolError::kNone:
      return "no error";
    case ProtocolError::kBadMagic:
      return "bad magic";
    case ProtocolError::kIncompatibleMajor:
      return "incompatible major version";
    case ProtocolError::kPayloadTooLarge:
      return "payload too large";
    case ProtocolError::kBadCrc:
      return "bad CRC";
    case ProtocolError::kTruncatedPayload:
      return "truncated payload";
    case ProtocolError::kTrailingBytes:
      return "over-long payload";
    case ProtocolError::kUnknownMessageType:
      return "unknown message type";
    case ProtocolError::kNonFiniteValue:
      return "non-finite value";
    case ProtocolError::kValueOutOfRange:
      return "value out of range";
    case ProtocolError::kInvalidEnum:
      return "invalid enumerator";
    case ProtocolError::kStringTooLong:
      return "string too long";
    case ProtocolError::kReservedFlags:
      return "reserved flag bits set";
  }
  return "unknown error";
}

}  // namespace forcelink::protocol
