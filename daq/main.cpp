// forcelink-daq: the DAQ board from the command line, for wiring and calibrating an analog arm before the
// daemons drive it (docs/DEVICES.md): list the boards, watch an input's voltage, calibrate a potentiometer
// from two known angles. It only reads: it never writes an output.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "common/app/cli.hpp"
#include "common/app/parse_command_line.hpp"
#include "common/error.hpp"
#include "daq/calibration.hpp"
#include "daq/comedi_board.hpp"

using namespace forcelink;

namespace {
struct Input {
  std::string board = "/dev/comedi0";
  daq::AnalogChannel channel;
  std::string reference = "ground";

  void add_to(CLI::App& app) {
    app.add_option("-b,--board", board, "the comedi device node")->capture_default_str();
    app.add_option("--subdevice", channel.subdevice, "subdevice (-1: the first analog input)")
        ->capture_default_str();
    app.add_option("--channel", channel.channel, "channel")->capture_default_str();
    app.add_option("--range", channel.range, "range index")->capture_default_str();
    app.add_option("--reference", reference, "ground, common or differential")
        ->check(CLI::IsMember({"ground", "common", "differential"}))
        ->capture_default_str();
  }
  std::unique_ptr<daq::ComediBoard> open() {
    for (const auto& n : daq::kReferenceNames)
      if (n.first == reference) channel.reference = n.second;
    auto b = std::make_unique<daq::ComediBoard>(board);
    b->add_input(channel, "--channel");
    return b;
  }
};

struct Reading {
  double mean = 0, low = 1e9, high = -1e9;
  bool at_end = false;
};

/// `n` readings a millisecond apart.
Reading read(daq::ComediBoard& board, int n) {
  Reading r;
  for (int i = 0; i < n; ++i) {
    double v[1] = {};
    board.read(v);
    r.mean += v[0] / n;
    r.low = std::min(r.low, v[0]);
    r.high = std::max(r.high, v[0]);
    r.at_end = r.at_end || board.input_at_end(0);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "forcelink-daq: list the comedi boards, watch an analog input, calibrate a potentiometer (it never "
      "writes an output)"};
  app.require_subcommand(1);
  auto* list_cmd =
      app.add_subcommand("list", "the boards at /dev/comedi*, their subdevices, channels and ranges");
  Input watch_input, cal_input;
  double seconds = 10;
  auto* read_cmd = app.add_subcommand("read", "an input's voltage ten times a second (mean, min, max)");
  watch_input.add_to(*read_cmd);
  read_cmd->add_option("--seconds", seconds, "for how long")->capture_default_str();
  auto* cal_cmd = app.add_subcommand(
      "calibrate",
      "a potentiometer from two known angles: hold the arm at each and press Enter; prints rad_per_volt and "
      "angle_offset_rad for the config");
  cal_input.add_to(*cal_cmd);
  std::vector<double> angles;
  cal_cmd->add_option("--angles", angles, "the two known angles [rad]")->expected(2)->required();
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;

  return run_main("forcelink-daq", [&] {
    if (*list_cmd) {
      for (const auto& line : daq::ComediBoard::describe_all()) std::printf("%s\n", line.c_str());
      return 0;
    }
    if (*read_cmd) {
      auto board = watch_input.open();
      std::printf("%s channel %d: volts (mean  min  max), every 0.1 s\n", watch_input.board.c_str(),
                  watch_input.channel.channel);
      for (int k = 0; k < static_cast<int>(seconds * 10); ++k) {
        const Reading r = read(*board, 100);
        std::printf("%9.5f  %9.5f  %9.5f%s\n", r.mean, r.low, r.high, r.at_end ? "  END OF RANGE" : "");
        std::fflush(stdout);
      }
      return 0;
    }
    auto board = cal_input.open();
    double volts[2] = {};
    for (int i = 0; i < 2; ++i) {
      std::fprintf(stderr, "Hold the arm at %g rad and press Enter: ", angles[i]);
      std::string line;
      if (!std::getline(std::cin, line)) throw ConfigError("no answer on the standard input");
      const Reading r = read(*board, 500);
      if (r.at_end)
        throw DeviceError(cal_input.board + ": the input reads the end of its range at " +
                          std::to_string(angles[i]) + " rad (a broken wire, or the pot past its end)");
      volts[i] = r.mean;
      std::fprintf(stderr, "%.5f V (from %.5f to %.5f over 0.5 s)\n", r.mean, r.low, r.high);
    }
    const auto c =
        daq::two_point_calibration(angles[0], volts[0], angles[1], volts[1], 10 * board->input_step_v(0));
    std::printf("rad_per_volt: %.6g      # %g rad at %.5f V, %g rad at %.5f V\nangle_offset_rad: %.6g\n",
                c.rad_per_volt, angles[0], volts[0], angles[1], volts[1], c.angle_offset_rad);
    return 0;
  });
}
