// Seed 001's 3-DOF teleoperator: identical master and slave arms coupled joint by joint
// (configs/master-manipulator3.yaml against configs/slave-manipulator3.yaml), and a Cartesian handle coupled
// to the slave's tip (configs/master-reach-manipulator3.yaml against
// configs/slave-manipulator3-cartesian.yaml); both do the reach task among obstacles the operator does not
// know of.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/config/loader.hpp"
#include "common/error.hpp"
#include "master/devices/sim/manipulator3_device.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "master/operators/reach_operator.hpp"
#include "master/trial/master_config.hpp"
#include "master/trial/trial.hpp"
#include "slave/in_process_link.hpp"
#include "slave/manipulator3.hpp"
#include "slave/slave_config.hpp"
#include "support/lockstep_rows.hpp"
#include "support/slave_fixture.hpp"
#include "support/source_dir.hpp"
#include "support/temp_files.hpp"

namespace forcelink {
namespace {

struct Configs {
  explicit Configs(const std::string& master_file = "configs/master-manipulator3.yaml",
                   const std::string& slave_file = "configs/slave-manipulator3.yaml")
      : master(config::load_file<master::MasterConfig>(testing::source_file(master_file))),
        slave(config::load_file<slave::SlaveConfig>(testing::source_file(slave_file))) {}
  master::MasterConfig master;
  slave::SlaveConfig slave;
  slave::Manipulator3EnvParams& arm() {
    return slave.environment.model.params<slave::Manipulator3EnvParams>();
  }
  master::ReachHand& hand() { return master.device.kind.params<master::Manipulator3DeviceSettings>().hand; }
  /// The task file with its text replaced (a temporary file of the test's own, removed at exit).
  void task(const std::string& yaml) {
    master.task_file = testing::temp_file("m3_task_" + std::to_string(tasks_++) + ".yaml");
    std::ofstream(master.task_file) << yaml;
  }

 private:
  int tasks_ = 0;
};

Configs cartesian() {
  return Configs("configs/master-reach-manipulator3.yaml", "configs/slave-manipulator3-cartesian.yaml");
}

struct TrialRun {
  master::TrialParts parts;
  std::vector<TrialRow> rows;
};

TrialRun run(LockstepLink& link, const master::MasterConfig& config, double seconds) {
  const double dt = 1.0 / config.rate_hz;
  TrialRun r{master::make_trial_parts(config, link.welcome(), dt), {}};
  r.rows = testing::lockstep_rows(link, r.parts, dt, seconds);
  return r;
}

const ReachPlan& plan_of(const TrialRun& r) {
  if (const auto* arm = dynamic_cast<const master::Manipulator3Device*>(r.parts.rig.device.get()))
    return arm->plan();
  return dynamic_cast<const master::ReachOperator&>(*r.parts.rig.device).plan();
}

void expect_same_trial(const Configs& c, double seconds) {
  testing::SlaveFixture slave(c.slave);
  master::TcpLockstepLink tcp(slave.endpoint(), c.master.rate_hz, "m3");
  const auto over_tcp = run(tcp, c.master, seconds).rows;
  slave::InProcessLink in_process(c.slave, c.master.rate_hz);
  const auto local = run(in_process, c.master, seconds).rows;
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
}  // namespace

TEST(Manipulator3Trial, OverTcpInLockstepItIsTheSameTrialAsInProcessBitForBit) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  expect_same_trial(Configs(), 4.0);
}

TEST(Manipulator3Trial, TheCartesianTrialOverTcpInLockstepIsTheSameAsInProcessBitForBit) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  expect_same_trial(cartesian(), 4.0);
}

TEST(Manipulator3Trial, TheSlaveFollowsTheMasterAndComesToItAtRest) {
  Configs c;
  c.arm().obstacles.clear();                                              // free space
  c.task("targets: [{at_m: [0.20, 0.25, 0.10]}]\ntarget_dwell_s: 60\n");  // one reach, then hold it
  slave::InProcessLink link(c.slave, c.master.rate_hz);
  const auto rows = run(link, c.master, 5.0).rows;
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
  const auto& g = c.arm().geometry;
  const double lever = g.reach_max_m + std::abs(g.shoulder_offset_m);
  const double f = c.hand().max_force_n;
  const Vec3 bound = Vec3(f * lever, f * lever, f).cwiseQuotient(c.slave.coupling.stiffness);
  for (int j = 0; j < 3; ++j) EXPECT_LE(worst[j], bound[j]) << "joint " << j;
  EXPECT_LT(rest.maxCoeff(), 1e-4);
}

