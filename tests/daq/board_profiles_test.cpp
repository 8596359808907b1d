// The DAQ layer against real boards' range tables and calibration (tests/comedi_sim/board_profiles.hpp, from
// the kernel's comedi drivers), each with the outcome a lab wiring its arm would want: it works, or it is
// refused at configure time with what the board offers and what to do.
#include <comedi.h>
#include <sys/ioctl.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"
#include "daq/analog_joint.hpp"
#include "daq/comedi_board.hpp"
#include "support/error_of.hpp"
#include "support/process_helpers.hpp"
#include "tests/comedi_sim/simulated_board.hpp"

using namespace forcelink;
using forcelink::testing::error_of;
using forcelink::testing::expect_contains;

namespace {
/// A joint wired as the shipped configs wire it (range 0 in and out, output_limit_v 10 V), on `profile`.
struct JointOnABoard {
  comedi_sim::ComediTestbed bed;
  daq::AnalogJointSettings settings;
  explicit JointOnABoard(comedi_sim::BoardProfile profile) {
    settings.board = bed.add({.cycle_s = 1e-3, .profile = std::move(profile)},
                             [](auto, double, std::span<double> in) { in[0] = 0.5; });
  }
  [[nodiscard]] std::string refusal() const {
    return error_of([&] { daq::AnalogJoint(settings, "environment.analog_arm"); });
  }
};

}  // namespace

TEST(BoardProfiles, AnNiMSeriesBoardWithoutItsSoftCalibrationIsRefusedWithTheCommandThatMakesIt) {
  JointOnABoard j(comedi_sim::ni_pci6251());
  const std::string e = j.refusal();
  expect_contains(e,
                  "/dev/comedi0 (ni_pcimio pci-6251), environment.analog_arm.torque_output: subdevice 1, "
                  "channel 0: the subdevice is soft-calibrated and has no calibration file");
  expect_contains(e, "comedi_soft_calibrate -f /dev/comedi0");
}

TEST(BoardProfiles, AnExternalReferenceRangeIsRefused) {
  JointOnABoard j(comedi_sim::ni_pci6251());
  j.settings.torque_output.range = 2;  // range_ni_M_625x_ao's RANGE_ext(-1, 1)
  const std::string e = j.refusal();
  expect_contains(e, "range 2 [-1, 1] x the external reference is a fraction of an external reference");
  expect_contains(e, "use range 0 ([-10, 10] V)");  // the one that covers output_limit_v 10 V
}

TEST(BoardProfiles, ACbPcidasRangeZeroOfFiveVoltsIsRefusedForATenVoltLimitAndTheRangeThatServesIsNamed) {
  JointOnABoard j(comedi_sim::cb_pcidas1602_16());
  const std::string e = j.refusal();
  expect_contains(e,
                  "/dev/comedi0 (cb_pcidas pci-das1602/16), environment.analog_arm.torque_output: "
                  "subdevice 1, channel 0: range 0 [-5, 5] V does not cover output_limit_v 10 V");
  expect_contains(e, "the channel's ranges: 0: [-5, 5] V, 1: [-10, 10] V, 2: [0, 5] V, 3: [0, 10] V");
  expect_contains(e, "use range 1 ([-10, 10] V), or range -1 to take the best one");
}

TEST(BoardProfiles, ACbPcidasWorksOnTheRangeItNamesOrWithALimitWithinFiveVolts) {
  JointOnABoard j(comedi_sim::cb_pcidas1602_16());
  j.settings.torque_output.range = -1;  // the smallest covering ±10 V: range 1
  {
    daq::AnalogJoint joint(j.settings, "environment.analog_arm");
    ASSERT_TRUE(joint.command(0.07));  // 7 V at the default 0.01 N·m/V
    EXPECT_NEAR(j.bed.output_v(0, 0), 7.0, 20.0 / 65535);
  }
  j.settings.torque_output.range = 0;
  j.settings.output_limit_v = 5.0;
  daq::AnalogJoint joint(j.settings, "environment.analog_arm");
  ASSERT_TRUE(joint.command(-0.07));  // −7 V asked: clamped to the limit, −5 V, within range 0
  EXPECT_NEAR(j.bed.output_v(0, 0), -5.0, 10.0 / 65535);
  EXPECT_NEAR(joint.output_v(), -5.0, 10.0 / 65535);
}

