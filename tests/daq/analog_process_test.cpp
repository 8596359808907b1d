// Seed 001's prototype as processes, each daemon against its own simulated board (forcelink-comedi-sim):
// forcelink-master with the analog_arm device ↔ TCP ↔ forcelink-slave with the analog_arm environment, in
// real time and in lockstep; what the boards were left with when the daemons ended.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "analysis/recording.hpp"
#include "common/app/child_process.hpp"
#include "support/process_helpers.hpp"
#include "support/source_dir.hpp"
#include "tests/daq/shipped_slave_config.hpp"

using namespace forcelink;
using namespace std::chrono_literals;
using forcelink::testing::binary;
using forcelink::testing::source_file;
using forcelink::testing::temp_file;
using forcelink::testing::temp_text;

namespace {
/// The shipped slave config with the amplifier's enable wired to line 0.
std::string slave_config_with_enable_line() {
  return forcelink::testing::slave_config_with_enable("{subdevice: -1, channel: 0}", "analog_slave.yaml");
}

/// [V] what a forcelink-comedi-sim log says output 0 was left at.
double left_at_v(const std::string& log) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex("output 0 left at (-?[0-9.]+) V"))) return 99.0;
  return std::stod(m[1]);
}

struct Rows {
  double slave_low = 1e9, slave_high = -1e9, master_high = -1e9;
  int contact = 0, rows = 0;
};

Rows read_recording(const std::string& path) {
  std::ifstream in(path);
  Rows r;
  analysis::stream_recording(in, path, [&](const TrialRow& row) {
    r.master_high = std::max(r.master_high, row.master_position_m[0]);
    r.slave_low = std::min(r.slave_low, row.slave_position_m[0]);
    r.slave_high = std::max(r.slave_high, row.slave_position_m[0]);
    r.contact += row.contact;
    ++r.rows;
  });
  return r;
}

/// On loopback, with no fault injected, neither daemon's watchdog trips unless the host stalled one of them
/// for longer than the watchdog (a sanitizer build on a loaded 2-core machine can, for half a second). The
/// master then renders nothing, as it must, and the person's steady push runs the arm off its wall or to
/// the end of its potentiometer: that run says nothing about the prototype.
bool host_stalled(const std::string& master_log) {
  return std::regex_search(master_log, std::regex("watchdog trips [1-9]"));
}

