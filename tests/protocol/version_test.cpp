#include "protocol/version.hpp"

#include <gtest/gtest.h>

namespace forcelink::protocol {
namespace {

TEST(Version, SameVersionIsKept) {
  EXPECT_EQ(negotiate({1, 0}, {1, 0}), (ProtocolVersion{1, 0}));
}
TEST(Version, OlderPeerMinorWins) {
  EXPECT_EQ(negotiate({1, 3}, {1, 1}), (ProtocolVersion{1, 1}));
}
TEST(Version, NewerPeerMinorFallsBackToOurs) {
  EXPECT_EQ(negotiate({1, 0}, {1, 4}), (ProtocolVersion{1, 0}));
}
TEST(Version, DifferentMajorIsRefused) {
  EXPECT_FALSE(negotiate({1, 0}, {2, 0}).has_value());
}

TEST(Version, RefusalNamesBothVersions) {
  const std::string reason = incompatible_version_reason({1, 0}, {2, 3});
  EXPECT_NE(reason.find("2.3"), std::string::npos) << reason;
  EXPECT_NE(reason.find("1.0"), std::string::npos) << reason;
}

}  // namespace
}  // namespace forcelink::protocol
