// Seed 001's 3-DOF teleoperator (configs/master-manipulator3.yaml against configs/slave-manipulator3.yaml):
// identical master and slave arms, joint-space position-position coupling closed at the slave, a scripted
// hand reaching targets among obstacles it does not know of.
#include <gtest/gtest.h>

#include <cstring>

#include "common/config/loader.hpp"
#include "master/manipulator3_device.hpp"
#include "master/master_config.hpp"
#include "master/tcp_lockstep_link.hpp"
#include "master/trial.hpp"
#include "slave/in_process_link.hpp"
#include "slave/slave_config.hpp"
#include "support/lockstep_rows.hpp"
#include "support/slave_fixture.hpp"
#include "support/source_dir.hpp"

namespace forcelink {
namespace {

struct Configs {
  master::MasterConfig master =
      config::load_file<master::MasterConfig>(testing::source_file("configs/master-manipulator3.yaml"));
  slave::SlaveConfig slave =
      config::load_file<slave::SlaveConfig>(testing::source_file("configs/slave-manipulator3.yaml"));
};

std::vector<TrialRow> run(LockstepLink& link, const master::MasterConfig& config, double seconds) {
  const double dt = 1.0 / config.rate_hz;
  master::TrialParts parts = master::make_trial_parts(config, link.welcome(), dt);
  return testing::lockstep_rows(link, parts, dt, seconds);
}
}  // namespace

TEST(Manipulator3Trial, OverTcpInLockstepItIsTheSameTrialAsInProcessBitForBit) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  const Configs c;
  testing::SlaveFixture slave(c.slave);
  master::TcpLockstepLink tcp(slave.endpoint(), c.master.rate_hz, "m3");
  const auto over_tcp = run(tcp, c.master, 3.0);
  slave::InProcessLink in_process(c.slave, c.master.rate_hz);
  const auto local = run(in_process, c.master, 3.0);
  ASSERT_EQ(over_tcp.size(), local.size());
  ASSERT_GT(over_tcp.size(), 2000u);
  int contacts = 0;
  for (std::size_t k = 0; k < local.size(); ++k) {
    TrialRow a = over_tcp[k], b = local[k];
    a.rtt_us = b.rtt_us = a.age_us = b.age_us = 0;  // measured, not computed
    ASSERT_EQ(std::memcmp(a.slave_position_m.data(), b.slave_position_m.data(), sizeof(double) * 3), 0) << k;
    ASSERT_EQ(std::memcmp(a.master_position_m.data(), b.master_position_m.data(), sizeof(double) * 3), 0)
        << k;
    ASSERT_EQ(std::memcmp(a.env_force_n.data(), b.env_force_n.data(), sizeof(double) * 3), 0) << k;
    ASSERT_EQ(std::memcmp(a.operator_force_n.data(), b.operator_force_n.data(), sizeof(double) * 3), 0) << k;
    contacts += a.contact;
  }
  EXPECT_GT(contacts, 0) << "the run must reach an obstacle, or contact is untested";
}

TEST(Manipulator3Trial, TheSlaveFollowsTheMasterAndComesToItAtRest) {
  Configs c;
  c.slave.environment.model.params<Manipulator3Params>().obstacles.clear();  // free space
  auto& hand = c.master.device.kind.params<master::Manipulator3DeviceSettings>().hand;
  hand.targets = {hand.targets[1]};  // one reach from the start, then the hand holds the tip there
  hand.dwell_s = 100.0;
  slave::InProcessLink link(c.slave, c.master.rate_hz);
  const auto rows = run(link, c.master, 5.0);
  Vec3 worst = Vec3::Zero();
  for (const TrialRow& r : rows)
    for (int j = 0; j < 3; ++j)
      worst[j] = std::max(worst[j], std::abs(r.master_position_m[j] - r.slave_position_m[j]));
  const TrialRow& last = rows.back();
  Vec3 rest;
  for (int j = 0; j < 3; ++j) rest[j] = std::abs(last.master_position_m[j] - last.slave_position_m[j]);
  std::printf("free space: worst |q_m - q_s| = (%.2e rad, %.2e rad, %.2e m), at rest (%.1e, %.1e, %.1e)\n",
              worst.x(), worst.y(), worst.z(), rest.x(), rest.y(), rest.z());
  // The bound: the coupling K·e carries the slave's share of whatever accelerates the pair, and nothing
  // accelerates them but the hand, whose effort on a joint is at most F_max times its lever (the reach plus
  // the offset for θ1 and θ2, one for d3): |e_j| ≤ F_max·lever_j / K_j. At rest nothing is carried: e → 0.
  const auto& g = c.slave.environment.model.params<Manipulator3Params>().geometry;
  const double lever = g.reach_max_m + std::abs(g.shoulder_offset_m);
  const Vec3 bound = Vec3(hand.max_force_n * lever, hand.max_force_n * lever, hand.max_force_n)
                         .cwiseQuotient(c.slave.coupling.stiffness);
  for (int j = 0; j < 3; ++j) EXPECT_LE(worst[j], bound[j]) << "joint " << j;
  EXPECT_LT(rest.maxCoeff(), 1e-4);
}

TEST(Manipulator3Trial, AnUnknownObstacleHoldsTheSlaveAndTheOperatorFeelsIt) {
  const Configs c;
  slave::InProcessLink link(c.slave, c.master.rate_hz);
  const double dt = 1.0 / c.master.rate_hz;
  master::TrialParts parts = master::make_trial_parts(c.master, link.welcome(), dt);
  auto* arm = dynamic_cast<master::Manipulator3Device*>(parts.rig.device.get());
  ASSERT_NE(arm, nullptr);
  const auto rows = testing::lockstep_rows(link, parts, dt, 6.0);
  const TrialRow& last = rows.back();
  const Vec3 third = c.master.device.kind.params<master::Manipulator3DeviceSettings>().hand.targets[2].at_m;
  std::printf(
      "blocked: %zu targets reached, tip %.3f m from the third, hand force %.2f N, F_e (%.3f, %.3f, %.3f)\n",
      arm->targets_reached(), (arm->tip() - third).norm(), arm->hand_force().norm(), last.env_force_n[0],
      last.env_force_n[1], last.env_force_n[2]);
  EXPECT_EQ(arm->targets_reached(), 2u);  // the block stands before the third target
  EXPECT_EQ(last.contact, 1);             // the slave's link is on it
  // The master is held back too, and at rest the hand holds exactly what the obstacle does: on the master
  // Jᵀ·F_hand balances the rendered coupling, which at the slave balances the obstacle's effort F_e.
  const Vec3 fe(last.env_force_n[0], last.env_force_n[1], last.env_force_n[2]);
  const Vec3 felt =
      Manipulator3Kinematics(c.master.device.kind.params<master::Manipulator3DeviceSettings>().arm.geometry)
          .jacobian(arm->read().position)
          .transpose() *
      arm->hand_force();
  std::printf("the hand holds J^T F_h = (%.3f, %.3f, %.3f) against F_e\n", felt.x(), felt.y(), felt.z());
  EXPECT_GT(fe.norm(), 0.1);
  EXPECT_LT((felt - fe).norm(), 0.02 * fe.norm());
  EXPECT_GT((arm->tip() - third).norm(),
            c.master.device.kind.params<master::Manipulator3DeviceSettings>().hand.tolerance_m);
}

}  // namespace forcelink