TEST(BoardProfiles, AnAdvantechPci1710WithOnlyUnipolarOutputsIsRefusedWithWhatToWireInstead) {
  JointOnABoard j(comedi_sim::adv_pci1710());
  for (int range : {0, -1}) {
    j.settings.torque_output.range = range;
    const std::string e = j.refusal();
    expect_contains(e,
                    "/dev/comedi0 (adv_pci1710 pci1710), environment.analog_arm.torque_output: subdevice 1");
    expect_contains(e, "0: [0, 5] V, 1: [0, 10] V, 2: [0, 1] x the external reference");
    expect_contains(e, "wire the amplifier's command input to a bipolar volt output");
    if (range == 0) expect_contains(e, "is unipolar: a torque has both signs");
  }
}

TEST(BoardProfiles, TheVoltsReportedOutAreTheConvertersStepNotTheValueAsked) {
  // pci-das1602/16 on ±10 V (range 1): 16 bits, 20 V / 65535 a step. 1.2345678 V lies between two steps;
  // the board reports the one it put out, as the simulated converter holds it.
  JointOnABoard j(comedi_sim::cb_pcidas1602_16());
  daq::ComediBoard board(j.settings.board);
  board.add_output({-1, 0, 1, daq::Reference::kGround}, 10.0, "motor");
  const double asked[] = {1.2345678};
  board.write(asked);
  EXPECT_NEAR(board.output_v(0), j.bed.output_v(0, 0), 1e-9);
  EXPECT_NE(board.output_v(0), asked[0]);
  EXPECT_NEAR(board.output_v(0), asked[0], 10.0 / 65535);
}

namespace {
/// A comedilib calibration file (the format comedi_calibrate writes: lib/calib_lex.l's keys) for `driver`
/// `board` that sets, for range 0 of subdevices 0 and 1, the caldac that trims each converter's offset to
/// the value that nulls it in the profile's model; its path.
std::string calibration_file(const comedi_sim::BoardProfile& p, const std::string& driver,
                             const std::string& board, const std::string& name) {
  const auto nulling = [](const comedi_sim::Converter& c) {
    return static_cast<int>(std::lround(comedi_sim::kCaldacMiddle + c.offset_v / c.trim_v_per_step));
  };
  const auto setting = [&](int subdevice, const comedi_sim::Converter& c) {
    return "{ subdevice => " + std::to_string(subdevice) +
           ", channels => [ 0 ], ranges => [ 0 ], arefs => [ 0 ], caldacs => [ { subdevice => " +
           std::to_string(p.calibration_subdevice) + ", channel => " + std::to_string(c.trim_caldac) +
           ", value => " + std::to_string(nulling(c)) + " } ] }";
  };
  return forcelink::testing::temp_text(name, "{ driver_name => \"" + driver + "\", board_name => \"" + board +
                                                 "\", calibrations => [ " + setting(0, p.inputs) + ", " +
                                                 setting(1, p.outputs) + " ] }\n");
}
}  // namespace

