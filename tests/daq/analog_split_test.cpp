// Seed 001's prototype end to end through the DAQ path: the master arm on one simulated ±10 V board, read
// by forcelink's analog_arm device; the position-position coupling computed on the master and sent over
// loopback TCP in lockstep; the slave server's analog_arm environment driving the slave arm on a second
// board. Against the same system integrated as one (eqs. 1–2) and against the simulated split.
#include <gtest/gtest.h>

#include <cmath>

#include "master/control/master_controller.hpp"
#include "master/devices/analog/analog_arm_device.hpp"
#include "master/devices/sim/arm_device.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "master/trial/trial.hpp"
#include "slave/analog/analog_arm.hpp"
#include "support/coupled_arms.hpp"
#include "support/lockstep_rows.hpp"
#include "support/slave_fixture.hpp"
#include "tests/comedi_sim/arm_plant.hpp"
#include "tests/comedi_sim/simulated_board.hpp"

using namespace forcelink;

namespace {
constexpr double kRateHz = 10000.0, kSplitDt = 1.0 / kRateHz;  // the simulated split's rate: its bound holds there
constexpr double kTorque = 0.02;  // [N·m] the operator's step: drives the slave arm into its wall

master::MappingConfig coupling() {
  master::MappingConfig m;
  m.kind = master::MappingKind::kCoupling;
  m.engage_below = 1.0;
  return m;
}

std::vector<TrialRow> run_split(const boost::asio::ip::tcp::endpoint& slave, master::Rig rig,
                                double seconds) {
  master::TrialParts parts(std::move(rig), coupling());
  master::TcpLockstepLink link(slave, kRateHz, "split");
  return forcelink::testing::lockstep_rows(link, parts, kSplitDt, seconds);
}
}  // namespace

TEST(AnalogSplit, TheCoupledArmsThroughTwoBoardsReproduceTheSingleSystem) {
  const RotaryArmParams master_arm = master::master_arm_defaults(), slave_arm{};
  master::TorqueProfile push;
  push.amplitude_nm = kTorque;

  // Two boards, each with its arm behind it on the board's clock: one list, one tick.
  comedi_sim::ComediTestbed bed;
  master::AnalogArmSettings master_wiring;
  master_wiring.nm_per_volt = 0.1;
  comedi_sim::ArmPlant master_plant(master_arm, master_wiring, [&](double t) { return push.at(t); });
  const comedi_sim::SimulatedBoardConfig ticking{.cycle_s = kSplitDt};
  master_wiring.board = bed.add(ticking, [&](auto held, double dt, auto in) { master_plant(held, dt, in); });
  slave::AnalogArmParams slave_params;
  slave_params.joint.nm_per_volt = 0.1;
  comedi_sim::ArmPlant slave_plant(slave_arm, slave_params.joint);
  slave_params.joint.board = bed.add(ticking, [&](auto held, double dt, auto in) { slave_plant(held, dt, in); });

  slave::SlaveConfig slave_config;
  slave_config.max_demand = 1.0;
  slave_config.watchdog_ms = 5000;  // a loaded machine must not let the loop take the arm back mid-run
  slave_config.environment.model.select("analog_arm");
  slave_config.environment.model.params<slave::AnalogArmParams>() = slave_params;
  const double seconds = 0.6;  // past the first contact with the wall (at 0.16 s) and its rebound
  std::vector<TrialRow> daq;
  {
    forcelink::testing::SlaveFixture slave(slave_config);
    daq = run_split(
        slave.endpoint(),
        {std::make_shared<master::AnalogArmDevice>(master_wiring, master::DeviceLimits{10.0, 1.0}), nullptr},
        seconds);
  }
  // The same split with simulated arms (the existing split-equals-whole, at this rate).
  slave::SlaveConfig simulated = slave_config;
  simulated.environment.model.select("arm1dof");
  std::vector<TrialRow> sim;
  {
    forcelink::testing::SlaveFixture slave(simulated);
    sim = run_split(
        slave.endpoint(),
        master::simulated_rig<master::ArmDevice>(master_arm, push, master::DeviceLimits{10.0, 1.0}), seconds);
  }
  ASSERT_GT(daq.size(), 1000u);
  const auto whole = test::simulate_coupled_arms(
      master_arm, slave_arm, 1.0, 1e-3, [&](double t) { return push.at(t); }, kSplitDt,
      static_cast<int>(daq.size()));
  double worst_daq = 0, worst_sim = 0, worst_between = 0, peak = 0;
  bool hit_wall = false;
  for (std::size_t k = 0; k < daq.size() && k < sim.size(); ++k) {
    const test::CoupledArmsState& w = k == 0 ? test::CoupledArmsState{} : whole[k - 1];
    const double xm = daq[k].master_position_m[0], xs = daq[k].slave_position_m[0];
    worst_daq = std::max({worst_daq, std::fabs(xm - w.xm), std::fabs(xs - w.xs)});
    worst_sim = std::max({worst_sim, std::fabs(sim[k].master_position_m[0] - w.xm),
                          std::fabs(sim[k].slave_position_m[0] - w.xs)});
    worst_between = std::max({worst_between, std::fabs(xm - sim[k].master_position_m[0]),
                              std::fabs(xs - sim[k].slave_position_m[0])});
    peak = std::max(peak, std::fabs(w.xm));
    hit_wall = hit_wall || w.xs > slave_arm.wall_angle_rad;
  }
  const double lsb = 0.3 * 20.0 / 65535;
  std::printf(
      "split through two boards vs the whole system: worst %.2e rad (simulated split: %.2e rad; between the "
      "two %.2e rad = %.1f input steps) of a motion %.3f rad\n",
      worst_daq, worst_sim, worst_between, worst_between / lsb, peak);
  EXPECT_TRUE(hit_wall) << "the scenario must reach the wall, or the wall is untested";
  EXPECT_LT(worst_daq, 0.02 * peak);  // the simulated split's bound (split_equals_whole_test.cpp)
}
