#pragma once
#include <cstdint>
#include <optional>
#include <string>

namespace forcelink::protocol {

inline constexpr std::uint8_t kVersionMajor = 1;
inline constexpr std::uint8_t kVersionMinor =
    8;  // 1.1: Reject code 6 (server full); 1.2: model fault flag;
        // 1.3: EnvFeedback's contact detail; 1.4: passivity energies; 1.5: the demand's wait for its tick;
        // 1.6: the demand's engagement flag; 1.7: the perceptual deadband's keep-alive;
        // 1.8: the keep-alive carries the held sample

struct ProtocolVersion {
  std::uint8_t major = kVersionMajor;
  std::uint8_t minor = kVersionMinor;
  friend bool operator==(const ProtocolVersion&, const ProtocolVersion&) = default;
};

std::string to_string(ProtocolVersion v);

/// The version two peers use: the same major, the lower of the two minors. Empty when the majors differ.
std::optional<ProtocolVersion> negotiate(ProtocolVersion ours, ProtocolVersion theirs) noexcept;

/// The text of the Reject sent for a major mismatch; it names both versions.
std::string incompatible_version_reason(ProtocolVersion ours, ProtocolVersion theirs);

}  // namespace forcelink::protocol
