// Seed 001's 1-DOF teleoperator split in two — master arm in forcelink-master, slave arm in the slave, the
// coupling F_s = K_f·(X_m − X_s) + B_f·(Ẋ_m − Ẋ_s) computed on the master and sent over loopback TCP in
// lockstep — against the same equations (eqs. 1–2, signs corrected) integrated as one system in process.
#include <gtest/gtest.h>

#include <cmath>

#include "common/trial/vector_sink.hpp"
#include "master/control/master_controller.hpp"
#include "master/devices/sim/arm_device.hpp"
#include "master/link/realtime_client.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "master/trial/realtime_trial.hpp"
#include "master/trial/trial.hpp"
#include "support/coupled_arms.hpp"
#include "support/lockstep_rows.hpp"
#include "support/slave_fixture.hpp"

namespace forcelink {
namespace {

struct SplitError {
  double worst_m = 0, worst_s = 0, peak = 0;
  bool hit_wall = false;
};

/// The split run at `rate_hz`, the coupling closed on the master or at the slave, against the whole system.
SplitError split_against_whole(double rate_hz, bool coupling_at_slave) {
  slave::SlaveConfig slave_config;
  slave_config.environment.model.select("arm1dof");
  slave_config.max_demand = 10.0;
  slave_config.coupling.at_slave = coupling_at_slave;
  testing::SlaveFixture slave(slave_config);

  const double dt = 1.0 / rate_hz;
  const double torque = 0.02;  // [N·m] operator's step torque: drives the slave arm into the wall
  master::MappingConfig mapping;
  mapping.kind = master::MappingKind::kCoupling;
  mapping.engage_below = 1.0;
  master::TorqueProfile profile;
  profile.amplitude_nm = torque;
  profile.duration_s = 1.0;
  const RotaryArmParams master_arm = master::master_arm_defaults();
  master::TrialParts parts(
      master::simulated_rig<master::ArmDevice>(master_arm, profile, master::DeviceLimits{10.0, 1.0}),
      mapping);
  master::TcpLockstepLink link(slave.endpoint(), rate_hz, "split");
  master::check_coupling_agrees(mapping, link.welcome());
  const std::vector<TrialRow> rows = testing::lockstep_rows(link, parts, dt, 10);

  const auto whole = test::simulate_coupled_arms(
      master_arm, slave_config.environment.model.params<RotaryArmParams>(), mapping.coupling_stiffness.x(),
      mapping.coupling_damping.x(), [&](double) { return torque; }, dt, static_cast<int>(rows.size()));
  SplitError e;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    // Row k holds the master's state before tick k's render; the whole system's state after k ticks.
    const test::CoupledArmsState& w = k == 0 ? test::CoupledArmsState{} : whole[k - 1];
    e.worst_m = std::max(e.worst_m, std::fabs(rows[k].master_position_m[0] - w.xm));
    e.worst_s = std::max(e.worst_s, std::fabs(rows[k].slave_position_m[0] - w.xs));
    e.peak = std::max(e.peak, std::fabs(w.xm));
    e.hit_wall = e.hit_wall || rows[k].contact;
  }
  std::printf(
      "split at %.0f Hz, coupling closed %s: worst master %.2e rad, slave %.2e rad of a motion %.3f rad\n",
      rate_hz, coupling_at_slave ? "at the slave" : "on the master", e.worst_m, e.worst_s, e.peak);
  return e;
}

TEST(SplitEqualsWhole, CoupledArmsOverTcpReproduceTheSingleSystem) {
  // Lockstep time is simulated: a fine step costs only round trips.
  const SplitError e = split_against_whole(10000.0, false);
  EXPECT_TRUE(e.hit_wall) << "the scenario must reach the wall, or the wall is untested";
  // The split system holds the coupling force over each 0.1 ms tick and sees the slave one tick late; the
  // difference must stay within 2 % of the motion's size.
  EXPECT_LT(e.worst_m, 0.02 * e.peak);
  EXPECT_LT(e.worst_s, 0.02 * e.peak);
}

TEST(SplitEqualsWhole, InRealTimeTheCouplingClosedAtTheSlaveKeepsTheLightArmStable) {
  // In real time the master's view of the slave is one to three ticks old. A coupling closed on the master
  // with that delay is past the light slave arm's stability margin (docs/MODELS.md, "Where the coupling is
  // closed"); closed at the slave, on its own state, only the heavy master sees the delay.
  slave::SlaveConfig slave_config;
  slave_config.environment.model.select("arm1dof");
  slave_config.max_demand = 1.0;
  slave_config.coupling.at_slave = true;
  testing::SlaveFixture slave(slave_config);
  master::MappingConfig mapping;
  mapping.kind = master::MappingKind::kCoupling;
  mapping.engage_below = 1.0;
  master::TorqueProfile profile;
  profile.amplitude_nm = 0.02;
  profile.duration_s = 1.0;
  const RotaryArmParams master_arm = master::master_arm_defaults();
  master::TrialParts parts(
      master::simulated_rig<master::ArmDevice>(master_arm, profile, master::DeviceLimits{10.0, 1.0}),
      mapping);
  master::RealtimeClient client(slave.endpoint(), "split-rt", 1000.0, 1.0);
  client.start();
  ASSERT_TRUE(client.wait_connected(std::chrono::seconds(5)));
  master::check_coupling_agrees(mapping, client.welcome());
  VectorSink sink;
  master::TrialOptions options;
  options.dt = 0.001;
  options.max_duration_s = 10;
  options.sink = &sink;
  master::run_realtime(client, parts, options, {});
  client.stop("test over");

  double lowest = 0, highest = 0, master_peak = 0;
  for (const TrialRow& r : sink.rows) {
    lowest = std::min(lowest, r.slave_position_m[0]);
    highest = std::max(highest, r.slave_position_m[0]);
    master_peak = std::max(master_peak, r.master_position_m[0]);
  }
  std::printf("real time, coupling at the slave: slave within [%.3f, %.3f] rad, master peak %.3f rad\n",
              lowest, highest, master_peak);
  ASSERT_GT(sink.rows.size(), 500u);
  // The single system's motion: the master peaks at 0.448 rad, the slave rests on its wall at 0.3 rad and
  // enters it by at most K_f·(0.448 − 0.3)/K_e ≈ 0.04 rad.
  EXPECT_GT(lowest, -0.05);
  EXPECT_LT(highest, 0.36);
  EXPECT_NEAR(master_peak, 0.448, 0.05);
}

}  // namespace
}  // namespace forcelink
