// The DAQ layer — the code that drives a real ±10 V board — against boards simulated below comedilib
// (tests/comedi_sim). This program re-runs itself under umockdev's preload library.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "common/error.hpp"
#include "daq/calibration.hpp"
#include "daq/comedi_board.hpp"
#include "daq/last_resort_zero.hpp"
#include "master/devices/analog/analog_arm_kind.hpp"
#include "slave/analog/analog_arm_kind.hpp"
#include "support/error_of.hpp"
#include "tests/comedi_sim/simulated_board.hpp"
#include "tests/support/umockdev.hpp"

using namespace forcelink;
using daq::AnalogChannel;
using daq::ComediBoard;
using forcelink::testing::error_of;

namespace {
constexpr double kLsb = 20.0 / 65535;  // one step of a 16-bit converter on ±10 V

AnalogChannel channel(int subdevice, int number, int range = 0) {
  AnalogChannel c;
  c.subdevice = subdevice;
  c.channel = number;
  c.range = range;
  return c;
}

/// A board whose output 0 is wired to input 0, with input 1 held at `input1_v`.
struct WiredBoard {
  comedi_sim::ComediTestbed bed;
  double input1_v = 1.0;
  std::string node = bed.add({}, [this](std::span<const double> held, double, std::span<double> in) {
    in[0] = held[0];
    in[1] = input1_v;
  });
};
}  // namespace

TEST(ComediBoard, WritesAndReadsVoltsThroughTheBoardsRanges) {
  WiredBoard w;
  ComediBoard board(w.node);
  board.add_output(channel(-1, 0), 10.0, "motor");
  board.add_input(channel(-1, 0), "angle");
  for (double v : {2.5, -7.25, 0.0, 9.5}) {
    const double out[] = {v};
    double in[1] = {};
    board.write(out);
    board.read(in);  // the next list: the wire carries what the converter holds
    EXPECT_NEAR(in[0], v, kLsb) << v;
    EXPECT_NEAR(w.bed.output_v(0, 0), v, kLsb / 2) << v;
  }
}

TEST(ComediBoard, ClampsEachOutputBeforeConversion) {
  WiredBoard w;
  ComediBoard board(w.node);
  board.add_output(channel(-1, 0), 5.0, "motor");
  const double too_much[] = {8.0};
  board.write(too_much);
  EXPECT_NEAR(board.output_v(0), 5.0, kLsb / 2);  // what the converter puts out: 5 V to its nearest step
  EXPECT_NEAR(w.bed.output_v(0, 0), 5.0, kLsb / 2);
  const double not_a_number[] = {std::nan("")};
  board.write(not_a_number);
  EXPECT_NEAR(w.bed.output_v(0, 0), 0.0, kLsb / 2);
}

TEST(ComediBoard, OutputsAreZeroWhenAddedAndWhenTheBoardCloses) {
  WiredBoard w;
  {
    ComediBoard board(w.node);
    board.add_output(channel(-1, 0), 10.0, "motor");
    EXPECT_NEAR(w.bed.output_v(0, 0), 0.0, kLsb / 2);
    const double out[] = {3.0};
    board.write(out);
    EXPECT_NEAR(w.bed.output_v(0, 0), 3.0, kLsb / 2);
  }
  EXPECT_NEAR(w.bed.output_v(0, 0), 0.0, kLsb / 2);
}

TEST(ComediBoard, AnInputAtTheEndOfItsRangeIsReported) {
  WiredBoard w;
  ComediBoard board(w.node);
  board.add_input(channel(-1, 0), "angle");
  board.add_input(channel(-1, 1), "force");
  w.input1_v = 12.0;  // a broken wire pulled to the rail
  double in[2] = {};
  board.read(in);
  EXPECT_FALSE(board.input_at_end(0));
  EXPECT_TRUE(board.input_at_end(1));
}

TEST(ComediBoard, ATicksReadsAreOneInstructionListAndItsWritesAnother) {
  WiredBoard w;
  ComediBoard board(w.node);
  board.add_output(channel(-1, 0), 10.0, "motor");
  board.add_input(channel(-1, 0), "angle");
  board.add_input(channel(-1, 1), "force");
  const auto before = w.bed.instruction_lists(0);
  const double out[] = {1.0};
  double in[2] = {};
  for (int k = 0; k < 5; ++k) {
    board.read(in);
    board.write(out);
  }
  EXPECT_EQ(w.bed.instruction_lists(0) - before, 10u);  // 5 ticks × (one list of reads + one of writes)
}

