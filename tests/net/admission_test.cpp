#include "common/net/admission.hpp"
#include "common/net/endpoint.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace forcelink {
namespace {

using Ids = std::vector<Admission::PeerId>;

TEST(Admission, AdmitsUpToEveryBudgetWithoutEvicting) {
  Admission a({/*max_peers=*/4, /*max_pending=*/4, /*max_pending_per_source=*/4});
  for (int i = 0; i < 4; ++i) {
    const auto d = a.arrive("10.0.0.1");
    ASSERT_TRUE(d.admitted);
    EXPECT_TRUE(d.evicted.empty());
  }
  EXPECT_EQ(a.peers(), 4u);
  EXPECT_EQ(a.pending(), 4u);
}

TEST(Admission, WhenFullTheOldestPendingPeerMakesRoom) {
  Admission a({3, 3, 3});
  const auto first = *a.arrive("h").admitted;
  const auto second = *a.arrive("h").admitted;
  (void)a.arrive("h");
  const auto d = a.arrive("h");
  ASSERT_TRUE(d.admitted);
  EXPECT_EQ(d.evicted, Ids{first});
  EXPECT_FALSE(a.is_pending(first));
  EXPECT_TRUE(a.is_pending(second));
  EXPECT_EQ(a.peers(), 3u);
}

TEST(Admission, AnEstablishedPeerIsNeverEvictedForANewcomer) {
  Admission a({3, 3, 3});
  const auto oldest = *a.arrive("h").admitted;
  a.established(oldest);
  const auto second = *a.arrive("h").admitted;
  (void)a.arrive("h");
  const auto d = a.arrive("h");
  EXPECT_EQ(d.evicted, Ids{second});  // the oldest *pending* one, not the oldest one
  EXPECT_FALSE(a.is_pending(oldest));
  EXPECT_EQ(a.peers(), 3u);
}

TEST(Admission, FullOfEstablishedPeersRefusesTheNewcomer) {
  Admission a({2, 2, 2});
  a.established(*a.arrive("h").admitted);
  a.established(*a.arrive("h").admitted);
  const auto d = a.arrive("h");
  EXPECT_FALSE(d.admitted);
  EXPECT_TRUE(d.evicted.empty());
  EXPECT_EQ(a.peers(), 2u);
}

TEST(Admission, OneSourceSpendsOnlyItsOwnPendingBudget) {
  Admission a({10, 10, 2});
  const auto other = *a.arrive("10.0.0.2").admitted;
  const auto f1 = *a.arrive("10.0.0.1").admitted;
  (void)a.arrive("10.0.0.1");
  const auto d = a.arrive("10.0.0.1");
  EXPECT_EQ(d.evicted, Ids{f1});  // its own oldest, not the older one of another source
  EXPECT_TRUE(a.is_pending(other));
  EXPECT_EQ(a.pending_from("10.0.0.1"), 2u);
  EXPECT_EQ(a.pending_from("10.0.0.2"), 1u);
}

TEST(SourceBlock, AnIpv6HostIsBudgetedByItsSlash64AndAnIpv4OneByItsAddress) {
  const auto block = [](const char* a) { return source_block(boost::asio::ip::make_address(a)); };
  EXPECT_EQ(block("192.0.2.7"), "192.0.2.7");
  EXPECT_EQ(block("::ffff:192.0.2.7"), "192.0.2.7");  // a dual-stack socket's IPv4 peer
  EXPECT_EQ(block("2001:db8:1:2::1"), "2001:db8:1:2::/64");
  EXPECT_EQ(block("2001:db8:1:2:dead:beef:0:9"), "2001:db8:1:2::/64");  // the same subscriber's other address
  EXPECT_EQ(block("2001:db8:1:3::1"), "2001:db8:1:3::/64");
  EXPECT_EQ(block("::1"), "::1");
  EXPECT_EQ(block("fe80::1"), "fe80::1");  // every host of a LAN is in fe80::/64: each its own
  EXPECT_EQ(block("fe80::2"), "fe80::2");
}

TEST(Admission, AnIpv6FloodFromOneSlash64SpendsOneSourcesBudget) {
  Admission a({64, 64, 4});
  const auto other = *a.arrive(source_block(boost::asio::ip::make_address("2001:db8:9::1"))).admitted;
  for (int i = 1; i <= 40; ++i) {  // a new address of the attacker's /64 for every connection
    std::string host = "2001:db8:1:2::";
    host += std::to_string(i);
    const auto addr = boost::asio::ip::make_address(host);
    (void)a.arrive(source_block(addr));
  }
  EXPECT_EQ(a.pending_from("2001:db8:1:2::/64"), 4u);
  EXPECT_TRUE(a.is_pending(other));
}

TEST(Admission, ThePendingBudgetOverallLeavesRoomForEstablishedPeers) {
  Admission a({10, 3, 3});
  const auto first = *a.arrive("a").admitted;
  (void)a.arrive("b");
  (void)a.arrive("c");
  const auto d = a.arrive("d");
  EXPECT_EQ(d.evicted, Ids{first});
  EXPECT_EQ(a.pending(), 3u);
  EXPECT_EQ(a.peers(), 3u);  // 7 slots stay free for peers that complete a handshake
}

TEST(Admission, AFloodNeverKeepsOutAPeerThatCompletesItsHandshakeInTime) {
  // 256 silent connections replenished as fast as they are closed, from the client's own address; the
  // client arrives in the middle and completes its handshake after 10 more arrivals (< max_pending_per_source).
  Admission a({256, 64, 16});
  for (int i = 0; i < 1000; ++i) (void)a.arrive("127.0.0.1");
  const auto client = a.arrive("127.0.0.1");
  ASSERT_TRUE(client.admitted);
  for (int i = 0; i < 10; ++i) (void)a.arrive("127.0.0.1");
  ASSERT_TRUE(a.is_pending(*client.admitted));
  a.established(*client.admitted);
  for (int i = 0; i < 10000; ++i) EXPECT_TRUE(a.arrive("127.0.0.1").admitted);
  EXPECT_EQ(a.pending(), 16u);
  EXPECT_EQ(a.peers(), 17u);  // the flood's 16 and the client, which stays
}

TEST(Admission, AFloodFromManySourcesPaysForItselfNotForALoneClient) {
  // 16 sources × 16 silent connections against a pending budget of 64; a client alone on its address
  // arrives, and 1000 more flood connections arrive before its handshake completes.
  Admission a({256, 64, 16});
  const auto flood_source = [](int i) {
    std::string address = "10.0.0.";
    address += std::to_string(2 + i % 16);
    return address;
  };
  for (int i = 0; i < 256; ++i) (void)a.arrive(flood_source(i));
  const auto client = *a.arrive("10.0.1.1").admitted;
  for (int i = 0; i < 1000; ++i) {
    const auto d = a.arrive(flood_source(i));
    ASSERT_TRUE(d.admitted);
    for (const auto id : d.evicted) ASSERT_NE(id, client) << "after " << i << " flood connections";
  }
  EXPECT_TRUE(a.is_pending(client));
  EXPECT_EQ(a.pending(), 64u);
}

TEST(Admission, TheHeaviestSourcesOldestPeerMakesRoom) {
  Admission a({10, 4, 4});
  const auto lone = *a.arrive("a").admitted;
  const auto heavy_oldest = *a.arrive("b").admitted;
  (void)a.arrive("b");
  (void)a.arrive("b");
  const auto d = a.arrive("c");
  EXPECT_EQ(d.evicted, Ids{heavy_oldest});  // not `lone`, although it is older
  EXPECT_TRUE(a.is_pending(lone));
}

TEST(Admission, LeftAndEstablishedForgetPeersOnce) {
  Admission a({2, 2, 2});
  const auto p = *a.arrive("h").admitted;
  a.established(p);
  a.established(p);
  a.left(p);
  a.left(p);
  a.left(12345);  // never seen
  EXPECT_EQ(a.peers(), 0u);
  EXPECT_EQ(a.pending(), 0u);
  EXPECT_EQ(a.pending_from("h"), 0u);
}

TEST(Admission, RefusesLimitsThatCouldAdmitNobody) {
  EXPECT_THROW(Admission({0, 1, 1}), std::invalid_argument);
  EXPECT_THROW(Admission({1, 0, 1}), std::invalid_argument);
  EXPECT_THROW(Admission({1, 1, 0}), std::invalid_argument);
  EXPECT_THROW(Admission({1, 2, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace forcelink