TEST(Manipulator3Trial, AnUnknownObstacleHoldsTheSlaveAndTheOperatorFeelsIt) {
  Configs c;
  c.hand().reach.tries = 0;  // no detour: the hand keeps pushing toward the target behind the block
  c.hand().reach.stall_s = 60;
  slave::InProcessLink link(c.slave, c.master.rate_hz);
  const TrialRun r = run(link, c.master, 6.0);
  const auto& arm = dynamic_cast<const master::Manipulator3Device&>(*r.parts.rig.device);
  const TrialRow& last = r.rows.back();
  const TaskConfig task = master::load_task(c.master);
  const Vec3 third = task.targets[2].at_m;
  std::printf(
      "blocked: %zu targets reached, tip %.3f m from the third, hand force %.2f N, F_e (%.3f, %.3f, %.3f)\n",
      arm.plan().next_target(), (arm.tip() - third).norm(), arm.hand_force().norm(), last.env_force_n[0],
      last.env_force_n[1], last.env_force_n[2]);
  EXPECT_EQ(arm.plan().next_target(), 2u);  // the block stands before the third target
  EXPECT_EQ(last.contact, 1);               // the slave's link is on it
  // The master is held back too, and at rest the hand holds exactly what the obstacle does: on the master
  // Jᵀ·F_hand balances the rendered coupling, which at the slave balances the obstacle's effort F_e.
  const Vec3 fe(last.env_force_n[0], last.env_force_n[1], last.env_force_n[2]);
  const Vec3 felt =
      Manipulator3Kinematics(c.master.device.kind.params<master::Manipulator3DeviceSettings>().arm.geometry)
          .jacobian(arm.read().position)
          .transpose() *
      arm.hand_force();
  std::printf("the hand holds J^T F_h = (%.3f, %.3f, %.3f) against F_e\n", felt.x(), felt.y(), felt.z());
  EXPECT_GT(fe.norm(), 0.1);
  EXPECT_LT((felt - fe).norm(), 0.02 * fe.norm());
  EXPECT_GT((arm.tip() - third).norm(), task.target_tolerance_m);
}

TEST(Manipulator3Trial, BothOperatorsGoOverTheBlockAndReachEveryTarget) {
  for (Configs c : {Configs(), cartesian()}) {
    slave::InProcessLink link(c.slave, c.master.rate_hz);
    const TrialRun r = run(link, c.master, 40.0);
    const ReachPlan& plan = plan_of(r);
    int contact_rows = 0;
    for (const TrialRow& row : r.rows) contact_rows += row.contact;
    std::printf("%s: %zu targets, %zu given up, %d detours, %d rows in contact, done at %.2f s\n",
                c.master.device.kind.name().c_str(), plan.reached_at().size(), plan.given_up(),
                plan.detours(), contact_rows, r.rows.back().t_s);
    for (double t : plan.reached_at()) std::printf("  reached at %.2f s\n", t);
    EXPECT_TRUE(plan.done());
    EXPECT_EQ(plan.given_up(), 0u);
    EXPECT_GE(plan.detours(), 1) << "the block stands in the way: the operator must have gone round it";
    EXPECT_GT(contact_rows, 0) << "and it found the block by touching it";
  }
}

}  // namespace forcelink

namespace forcelink {

TEST(Manipulator3Trial, AMasterRefusesTheArmInTheOtherFrameNamingTheKey) {
  Configs joint, tip = cartesian();
  std::swap(joint.master.mapping.coupling_stiffness, tip.master.mapping.coupling_stiffness);  // they agree,
  std::swap(joint.master.mapping.coupling_damping, tip.master.mapping.coupling_damping);      // the frame not
  slave::InProcessLink joint_slave(joint.slave, 1000), tip_slave(tip.slave, 1000);
  const auto refusal = [](const master::MasterConfig& m, const protocol::Welcome& w) -> std::string {
    try {
      master::make_trial_parts(m, w, 0.001);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  // Joint angles read as metres, or metres as angles: never run.
  const std::string a = refusal(joint.master, tip_slave.welcome()),
                    b = refusal(tip.master, joint_slave.welcome());
  std::printf("%s\n%s\n", a.c_str(), b.c_str());
  EXPECT_NE(a.find("manipulator3.frame: joint"), std::string::npos) << a;
  EXPECT_NE(b.find("manipulator3.frame: cartesian"), std::string::npos) << b;
}

TEST(Manipulator3Trial, AWorkspaceWithBadAxesIsRefusedWhereItIsWritten) {
  const std::string path = std::filesystem::temp_directory_path() / "forcelink_m3_bad_axes.yaml";
  std::ofstream(path) << "mapping:\n  kind: coupling\n  workspace: {axes: \"-z,x,x\"}\n";
  try {
    config::load_file<master::MasterConfig>(path);
    ADD_FAILURE() << "loaded";
  } catch (const ConfigError& e) {
    std::printf("%s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("mapping.workspace.axes"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace forcelink
