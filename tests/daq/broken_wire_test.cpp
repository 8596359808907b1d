// A broken potentiometer wire on a multiplexed board (the simulated board's open input: it reads what the
// converter last converted, or that charge wandering), which does not read the end of the range: the joint's
// plausibility check (max_rate_rad_s) makes it a fault naming the channel, at 0 V with the enable line low,
// while fast but possible motion is not one.
#include <gtest/gtest.h>

#include <cmath>

#include "daq/analog_joint.hpp"
#include "support/error_of.hpp"
#include "tests/comedi_sim/simulated_board.hpp"
#include "support/loop_tick.hpp"

using namespace forcelink;
using forcelink::testing::expect_contains;

namespace {
using forcelink::testing::kDt;
constexpr int kEnableLine = 2;

/// A joint wired as the slave's (0.3 rad/V, 0.1 N·m/V, the enable on line 2), a torque sensor on input 1
/// after the angle in each read list, on a board whose plant gives the angle `angle_at(t)` and 0 N·m.
struct JointWithAnOpenInput {
  comedi_sim::ComediTestbed bed;
  daq::AnalogJointSettings settings;
  std::function<double(double)> angle_at;
  double t = 0;  // [s] the plant's time, on the board's worker thread

  explicit JointWithAnOpenInput(std::function<double(double)> angle,
                                comedi_sim::SimulatedBoardConfig board = {})
      : angle_at(std::move(angle)) {
    settings.nm_per_volt = 0.1;
    settings.torque_sensor.wired = true;
    settings.amplifier_enable.channel = kEnableLine;
    board.cycle_s = kDt;
    board.amplifier_enable = kEnableLine;
    settings.board = bed.add(board, [this](auto, double dt, std::span<double> in) {
      t += dt;
      in[0] = angle_at(t) / settings.rad_per_volt;
      in[1] = 0.0;  // no torque on the sensor: its channel reads 0 V
    });
  }
  /// Ticks until a fault or `ticks` pass; the ticks that read without one.
  int run(daq::AnalogJoint& joint, int ticks) {
    int k = 0;
    for (; k < ticks && joint.sense(kDt); ++k) joint.command(0.05);
    return k;
  }
};

}  // namespace

TEST(BrokenWire, AnOpenAngleInputReadingThePreviousChannelIsAFaultNamingItAtZeroVolts) {
  JointWithAnOpenInput rig([](double) { return 0.2; });  // the arm at rest at 0.2 rad: 0.67 V
  rig.settings.plausibility.max_rate_rad_s = 20;         // a lab's bound: twice the fastest trial it ran
  daq::AnalogJoint joint(rig.settings, "environment.analog_arm");
  ASSERT_EQ(rig.run(joint, 20), 20) << joint.fault();
  EXPECT_NEAR(rig.bed.output_v(0, 0), 0.5, 1e-3);
  rig.bed.set_open_input(0, 0, comedi_sim::OpenInput::kPreviousChannel);
  // The angle now reads the sensor's 0 V, converted last in the previous list: 0.2 rad in one tick,
  // mid-range.
  EXPECT_EQ(rig.run(joint, 20), 0);
  // (A tick later than 10 ms on a loaded machine would hide the jump: the rate is taken over the longer of
  // the tick and the time between the reads.)
  expect_contains(joint.fault(), "/dev/comedi0, environment.analog_arm.angle_input moved 0.2 rad in ");
  expect_contains(joint.fault(), "beyond max_rate_rad_s 20): a broken wire");
  EXPECT_NEAR(rig.bed.output_v(0, 0), 0.0, 1e-3);
  EXPECT_FALSE(rig.bed.line_high(0, kEnableLine));
  EXPECT_FALSE(joint.sense(kDt));  // a fault lasts
}

TEST(BrokenWire, AFloatingInputIsAFaultUnderTheBoundDerivedFromTheArm) {
  // The master's arm (Table 1: m_m): the motor's 1 N·m across the pot's 6 rad reaches
  // √(2·(1/837.218e-6)·6) ≈ 120 rad/s; a floating input steps by 1 V (0.3 rad) a read.
  JointWithAnOpenInput rig([](double) { return 0.2; });
  rig.settings.plausibility.inertia_kgm2 = 837.218e-6;
  daq::AnalogJoint joint(rig.settings, "device");
  EXPECT_NEAR(joint.max_rate_rad_s(), std::sqrt(2 * (10 * 0.1) / 837.218e-6 * (20 * 0.3)), 1);
  ASSERT_EQ(rig.run(joint, 20), 20) << joint.fault();
  rig.bed.set_open_input(0, 0, comedi_sim::OpenInput::kFloating);
  EXPECT_LT(rig.run(joint, 50), 50);
  expect_contains(joint.fault(), "device.angle_input moved");
  EXPECT_NEAR(rig.bed.output_v(0, 0), 0.0, 1e-3);
  EXPECT_FALSE(rig.bed.line_high(0, kEnableLine));
}

TEST(BrokenWire, MotionJustUnderTheBoundIsNoFaultAndOverItIs) {
  // A sine whose peak rate is 0.9 (then 2) of a configured 20 rad/s: 0.5 rad at ω = 36 (80) rad/s. (Over it
  // by 2: a read late by more than a tick, on a loaded machine, spreads the step over the longer time.)
  for (const double fraction : {0.9, 2.0}) {
    const double w = fraction * 20 / 0.5;
    JointWithAnOpenInput rig([w](double t) { return 0.5 * std::sin(w * t); });
    rig.settings.plausibility.max_rate_rad_s = 20;
    daq::AnalogJoint joint(rig.settings, "device");
    const int ran = rig.run(joint, 1000);
    if (fraction < 1) {
      EXPECT_EQ(ran, 1000) << joint.fault();
    } else {
      EXPECT_LT(ran, 1000);
      expect_contains(joint.fault(), "beyond max_rate_rad_s 20");
    }
  }
}
