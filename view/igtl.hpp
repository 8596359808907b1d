#pragma once
// OpenIGTLink (version 1 headers, as 3D Slicer's OpenIGTLinkIF reads them) for the view's bridge: the
// encoder of the two messages forcelink sends, pure and in explicit byte order like protocol/. A message is
// a 58-byte header — version u16, type char[12], device name char[20], timestamp u64 (seconds << 32 |
// fraction · 2^32), body size u64, CRC-64 (ECMA-182) of the body u64, all big-endian — then the body.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace forcelink::view::igtl {

inline constexpr std::size_t kHeaderBytes = 58;

/// CRC-64 as OpenIGTLink computes it: ECMA-182 polynomial 0x42F0E1EBA9EA3693, MSB first, init 0, no final
/// xor.
std::uint64_t crc64(std::string_view bytes) noexcept;

/// A header for a body of `body` bytes. Names longer than the fields are cut (type 12, device 20 bytes).
std::string header(std::string_view type, std::string_view device, std::uint64_t unix_ns,
                   std::string_view body);

/// TRANSFORM: the rotation R (row-major, R[row][col]) and translation [mm] of the device's frame in the
/// receiver's; the body is 12 float32, R's columns then the translation.
std::string transform(std::string_view device, std::uint64_t unix_ns,
                      const std::array<std::array<double, 3>, 3>& R,
                      const std::array<double, 3>& translation_mm);

/// STRING: US-ASCII text (MIBenum 3), at most 65535 bytes.
std::string string(std::string_view device, std::uint64_t unix_ns, std::string_view text);

}  // namespace forcelink::view::igtl