/// Runs the two daemons once; false (having checked nothing) when the host stalled them and `may_retry`.
bool run_the_prototype_once(bool lockstep, bool may_retry) {
  const std::uint16_t port = free_port();
  const std::string address = "127.0.0.1:" + std::to_string(port), tag = std::to_string(port);
  const std::string slave_config = slave_config_with_enable_line();
  // The slave arm moves one period per board tick, in real time too: the light arm's coupling has 35 degrees
  // of phase margin, and on a loaded host the simulated board's ~0.4 ms ioctls make the loop late often
  // enough that an arm moving in wall time under a held torque goes unstable — as a real arm would under a
  // loop that misses its deadlines (docs/DEVICES.md: run a real slave with realtime_priority). The master
  // arm, 324 times heavier, moves in wall time.
  std::vector<std::string> slave_argv{
      binary("tests/forcelink-comedi-sim"), "--arm", "slave", "--config", slave_config, "--board-clock"};
  slave_argv.insert(slave_argv.end(),
                    {"--", binary("slave/forcelink-slave"), "--config", slave_config, "--listen", address});
  // In real time each simulated board (and its daemon) at the priority a real one's timing needs on a loaded
  // host; never in lockstep, which runs as fast as it can and would take the core from everything else.
  const auto device = [&](std::vector<std::string> argv) {
    return lockstep ? argv : forcelink::testing::at_device_priority(std::move(argv));
  };
  ChildProcess slave(device(slave_argv), temp_file("analog_slave_" + tag + ".log"));
  if (!wait_for_port(port, 10s)) {
    ADD_FAILURE() << slave.log();
    return true;
  }

  const std::string master_config = source_file("configs/master-analog-arm.yaml");
  const std::string recording = temp_file("analog_run_" + tag + ".csv");
  std::vector<std::string> master_argv{binary("tests/forcelink-comedi-sim"), "--arm", "master", "--config",
                                       master_config};
  if (lockstep) master_argv.emplace_back("--board-clock");
  master_argv.insert(master_argv.end(), {"--", binary("master/forcelink-master"), "--config", master_config,
                                         "--slave", address, "--duration", "1.5", "--record", recording});
  if (lockstep) master_argv.emplace_back("--lockstep");
  ChildProcess master(device(master_argv), temp_file("analog_master_" + tag + ".log"));
  const int status = master.wait(60s);
  if (may_retry && host_stalled(master.log())) {
    std::printf("the host stalled a daemon past its watchdog; again:\n%s\n", master.log().c_str());
    return false;
  }
  EXPECT_EQ(status, 0) << master.log();
  EXPECT_NE(master.log().find("trial: time limit"), std::string::npos) << master.log();
  EXPECT_NEAR(left_at_v(master.log()), 0.0, 1e-3) << master.log();

  const Rows r = read_recording(recording);
  std::printf("%s: %d rows, master up to %.3f rad, slave within [%.3f, %.3f] rad, %d rows in contact\n",
              lockstep ? "lockstep" : "real time", r.rows, r.master_high, r.slave_low, r.slave_high,
              r.contact);
  EXPECT_GT(r.rows, 500);  // 1500 ticks; a loaded host (sanitizers) misses some of the simulated board's
  EXPECT_GT(r.master_high, 0.35);  // the person pushed the master arm past the slave's wall
  EXPECT_GT(r.contact, 50);        // the slave arm pressed on its wall, and the observer saw it
  EXPECT_GT(r.slave_low, -0.1);    // and it stayed where the coupling put it: the wall at 0.3 rad, entered
  EXPECT_LT(r.slave_high, 0.4);    // by a few hundredths

  slave.signal(SIGTERM);  // forwarded to forcelink-slave
  EXPECT_EQ(slave.wait(20s), 0) << slave.log();
  EXPECT_NE(slave.log().find("shutting down: SIGTERM"), std::string::npos) << slave.log();
  EXPECT_NEAR(left_at_v(slave.log()), 0.0, 1e-3) << slave.log();
  EXPECT_NE(slave.log().find("amplifier disabled"), std::string::npos) << slave.log();
  return true;
}

/// Three attempts at most: the last one is checked whatever happened.
void run_the_prototype(bool lockstep) {
  for (int attempt = 1; !run_the_prototype_once(lockstep, attempt < 3); ++attempt) {
  }
}
}  // namespace

TEST(AnalogPrototype, MasterAndSlaveArmsOnTwoBoardsInRealTime) {
  run_the_prototype(false);
}

TEST(AnalogPrototype, MasterAndSlaveArmsOnTwoBoardsInLockstep) {
  run_the_prototype(true);
}

TEST(AnalogPrototype, ASlaveWithoutItsBoardSaysWhichAndExits) {
  ChildProcess slave(
      {binary("slave/forcelink-slave"), "--config", source_file("configs/slave-analog-arm.yaml"), "--listen",
       "127.0.0.1:" + std::to_string(free_port())},
      temp_file("analog_no_board.log"));
  EXPECT_EQ(slave.wait(20s), 3);  // a board that cannot be used (ProcessExit::kDevice): the unit does not restart it
  EXPECT_NE(slave.log().find("/dev/comedi0: no such device"), std::string::npos) << slave.log();
}

TEST(AnalogPrototype, TheSimulationRefusesAConfigWithoutAnAnalogArm) {
  ChildProcess sim({binary("tests/forcelink-comedi-sim"), "--arm", "slave", "--config",
                    source_file("configs/slave-arm1dof.yaml"), "--", "/bin/true"},
                   temp_file("analog_not.log"));
  EXPECT_EQ(sim.wait(20s), 2);
  EXPECT_NE(sim.log().find("environment.model is arm1dof; the simulated board needs analog_arm"),
            std::string::npos)
      << sim.log();
}

