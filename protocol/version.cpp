#include "protocol/version.hpp"

#include <algorithm>

namespace forcelink::protocol {

std::string to_string(ProtocolVersion v) {
  return std::to_string(v.major) + "." + std::to_string(v.minor);
}

std::optional<ProtocolVersion> negotiate(ProtocolVersion ours, ProtocolVersion theirs) noexcept {
  if (ours.major != theirs.major) return std::nullopt;
  return ProtocolVersion{ours.major, std::min(ours.minor, theirs.minor)};
}

std::string incompatible_version_reason(ProtocolVersion ours, ProtocolVersion theirs) {
  return "incompatible protocol version: peer speaks " + to_string(theirs) + ", this side speaks " +
         to_string(ours) + " (major versions must match)";
}

}  // namespace forcelink::protocol
