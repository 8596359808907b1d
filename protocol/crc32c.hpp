#pragma once
// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), the checksum of every forcelink frame.
// Chosen over CRC-32 (IEEE) for its better error detection on short messages (it is also iSCSI's and ext4's).
#include <cstddef>
#include <cstdint>
#include <span>

namespace forcelink::protocol {

/// Continues a CRC-32C over `bytes`. Start with crc = 0; feed chunks in order.
std::uint32_t crc32c(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0) noexcept;

}  // namespace forcelink::protocol