TEST(AnalogPrototype, ForcelinkDaqListsTheBoardAndRefusesACalibrationWithoutMotion) {
  const std::string config = source_file("configs/slave-analog-arm.yaml");
  ChildProcess list({binary("tests/forcelink-comedi-sim"), "--arm", "slave", "--config", config, "--",
                     binary("daq/forcelink-daq"), "list"},
                    temp_file("daq_list.log"));
  EXPECT_EQ(list.wait(20s), 0) << list.log();
  EXPECT_NE(list.log().find("/dev/comedi0: driver forcelink_sim, board sim16"), std::string::npos)
      << list.log();
  EXPECT_NE(list.log().find("subdevice 1: analog output, 2 channels, 65536 steps, ranges 0: [-10, 10] V"),
            std::string::npos)
      << list.log();
  ChildProcess devices({binary("tests/forcelink-comedi-sim"), "--arm", "slave", "--config", config, "--",
                        binary("master/forcelink-master"), "--list-devices"},
                       temp_file("daq_list_devices.log"));
  EXPECT_EQ(devices.wait(20s), 0) << devices.log();
  EXPECT_NE(devices.log().find("DAQ boards (device.kind: analog_arm"), std::string::npos) << devices.log();
  EXPECT_NE(devices.log().find("  /dev/comedi0: driver forcelink_sim, board sim16"), std::string::npos)
      << devices.log();
  ChildProcess read({binary("tests/forcelink-comedi-sim"), "--arm", "slave", "--config", config, "--",
                     binary("daq/forcelink-daq"), "read", "--channel", "0", "--seconds", "0.3"},
                    temp_file("daq_read.log"));
  EXPECT_EQ(read.wait(20s), 0) << read.log();
  // The slave arm at rest at 0 rad: its pot reads the converter's code nearest 0 V, once every 0.1 s.
  const std::string readings = read.log();
  EXPECT_NE(readings.find("/dev/comedi0 channel 0: volts (mean  min  max), every 0.1 s"), std::string::npos)
      << readings;
  std::size_t lines = 0;
  for (std::size_t at = 0; (at = readings.find("  0.00015    0.00015    0.00015", at)) != std::string::npos;
       ++at)
    ++lines;
  EXPECT_EQ(lines, 3u) << readings;
  // The arm is left alone: both readings are the same, and the tool says so instead of dividing by zero.
  const std::string answers = temp_text("daq_enter.txt", "\n\n");
  ChildProcess calibrate({"/bin/sh", "-c",
                          binary("tests/forcelink-comedi-sim") + " --arm slave --config " + config + " -- " +
                              binary("daq/forcelink-daq") + " calibrate --angles 0 1 < " + answers},
                         temp_file("daq_calibrate.log"));
  EXPECT_EQ(calibrate.wait(20s), 2) << calibrate.log();
  EXPECT_NE(calibrate.log().find("did the arm move?"), std::string::npos) << calibrate.log();
}

TEST(AnalogPrototype, ABrokenWireOnTheMasterArmEndsTheTrialWithAnErrorAtZeroVolts) {
  const std::uint16_t port = free_port();
  const std::string address = "127.0.0.1:" + std::to_string(port);
  const std::string slave_config = source_file("configs/slave-analog-arm.yaml");
  ChildProcess slave({binary("tests/forcelink-comedi-sim"), "--arm", "slave", "--config", slave_config, "--",
                      binary("slave/forcelink-slave"), "--config", slave_config, "--listen", address},
                     temp_file("analog_wire_slave.log"));
  ASSERT_TRUE(wait_for_port(port, 10s)) << slave.log();
  const std::string master_config = source_file("configs/master-analog-arm.yaml");
  ChildProcess master({binary("tests/forcelink-comedi-sim"), "--arm", "master", "--config", master_config,
                       "--break-wire-after", "0.5", "--", binary("master/forcelink-master"), "--config",
                       master_config, "--slave", address, "--duration", "5"},
                      temp_file("analog_wire_master.log"));
  EXPECT_EQ(master.wait(60s), 1) << master.log();
  EXPECT_NE(
      master.log().find("forcelink-master: error: device fault: /dev/comedi0, device.angle_input reads the "
                        "end of its range"),
      std::string::npos)
      << master.log();
  EXPECT_NEAR(left_at_v(master.log()), 0.0, 1e-3) << master.log();
  slave.signal(SIGTERM);
  EXPECT_EQ(slave.wait(20s), 0) << slave.log();
}
