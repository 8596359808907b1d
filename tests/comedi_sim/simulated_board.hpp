#pragma once
// Simulated DAQ boards at /dev/comediN, below comedilib (umockdev): each answers the ioctls comedilib makes —
// device, subdevice, channel and range information, locks, single instructions and instruction lists — as
// a board with an analog input subdevice (0), an analog output one (1) and digital I/O lines (2), one of
// which may be wired to the amplifier's enable: while it is low, or not yet configured as an output, the
// plant sees 0 V on every output. A profile may add caldacs (a calibration subdevice that trims the
// converters' offsets), make the lines an 8255's (a port's direction set whole), or leave the node without
// a driver (ENODEV). Its converters and ranges are its profile's (board_profiles.hpp: 16 bits on
// ±10 V by default, or a real board's); it refuses what the kernel refuses (a channel, range or sample beyond
// the subdevice's), and an external range is a fraction of a 10 V reference. Physical time, as a real board
// keeps it: before each instruction list (or single instruction) that reads or writes, the board brings its
// plant up to the list's time on the outputs *held* since the last one (a wire, or an arm behind an amplifier
// and a potentiometer: volts held in, the volts its inputs see out); then it executes the list's instructions
// in order, as the kernel does, microseconds apart, so a read sees the state the previously held output
// produced and a write acts only from this list on. The board's time is the wall clock, or its own
// (`cycle_s`: each list that reads is one cycle after the last, for lockstep and repeatable tests). The
// inputs are quantised, with optional noise. The program under test runs under umockdev's preload library.
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "tests/comedi_sim/board_profiles.hpp"

using UMockdevTestbed = struct _UMockdevTestbed;

namespace forcelink::comedi_sim {

/// How an analog input whose wire is cut reads on a multiplexed board (one converter behind a multiplexer:
/// its sample-and-hold keeps the charge of the last conversion, and an open input adds nothing to it).
enum class OpenInput {
  kConnected,        ///< not cut
  kPreviousChannel,  ///< reads what the converter last converted (the channel before it in the scan)
  kFloating,         ///< that charge wanders: the last conversion plus a random step (float_step_v) a read
};

struct SimulatedBoardConfig {
  int analog_inputs = 4;
  int analog_outputs = 2;
  double noise_v = 0.0;  ///< standard deviation of the inputs' noise [V]
  std::uint32_t seed = 1;
  int digital_lines = 8;
  int amplifier_enable = -1;  ///< the digital line that enables the amplifier (−1: always enabled)
  /// [s] > 0: the enable goes through a retriggerable monostable (a heartbeat watchdog): the amplifier is
  /// enabled for this long after each edge of the line, on the board's time; 0: while the line is high.
  double heartbeat_hold_s = 0.0;
  bool locked_elsewhere = false;  ///< every subdevice locked by another process
  double cycle_s = 0.0;  ///< [s] > 0: the board's own clock, one cycle per list that reads; 0: the wall clock
  /// The converter takes a written value only at the next list that reads (one tick late): a loop that
  /// writes a torque a tick after the angle it came from, as forcelink's loop did before it read first.
  bool writes_late = false;
  BoardProfile profile = sim16();                     ///< the driver, board, converters and ranges it reports
  int open_input = -1;                                ///< the analog input whose wire is cut (−1: none) …
  OpenInput open_mode = OpenInput::kPreviousChannel;  ///< … how it then reads …
  double open_after_s = 0.0;                          ///< … from this much of the board's time on [s]
  double float_step_v = 1.0;  ///< [V] a floating input's random step a read (standard deviation)
  /// An ioctl request the board refuses with EIO (0: none) once it has answered it `failing_after` times: a
  /// kernel or driver that fails mid-configure.
  unsigned long failing_request = 0;
  unsigned failing_after = 0;
};

/// Brings the plant dt [s] on, with the volts its outputs held over that interval; the volts its inputs see
/// at its end out.
using Plant = std::function<void(std::span<const double> held_v, double dt_s, std::span<double> inputs_v)>;

class BoardNode;

class ComediTestbed {
 public:
  ComediTestbed();
  ~ComediTestbed();
  ComediTestbed(const ComediTestbed&) = delete;
  ComediTestbed& operator=(const ComediTestbed&) = delete;

  /// Plugs a board in; returns its node, /dev/comediN.
  std::string add(SimulatedBoardConfig config, Plant plant);
  /// [V] what output `channel` of board `index` was last set to (what its DAC holds).
  [[nodiscard]] double output_v(std::size_t index, int channel) const;
  /// Digital line `channel` of board `index` is a driven output and high.
  [[nodiscard]] bool line_high(std::size_t index, int channel) const;
  /// How many times digital line `channel` of board `index` changed level.
  [[nodiscard]] std::uint64_t line_edges(std::size_t index, int channel) const;
  /// The amplifier behind board `index` passes its outputs `after_s` [s] of the board's time from now, if its
  /// enable line changes no more (a heartbeat watchdog's hold runs out).
  [[nodiscard]] bool amplifier_enabled(std::size_t index, double after_s = 0) const;
  [[nodiscard]] std::uint64_t instruction_lists(std::size_t index) const;
  /// What caldac `channel` of board `index` was last set to (kCaldacMiddle until a calibration sets it).
  [[nodiscard]] unsigned caldac(std::size_t index, int channel) const;
  /// Digital line `channel` of board `index` is configured as an output (driven, high or low).
  [[nodiscard]] bool line_is_output(std::size_t index, int channel) const;
  /// Cuts (or reconnects) analog input `channel` of board `index` from now on.
  void set_open_input(std::size_t index, int channel, OpenInput mode);
  /// Runs f() with board `index`'s ioctl handler held off: for what the test shares with its plant (which
  /// runs on umockdev's worker thread, whichever thread's ioctl it answers).
  template <class F>
  auto with(std::size_t index, F&& f) const {
    std::lock_guard lock(mutex_of(index));
    return f();
  }
  /// The test bed's directory (UMOCKDEV_DIR for a program run under it).
  [[nodiscard]] std::string root() const;

 private:
  [[nodiscard]] std::mutex& mutex_of(std::size_t index) const;

  UMockdevTestbed* testbed_ = nullptr;
  std::vector<std::unique_ptr<BoardNode>> boards_;
};

}  // namespace forcelink::comedi_sim
