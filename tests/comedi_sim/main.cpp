// forcelink-comedi-sim: plugs a simulated ±10 V board into /dev/comedi0, with seed 001's arm behind it, and
// runs a command — forcelink-master with device.kind: analog_arm, or forcelink-slave with environment
// analog_arm — that drives it below comedilib, as it would a real board. The config the command runs says how
// the arm is wired (gains, the enable line, a torque sensor); --arm says which arm it is: the master arm
// (Table 1: m_m, B_m, no wall) pushed by a person, or the slave arm (m_e, B_e, its wall at 0.3 rad).
#include <cstdio>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "common/app/cli.hpp"
#include "common/app/parse_command_line.hpp"
#include "common/config/loader.hpp"
#include "common/error.hpp"
#include "master/devices/analog/analog_arm_device.hpp"
#include "master/devices/sim/arm_device.hpp"
#include "master/trial/master_config.hpp"
#include "slave/analog/analog_arm.hpp"
#include "slave/slave_config.hpp"
#include "tests/comedi_sim/arm_plant.hpp"
#include "tests/comedi_sim/simulated_board.hpp"
#include "tests/support/umockdev.hpp"

using namespace forcelink;

namespace {
/// The wiring and the tick of the config the command runs.
struct Wiring {
  daq::AnalogJointSettings joint;
  double rate_hz = 1000;
};

Wiring wiring_of(const std::string& arm, const std::string& path) {
  if (arm == "master") {
    const auto c = config::load_or_default<master::MasterConfig>(path);
    if (c.device.kind.name() != "analog_arm")
      throw ConfigError(path + ": device.kind is " + c.device.kind.name() +
                        "; the simulated board needs analog_arm");
    return {c.device.kind.params<master::AnalogArmSettings>(), c.rate_hz};
  }
  const auto c = config::load_or_default<slave::SlaveConfig>(path);
  if (c.environment.model.name() != "analog_arm")
    throw ConfigError(path + ": environment.model is " + c.environment.model.name() +
                      "; the simulated board needs analog_arm");
  return {c.environment.model.params<slave::AnalogArmParams>().joint, c.rate_hz};
}
/// The simulated board for the wiring: its clock, noise, the enable line (through a watchdog that holds it
/// three ticks, for a heartbeat line), and a cut angle input that reads as a multiplexed board's does.
comedi_sim::SimulatedBoardConfig board_for(const Wiring& w, bool board_clock, double noise_v,
                                           const std::string& broken_wire, double break_after_s) {
  comedi_sim::SimulatedBoardConfig board;
  board.cycle_s = board_clock ? 1.0 / w.rate_hz : 0.0;
  board.noise_v = noise_v;
  board.amplifier_enable = w.joint.amplifier_enable.wired() ? w.joint.amplifier_enable.channel : -1;
  if (w.joint.amplifier_enable.heartbeat) board.heartbeat_hold_s = 3.0 / w.rate_hz;
  if (break_after_s >= 0 && broken_wire != "end") {  // the multiplexer's behaviour is the board's
    board.open_input = w.joint.angle_input.channel;
    board.open_mode = broken_wire == "previous" ? comedi_sim::OpenInput::kPreviousChannel
                                                : comedi_sim::OpenInput::kFloating;
    board.open_after_s = break_after_s;
  }
  return board;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "forcelink-comedi-sim: a simulated +-10 V DAQ board at /dev/comedi0 (umockdev) with seed 001's 1-DOF "
      "arm\n"
      "behind it, for a command that drives it as a real one.\n"
      "  forcelink-comedi-sim --arm slave --config configs/slave-analog-arm.yaml -- forcelink-slave "
      "--config configs/slave-analog-arm.yaml"};
  std::string config_path, arm = "master";
  master::TorqueProfile push;
  double noise_v = 0.0, break_after_s = -1;
  std::string broken_wire = "end";
  bool board_clock = false;
  std::vector<std::string> command;
  app.add_option("-c,--config", config_path, "the config of the command: how the arm is wired")->required();
  app.add_option("--arm", arm, "master (pushed by a person) or slave (against its wall)")
      ->check(CLI::IsMember({"master", "slave"}));
  app.add_option("--push-nm", push.amplitude_nm, "the person's steady push on the master arm [N*m]")
      ->capture_default_str();
  app.add_option("--noise-v", noise_v, "standard deviation of the inputs' noise [V]");
  app.add_option(
      "--break-wire-after", break_after_s,
      "cut the potentiometer's wire after this much of the arm's time [s] (how it reads: --broken-wire)");
  app.add_option(
         "--broken-wire", broken_wire,
         "how the cut input reads: end (past +10 V: a pull-up), previous (the channel converted before "
         "it, as on a multiplexed board) or floating (that charge wandering)")
      ->check(CLI::IsMember({"end", "previous", "floating"}));
  app.add_flag(
      "--board-clock", board_clock,
      "each of the board's ticks is one period of the config's rate (for --lockstep; default: wall time)");
  app.add_option("command", command, "the command to run against it (after --)");
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;

  return run_main("forcelink-comedi-sim", [&] {
    if (command.empty()) throw ConfigError("no command to run (give it after --)");
    setup_logging("comedi-sim", "info");
    const Wiring w = wiring_of(arm, config_path);
    if (w.joint.board != "/dev/comedi0")
      throw ConfigError(config_path + ": board is " + w.joint.board +
                        "; the simulated board is /dev/comedi0");
    const RotaryArmParams params = arm == "master" ? master::master_arm_defaults() : RotaryArmParams{};
    comedi_sim::ArmPlant::Push person;
    if (arm == "master") person = [push](double t) { return push.at(t); };
    comedi_sim::ArmPlant plant(params, w.joint, person);
    const comedi_sim::SimulatedBoardConfig board =
        board_for(w, board_clock, noise_v, broken_wire, break_after_s);
    const bool pulled_up = broken_wire == "end";
    comedi_sim::ComediTestbed bed;
    bed.add(board, [&](auto held, double dt, auto in) {
      if (pulled_up && break_after_s >= 0 && plant.time() >= break_after_s) plant.wire_broken = true;
      plant(held, dt, in);
    });
    spdlog::info("comedi-sim: a simulated board at /dev/comedi0 with the {} arm behind it; running {}", arm,
                 command[0]);
    // What the board holds: mid-run on SIGUSR1, and what it was left with (a daemon that exits cleanly
    // leaves 0 V and the amplifier disabled).
    // At the end the heartbeat watchdog's hold has run out: nothing toggles the line any more.
    const auto holds = [&](const char* when, double after_s) {
      const int line = board.amplifier_enable;
      spdlog::info("comedi-sim: {} instruction lists; the arm at {:.4f} rad; output 0 {} {:.4f} V{}{}",
                   bed.instruction_lists(0), bed.with(0, [&] { return plant.arm().angle(); }), when,
                   bed.output_v(0, 0),
                   line >= 0
                       ? (bed.amplifier_enabled(0, after_s) ? ", amplifier enabled" : ", amplifier disabled")
                       : "",
                   line >= 0 ? fmt::format(", enable line {}, {} edges",
                                           bed.line_high(0, line) ? "high" : "low", bed.line_edges(0, line))
                             : "");
    };
    const int status = forcelink::testing::run_under_testbed(
        command, bed.root(), "forcelink-comedi-sim", [&] { holds("now at", 0); },
        [](pid_t pid) { spdlog::info("comedi-sim: the command runs as pid {}", pid); });
    holds("left at", 2 * board.heartbeat_hold_s);
    return status;
  });
}
