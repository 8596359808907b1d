// The analog_arm master device through the DAQ layer and a simulated board, against the simulated arm of
// the same parameters (master::ArmDevice): the same trajectory within the converters' quantisation.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"
#include "common/model/rotary_arm.hpp"
#include "master/devices/analog/analog_arm_device.hpp"
#include "master/devices/sim/arm_device.hpp"
#include "support/error_of.hpp"
#include "tests/comedi_sim/simulated_board.hpp"
#include "support/loop_tick.hpp"

using namespace forcelink;
using forcelink::testing::error_of;

namespace {
using forcelink::testing::kDt;
constexpr double kOperatorNm = 0.02;  // the operator's steady push on the arm

/// Seed 001's master arm (Table 1) behind an amplifier and a motor, read by a potentiometer. The plant runs
/// on umockdev's worker thread: the test reaches what it shares with it through the board.
struct ArmOnABoard {
  master::AnalogArmSettings settings;
  RotaryArm arm{master::master_arm_defaults()};
  bool wire_broken = false;
  double amplifier_saw_v = 0;
  comedi_sim::ComediTestbed bed;
  std::string node;
  explicit ArmOnABoard(comedi_sim::SimulatedBoardConfig board = {}) {
    board.cycle_s = kDt;
    node = bed.add(board, [this](std::span<const double> held, double dt, std::span<double> in) {
      amplifier_saw_v = held[0];
      if (dt > 0) arm.step(kOperatorNm + held[0] * settings.nm_per_volt, dt);
      in[0] = wire_broken ? 11.0 : (arm.angle() - settings.angle_offset_rad) / settings.rad_per_volt;
    });
    settings.board = node;
  }
  void break_wire() {
    bed.with(0, [&] { wire_broken = true; });
  }
  [[nodiscard]] double amplifier_saw() const {
    return bed.with(0, [&] { return amplifier_saw_v; });
  }
};
}  // namespace

TEST(AnalogArm, FollowsTheSimulatedArmWithinTheConvertersQuantisation) {
  ArmOnABoard rig;
  master::AnalogArmDevice analog(rig.settings, {});
  master::TorqueProfile push;
  push.amplitude_nm = kOperatorNm;
  master::ArmDevice simulated(master::master_arm_defaults(), push, {});
  // The analog device's first reading is at rest; its next one comes a tick later, the arm having moved
  // under the 0 V it was opened with: that tick for the simulated arm too.
  simulated.render(Vec3::Zero(), kDt);
  const double lsb_rad = rig.settings.rad_per_volt * 20.0 / 65535;
  double worst = 0;
  for (int k = 0; k < 3000; ++k) {
    // A spring toward zero, rendered on both from each one's own angle, read at the start of the tick.
    analog.sense();
    worst = std::max(worst, std::abs(analog.read().position.x() - simulated.read().position.x()));
    analog.render(Vec3(-0.05 * analog.read().position.x(), 0, 0), kDt);
    simulated.render(Vec3(-0.05 * simulated.read().position.x(), 0, 0), kDt);
  }
  std::printf("analog arm vs simulated arm: worst angle difference %.1f urad (one input step: %.1f urad)\n",
              worst * 1e6, lsb_rad * 1e6);
  EXPECT_GT(std::abs(simulated.read().position.x()), 0.1);  // it moved
  EXPECT_LT(worst, 3 * lsb_rad);
}

TEST(AnalogArm, ABrokenWireIsAFaultAndZeroVolts) {
  ArmOnABoard rig;
  master::AnalogArmDevice analog(rig.settings, {});
  analog.render(Vec3(0.05, 0, 0), kDt);
  EXPECT_GT(rig.bed.output_v(0, 0), 1.0);
  rig.break_wire();
  analog.sense();
  ASSERT_TRUE(analog.fault());
  EXPECT_NE(std::string(analog.fault().text).find("end of its range"), std::string::npos) << analog.fault().text;
  EXPECT_EQ(analog.fault().kind, FaultKind::kImplausible);
  EXPECT_FALSE(analog.read().ready);
  EXPECT_NEAR(rig.bed.output_v(0, 0), 0.0, 1e-3);
  analog.render(Vec3(0.05, 0, 0), kDt);  // nothing more goes out
  EXPECT_NEAR(rig.bed.output_v(0, 0), 0.0, 1e-3);
}

TEST(AnalogArm, ZeroVoltsOnExitAndALimitBeforeConversion) {
  ArmOnABoard rig;
  rig.settings.output_limit_v = 2.0;
  {
    master::AnalogArmDevice analog(rig.settings, {});
    analog.render(Vec3(1.0, 0, 0), kDt);  // 100 V asked
    EXPECT_NEAR(rig.bed.output_v(0, 0), 2.0, 1e-3);
  }
  EXPECT_NEAR(rig.bed.output_v(0, 0), 0.0, 1e-3);
}

TEST(AnalogArm, AMissingBoardIsNamed) {
  master::AnalogArmSettings s;
  s.board = "/dev/comedi5";
  EXPECT_NE(error_of([&] { master::AnalogArmDevice(s, {}); }).find("/dev/comedi5: no such device"),
            std::string::npos);
}

TEST(AnalogArm, TheAmplifierIsEnabledOnlyWhileTheDeviceRunsWithoutAFault) {
  comedi_sim::SimulatedBoardConfig board;
  board.amplifier_enable = 3;
  ArmOnABoard rig(board);
  rig.settings.amplifier_enable.channel = 3;
  {
    master::AnalogArmDevice analog(rig.settings, {});
    EXPECT_TRUE(rig.bed.line_high(0, 3));
    analog.render(Vec3(0.05, 0, 0), kDt);
    analog.sense();  // the next tick: the arm has had the held output for one
    EXPECT_NEAR(rig.amplifier_saw(), 5.0, 1e-3);  // enabled: the amplifier passes the command
  }
  EXPECT_FALSE(rig.bed.line_high(0, 3));  // low on exit
  master::AnalogArmDevice analog(rig.settings, {});
  rig.break_wire();
  analog.sense();
  ASSERT_TRUE(analog.fault());
  EXPECT_FALSE(rig.bed.line_high(0, 3));  // low on a fault
}

TEST(AnalogArm, AnEnableLineTheBoardLacksIsNamed) {
  ArmOnABoard rig;
  rig.settings.amplifier_enable.channel = 9;
  EXPECT_NE(error_of([&] {
              master::AnalogArmDevice(rig.settings, {});
            }).find("device.amplifier_enable: channel 9 does not exist (subdevice 2 has 8)"),
            std::string::npos);
  rig.settings.amplifier_enable = {0, 1};
  EXPECT_NE(error_of([&] {
              master::AnalogArmDevice(rig.settings, {});
            }).find("subdevice 0 is not a digital output"),
            std::string::npos);
}