TEST(ComediBoard, SaysWhatIsMissingOrBusy) {
  EXPECT_NE(error_of([] { ComediBoard("/dev/comedi7"); }).find("/dev/comedi7: no such device"),
            std::string::npos);
  WiredBoard w;
  ComediBoard board(w.node);
  EXPECT_NE(error_of([&] {
              board.add_input(channel(0, 9), "angle");
            }).find("angle: channel 9 does not exist (subdevice 0 has 4)"),
            std::string::npos);
  EXPECT_NE(
      error_of([&] { board.add_input(channel(1, 0), "angle"); }).find("subdevice 1 is not an analog input"),
      std::string::npos);
  EXPECT_NE(
      error_of([&] {
        board.add_output(channel(-1, 0, 3), 10, "motor");
      }).find("motor: subdevice 1, channel 0: range 3 does not exist (the channel's ranges: 0: [-10, 10] V)"),
      std::string::npos);
  comedi_sim::ComediTestbed other;
  comedi_sim::SimulatedBoardConfig locked;
  locked.locked_elsewhere = true;
  const std::string node = other.add(locked, [](std::span<const double>, double, std::span<double>) {});
  ComediBoard busy(node);
  EXPECT_NE(error_of([&] { busy.add_input(channel(-1, 0), "angle"); }).find("locked by another process"),
            std::string::npos);
}

TEST(Calibration, TwoKnownAnglesGiveThePotentiometersGainAndOffset) {
  comedi_sim::ComediTestbed bed;
  double angle = 0;  // where the person holds the arm [rad]; the pot: V = (θ − 0.1 rad) / 0.25 rad/V
  const std::string node =
      bed.add({.noise_v = 2e-3}, [&](auto, double, std::span<double> in) { in[0] = (angle - 0.1) / 0.25; });
  ComediBoard board(node);
  board.add_input(channel(-1, 0), "pot");
  const auto mean_v = [&] {
    double sum = 0, v[1] = {};
    for (int i = 0; i < 500; ++i) {
      board.read(v);
      sum += v[0];
    }
    return sum / 500;
  };
  // The plant reads the angle on umockdev's worker thread.
  const auto hold_at = [&](double a) { bed.with(0, [&] { angle = a; }); };
  hold_at(0.2);
  const double va = mean_v();
  hold_at(1.4);
  const double vb = mean_v();
  const auto c = daq::two_point_calibration(0.2, va, 1.4, vb, 10 * board.input_step_v(0));
  EXPECT_NEAR(c.rad_per_volt, 0.25, 1e-4);
  EXPECT_NEAR(c.angle_offset_rad, 0.1, 1e-4);
  std::string error;
  try {
    daq::two_point_calibration(0.2, va, 1.4, va + 1e-5, 10 * board.input_step_v(0));
  } catch (const ConfigError& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("did the arm move?"), std::string::npos) << error;
}

int main(int argc, char** argv) {
  forcelink::testing::rerun_under_umockdev(argv);
  // The analog arm's kinds, as forcelink-master and forcelink-slave provide them (their tests build both).
  forcelink::master::provide_analog_arm_kind();
  forcelink::slave::provide_analog_arm_kind();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

TEST(ComediBoard, ThePrecomputedZeroPutsEveryOutputAtZeroAndEveryLineLowWithOneIoctl) {
  // What a fatal signal's handler sends (daq::send_last_resort_zeros), here called directly: the list armed
  // when the channels were added, sent on the open descriptor as it is, whatever was written since.
  WiredBoard w;
  const std::uint64_t lists_before = [&] {
    ComediBoard board(w.node);
    board.add_output(channel(-1, 0), 10.0, "motor");
    board.add_output(channel(-1, 1), 10.0, "brake");
    daq::DigitalLine enable;
    enable.channel = 2;
    board.add_line(enable, "enable");
    const double out[] = {6.5, -3.0};
    board.write(out);
    board.set_line(0, true);
    EXPECT_NEAR(w.bed.output_v(0, 0), 6.5, kLsb);
    EXPECT_TRUE(w.bed.line_high(0, 2));
    const std::uint64_t before = w.bed.instruction_lists(0);
    EXPECT_EQ(daq::send_last_resort_zeros(), 1);
    EXPECT_EQ(w.bed.instruction_lists(0), before + 1);  // one list, one ioctl
    EXPECT_NEAR(w.bed.output_v(0, 0), 0.0, kLsb);
    EXPECT_NEAR(w.bed.output_v(0, 1), 0.0, kLsb);
    EXPECT_FALSE(w.bed.line_high(0, 2));
    return before;
  }();
  EXPECT_GT(lists_before, 0u);
  EXPECT_EQ(daq::send_last_resort_zeros(), 0);  // the closed board is disarmed: its descriptor may be reused
}
