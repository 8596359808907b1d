#include "protocol/crc32c.hpp"

#include <gtest/gtest.h>

#include <string_view>
#include <vector>

namespace forcelink::protocol {
namespace {

std::span<const std::uint8_t> bytes_of(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(Crc32c, MatchesTheStandardCheckValue) {
  // The check value of CRC-32C for the ASCII string "123456789" (RFC 3720, appendix B.4).
  EXPECT_EQ(crc32c(bytes_of("123456789")), 0xE3069283u);
}

TEST(Crc32c, OfNothingIsZero) {
  EXPECT_EQ(crc32c({}), 0u);
}

TEST(Crc32c, ChunkedEqualsWhole) {
  std::vector<std::uint8_t> data(1000);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 31 + 7);
  const std::uint32_t whole = crc32c(data);
  for (std::size_t split : {0u, 1u, 7u, 8u, 9u, 500u, 999u}) {
    const std::span<const std::uint8_t> s(data);
    EXPECT_EQ(crc32c(s.subspan(split), crc32c(s.first(split))), whole) << "split at " << split;
  }
}

TEST(Crc32c, ThirtyTwoZeroBytesMatchRfc3720) {
  // RFC 3720 B.4: 32 bytes of zeros → 0x8A9136AA.
  const std::vector<std::uint8_t> zeros(32, 0);
  EXPECT_EQ(crc32c(zeros), 0x8A9136AAu);
}

}  // namespace
}  // namespace forcelink::protocol