TEST(BoardProfiles, AnNiESeriesBoardIsTrimmedThroughItsCaldacsByItsCalibrationFile) {
  const comedi_sim::BoardProfile profile = comedi_sim::ni_pci6052e();
  JointOnABoard j(profile);
  {  // no calibration file yet: it works, untrimmed — 0 V asked, the converter's offset out
    daq::AnalogJoint joint(j.settings, "environment.analog_arm");
    ASSERT_TRUE(joint.command(0.0));
    EXPECT_NEAR(j.bed.output_v(0, 0), profile.outputs.offset_v, 20.0 / 65535);
    EXPECT_EQ(j.bed.caldac(0, profile.outputs.trim_caldac), comedi_sim::kCaldacMiddle);
  }
  j.settings.calibration_file = calibration_file(profile, "ni_pcimio", "pci-6052e", "pci6052e.calibration");
  daq::AnalogJoint joint(j.settings, "environment.analog_arm");
  EXPECT_NE(j.bed.caldac(0, profile.outputs.trim_caldac), comedi_sim::kCaldacMiddle);  // the file's values
  EXPECT_NE(j.bed.caldac(0, profile.inputs.trim_caldac), comedi_sim::kCaldacMiddle);   // went to the caldacs
  for (const double volts : {0.0, 5.0, -7.5}) {
    ASSERT_TRUE(joint.command(volts * j.settings.nm_per_volt));
    EXPECT_NEAR(j.bed.output_v(0, 0), volts, 20.0 / 65535) << volts;  // within a step: trimmed
  }
  // The input is trimmed too: the plant's 0.5 V reads as 0.5 V, so the angle is 0.5 · rad_per_volt.
  ASSERT_TRUE(joint.sense(1e-3));
  EXPECT_NEAR(joint.angle_rad(), 0.5 * j.settings.rad_per_volt, 2 * 20.0 / 65535 * j.settings.rad_per_volt);
}

TEST(BoardProfiles, ACalibrationFileForAnotherBoardIsRefusedWithTheCommandToMakeThisOnes) {
  const comedi_sim::BoardProfile profile = comedi_sim::ni_pci6052e();
  JointOnABoard j(profile);
  j.settings.calibration_file = calibration_file(profile, "ni_pcimio", "pci-6071e", "pci6071e.calibration");
  const std::string e = j.refusal();
  expect_contains(e, "is for ni_pcimio pci-6071e, not ni_pcimio pci-6052e");
  expect_contains(e, "comedi_calibrate");
}

TEST(BoardProfiles, ANodeWithNoDriverAttachedIsRefusedWithTheHintToAttachOne) {
  JointOnABoard j(comedi_sim::unattached());
  const std::string e = j.refusal();
  expect_contains(e, "/dev/comedi0: no driver is attached to it");
  expect_contains(e, "comedi_config /dev/comedi0 <driver>");
}

TEST(BoardProfiles, An8255EnableLineWorksAndTheOtherLinesItsPortMadeOutputsAreNamed) {
  JointOnABoard j(comedi_sim::cb_pcidas1602_16());
  j.settings.torque_output.range = 1;       // ±10 V
  j.settings.amplifier_enable.channel = 3;  // port A
  daq::AnalogJoint joint(j.settings, "environment.analog_arm");
  EXPECT_TRUE(j.bed.line_high(0, 3));  // raised once the first angle was read: the enable works
  for (int line = 0; line < 8; ++line) EXPECT_TRUE(j.bed.line_is_output(0, line)) << line;  // port A whole
  EXPECT_FALSE(j.bed.line_is_output(0, 8));  // port B untouched
  ASSERT_EQ(joint.board().notes().size(), 1u);
  expect_contains(
      joint.board().notes()[0],
      "environment.analog_arm.amplifier_enable: making line 3 an output made lines 0, 1, 2, 4, 5, 6, 7 "
      "of subdevice 2 outputs too");
  joint.standby(true);
  EXPECT_FALSE(j.bed.line_high(0, 3));
}

TEST(BoardProfiles, ABoardThatFailsToGiveItsRangeTableIsReportedAsSuchNotAsAMissingRange) {
  comedi_sim::ComediTestbed bed;
  daq::AnalogJointSettings settings;
  // comedi_open reads each of the board's three range tables itself: the next one, ComediBoard's, fails.
  settings.board = bed.add({.cycle_s = 1e-3, .failing_request = COMEDI_RANGEINFO, .failing_after = 3},
                           [](auto, double, std::span<double> in) { in[0] = 0.5; });
  const std::string e = error_of([&] { daq::AnalogJoint(settings, "device"); });
  expect_contains(e, "the kernel refused COMEDI_RANGEINFO (Input/output error)");
  EXPECT_EQ(e.find("does not exist"), std::string::npos) << e;
}
