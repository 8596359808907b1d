// Engagement on the wire (protocol 1.6, ForceDemand's flags byte): a coupling slave applies the coupling when
// a 1.6 master says it is engaged, and when a 1.5 master sends a non-zero F_s — the rule before 1.6; a 1.6
// master sends a 1.5 slave the 1.5 demand, byte for byte in length, and a 1.6 one the flag.
#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "common/net/handshake.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "support/slave_fixture.hpp"
#include "support/slave_of_minor.hpp"

namespace forcelink {
namespace {

using protocol::ForceDemand;

/// The slave's feedback after ten lockstep demands of one session that speaks 1.`minor`, each asking for
/// the master at 0.1 m (the slave starts at rest, away from it).
protocol::EnvFeedback after_ten(testing::SlaveFixture& slave, std::uint8_t minor, std::optional<bool> engaged,
                                const protocol::Vec3& force) {
  auto s = slave.connect();
  protocol::Hello hello = make_hello(protocol::Role::kController, protocol::Mode::kLockstep, 1000, "master");
  hello.version.minor = minor;
  s->send(hello);
  const auto welcome = testing::expect_message<protocol::Welcome>(*s);
  EXPECT_EQ(welcome.version.minor, minor);
  s->set_peer_minor(minor);  // the demands in that minor's layout, as a master of that minor sends them
  ForceDemand d;
  d.force_n = force;
  d.master_position_m = {0.1, 0.0, 0.0};
  d.engaged = engaged;
  protocol::EnvFeedback fb;
  for (int i = 0; i < 10; ++i) {
    s->send(d);
    fb = testing::expect_message<protocol::EnvFeedback>(*s);
  }
  s->send(protocol::Bye{"done"});
  return fb;
}

TEST(EngagementOnTheWire, ACouplingSlaveFollowsA16MastersFlagAndA15MastersForce) {
  slave::SlaveConfig config;
  config.coupling.at_slave = true;
  testing::SlaveFixture slave(config);
  // Each lockstep session steps a fresh model: the same demands give the same feedback, bit for bit.
  const auto free = after_ten(slave, 6, false, {});
  const auto coupled = after_ten(slave, 6, true, {});
  EXPECT_NE(coupled.slave_position_m, free.slave_position_m) << "the coupling pulls the slave to 0.1 m";
  // A 1.6 slave asks a 1.5 master nothing new: its F_s (the master's coupling, never exactly zero while it
  // is engaged) says engaged, zero says not. The flag the test sets is not even sent in a 1.5 session.
  EXPECT_EQ(after_ten(slave, 5, true, {}).slave_position_m, free.slave_position_m);
  EXPECT_EQ(after_ten(slave, 5, std::nullopt, {0.5, 0, 0}).slave_position_m, coupled.slave_position_m);
  // A 1.6 master's flag wins over its F_s: not engaged means free, whatever F_s it sends.
  EXPECT_EQ(after_ten(slave, 6, false, {0.5, 0, 0}).slave_position_m, free.slave_position_m);
}

std::vector<std::uint32_t> demand_lengths_at(std::uint8_t minor) {
  testing::SlaveOfMinor peer(minor);
  master::TcpLockstepLink link(peer.endpoint(), 1000.0, "1.6 master");
  EXPECT_EQ(link.welcome().version.minor, minor);
  ForceDemand d{{1, 0, 0}, {}, {}, 0.5};
  d.engaged = true;
  for (int i = 0; i < 2; ++i) link.exchange(d, 0);
  link.close("done");
  return peer.demand_lengths;
}

TEST(EngagementOnTheWire, A16MasterSendsA15SlaveTheDemandWithoutTheFlagAndA16OneWithIt) {
  // 72 bytes of F_s, p_m and v_m, 8 of W_in (since 1.4), 1 of flags (since 1.6).
  EXPECT_EQ(demand_lengths_at(5), (std::vector<std::uint32_t>{80, 80}));
  EXPECT_EQ(demand_lengths_at(6), (std::vector<std::uint32_t>{81, 81}));
}

}  // namespace
}  // namespace forcelink
