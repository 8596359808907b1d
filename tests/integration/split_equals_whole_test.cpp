// Seed 001's 1-DOF teleoperator split in two — master arm in forcelink-master, slave arm in the slave, the
// coupling F_s = K_f·(X_m − X_s) + B_f·(Ẋ_m − Ẋ_s) computed on the master and sent over loopback TCP in
// lockstep — against the same equations (eqs. 1–2, signs corrected) integrated as one system in process.
#include <gtest/gtest.h>

#include <cmath>

#include "common/trial/vector_sink.hpp"
#include "master/arm_device.hpp"
#include "master/master_controller.hpp"
#include "master/tcp_lockstep_link.hpp"
#include "master/trial.hpp"
#include "support/coupled_arms.hpp"
#include "support/slave_fixture.hpp"

namespace forcelink {
namespace {

TEST(SplitEqualsWhole, CoupledArmsOverTcpReproduceTheSingleSystem) {
  slave::SlaveConfig slave_config;
  slave_config.environment.model.select("arm1dof");
  slave_config.max_demand = 10.0;
  testing::SlaveFixture slave(slave_config);

  const double rate_hz = 10000.0;  // lockstep time is simulated: a fine step costs only round trips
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
  VectorSink sink;
  master::TrialOptions options;
  options.dt = dt;
  options.max_duration_s = 10;
  options.sink = &sink;
  master::run_lockstep(link, parts, options);

  const auto whole = test::simulate_coupled_arms(
      master_arm, slave_config.environment.model.params<RotaryArmParams>(), mapping.coupling_stiffness,
      mapping.coupling_damping, [&](double) { return torque; }, dt, static_cast<int>(sink.rows.size()));
  double worst_m = 0, worst_s = 0, peak = 0;
  bool hit_wall = false;
  for (std::size_t k = 0; k < sink.rows.size(); ++k) {
    // Row k holds the master's state before tick k's render; the whole system's state after k ticks.
    const test::CoupledArmsState& w = k == 0 ? test::CoupledArmsState{} : whole[k - 1];
    worst_m = std::max(worst_m, std::fabs(sink.rows[k].master_position_m[0] - w.xm));
    worst_s = std::max(worst_s, std::fabs(sink.rows[k].slave_position_m[0] - w.xs));
    peak = std::max(peak, std::fabs(w.xm));
    hit_wall = hit_wall || sink.rows[k].contact;
  }
  EXPECT_TRUE(hit_wall) << "the scenario must reach the wall, or the wall is untested";
  // The split system holds the coupling force over each 0.1 ms tick and sees the slave one tick late; the
  // difference must stay within 2 % of the motion's size.
  EXPECT_LT(worst_m, 0.02 * peak) << "peak " << peak;
  EXPECT_LT(worst_s, 0.02 * peak) << "peak " << peak;
}

}  // namespace
}  // namespace forcelink
