#pragma once
// A ±10 V data-acquisition board through comedilib, Linux's DAQ layer: the analog inputs and outputs one
// device or environment uses, read and written in volts through the board's calibration (comedilib's soft
// calibration when the board has a calibration file, its ranges' linear conversion otherwise). A tick's reads
// go to the kernel in one comedi_do_insnlist call and its writes in another, so that a loop can read, compute
// and write within the tick from the state it just read (the kernel executes a list's instructions in
// order, microseconds apart: a list of writes and then reads would write what the previous reading asked
// for). Outputs are clamped to their limit before conversion, and are 0 V when added and when the board is
// closed; an input that reads the end of its range is reported (a broken wire or a potentiometer past its
// end reads there). Once it has an output or a line, a fatal signal puts them at 0 V and low before the
// process dies (last_resort_zero.hpp).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/config/schema.hpp"

namespace forcelink::daq {

enum class Reference { kGround, kCommon, kDifferential };
inline constexpr config::Name<Reference> kReferenceNames[] = {{"ground", Reference::kGround},
                                                              {"common", Reference::kCommon},
                                                              {"differential", Reference::kDifferential}};

/// One analog channel of the board.
struct AnalogChannel {
  int subdevice = -1;  ///< −1: the board's first analog input (or output) subdevice
  int channel = 0;
  int range = 0;  ///< index among the channel's ranges; −1: the best (docs/DEVICES.md, "Ranges")
  Reference reference = Reference::kGround;

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.integer("subdevice", subdevice, -1, 255, "comedi subdevice (-1: the first of its kind)");
    v.integer("channel", channel, 0, 1023, "channel on the subdevice");
    v.integer("range", range, -1, 255,
              "range index on the channel (-1: an output's smallest bipolar volt range covering "
              "output_limit_v, an input's widest volt range)");
    choose(v, "reference", reference, kReferenceNames, "analog reference");
  }
};

/// One digital line: an amplifier's enable input, as labs wire them.
struct DigitalLine {
  int subdevice = -1;  ///< −1: the board's first digital I/O (or output) subdevice
  int channel = -1;    ///< −1: not wired
  /// Toggled at every write (each tick) while enabled instead of held high: a heartbeat that an external
  /// watchdog (a retriggerable monostable) turns into the amplifier's enable, so that a process that hangs
  /// or is killed disables it (docs/DEVICES.md, "The heartbeat").
  bool heartbeat = false;

  template <class V>
  void visit(V& v) {
    v.integer("subdevice", subdevice, -1, 255, "comedi subdevice (-1: the first digital one)");
    v.integer("channel", channel, -1, 1023, "line on the subdevice (-1: not wired)");
    v.flag("heartbeat", heartbeat,
           "toggle the line every tick while enabled (for a hardware watchdog) instead of holding it high");
  }
  [[nodiscard]] bool wired() const { return channel >= 0; }
};

class ComediBoard {
 public:
  /// Opens `path` (/dev/comediN); throws DeviceError naming it when it is missing, not a comedi device, not
  /// permitted, or has no driver attached (the hint names comedi_config). Its calibration is read from
  /// `calibration_file`, or where comedilib keeps the board's (/var/lib/comedi/calibrations/) when empty;
  /// a file for another driver or board is refused.
  explicit ComediBoard(const std::string& path, const std::string& calibration_file = "");
  ~ComediBoard();  ///< every output to 0 V and every line low, then closed
  ComediBoard(const ComediBoard&) = delete;
  ComediBoard& operator=(const ComediBoard&) = delete;

  /// Adds a channel, checked against the board: a subdevice, channel or range it lacks, a range that is not
  /// in volts or is external (an output's also unipolar, or short of its limit: range_choice.hpp), or a
  /// subdevice another process has locked, is a DeviceError naming `what`, the board, subdevice and channel,
  /// and the ranges it offers. Returns its index.
  std::size_t add_input(const AnalogChannel& c, const std::string& what);
  /// An output starts at 0 V; `limit_v` bounds every value written to it.
  std::size_t add_output(const AnalogChannel& c, double limit_v, const std::string& what);

  /// Adds a digital output line, configured as an output and low (the same checks as an analog channel).
  std::size_t add_line(const DigitalLine& line, const std::string& what);
  /// Sets line i high or low (a heartbeat line: enabled, then toggled by each write; or low); false when the
  /// kernel refuses. Lines go low when the board is closed.
  bool set_line(std::size_t i, bool high) noexcept;

  /// Reads every input and converts it (one instruction list). Throws DeviceError when the kernel refuses.
  void read(std::span<double> inputs_v);
  /// Writes every output (one instruction list): the value given, 0 V where none is or it is not finite,
  /// clamped to its limit, converted. Throws DeviceError when the kernel refuses.
  void write(std::span<const double> outputs_v);
  /// Input i read the end of its range in the last read.
  [[nodiscard]] bool input_at_end(std::size_t i) const { return inputs_.at(i).at_end; }
  /// [V] what output i holds since the last write: the raw value written (after the limit and the
  /// converter's own range) converted back, so not what was asked for but what the converter puts out.
  [[nodiscard]] double output_v(std::size_t i) const { return outputs_.at(i).volts; }
  /// Every output to 0 V at once (the safe state); never throws.
  void zero_outputs() noexcept;

  [[nodiscard]] const std::string& path() const { return path_; }
  /// What configuring did beyond what was asked (lines an 8255 made outputs with the enable line), each
  /// also logged as a warning.
  [[nodiscard]] const std::vector<std::string>& notes() const { return notes_; }
  /// [V] one step of input i's converter, near 0 V.
  [[nodiscard]] double input_step_v(std::size_t i) const;
  /// [V] the span of input i's range: its largest reading less its smallest.
  [[nodiscard]] double input_span_v(std::size_t i) const;

  /// What the board at `path` offers: driver, board, and each subdevice's kind, channels and ranges, one
  /// line each (forcelink-daq list). Throws DeviceError as the constructor does.
  static std::vector<std::string> describe(const std::string& path);
  /// describe() of every /dev/comedi0…15 present (or why one cannot be opened), or one line saying none is.
  static std::vector<std::string> describe_all();

 private:
  /// A calibration polynomial: y = Σ c_i·(x − origin)^i, raw → volts or volts → raw.
  struct Polynomial {
    std::vector<double> coefficients;
    double origin = 0;
    [[nodiscard]] double operator()(double x) const;
  };
  struct Channel {
    unsigned subdevice = 0, chanspec = 0;
    std::uint32_t maxdata = 0;
    double limit_v = 0, volts = 0;
    bool at_end = false;
    Polynomial to_volts, to_raw;  // to_raw: outputs only
  };
  Channel open_channel(const AnalogChannel& c, int type, double limit_v, const std::string& what);
  Polynomial converter(const Channel& ch, int range, bool to_physical, const std::string& where) const;
  /// The subdevice of `type` (or, for digital lines, DIO or DO) a channel names, checked and locked.
  unsigned checked_subdevice(int asked, int channel, bool digital, int type, const std::string& where);
  bool write_list(std::span<const double> outputs_v) noexcept;
  /// Which lines of a DIO subdevice are outputs (INSN_CONFIG_DIO_QUERY; a line that cannot say: not one).
  [[nodiscard]] std::vector<bool> outputs_among_lines(unsigned subdevice) const;
  void note_lines_made_outputs(const std::vector<bool>& before, const std::vector<bool>& after,
                               unsigned subdevice, unsigned channel, const std::string& where);
  /// The raw value output `ch` is written for `volts` (0 V where not finite), within its limit and steps.
  static std::uint32_t raw_of(const Channel& ch, double volts) noexcept;
  /// (Re)arms the last-resort zero (last_resort_zero.hpp) with every output at 0 V and every line low.
  void arm_last_resort_zero(const std::string& where);
  bool read_list(std::span<double> inputs_v) noexcept;

  std::string path_;
  void* dev_ = nullptr;           // comedi_t*
  void* calibration_ = nullptr;   // comedi_calibration_t*, when the board has a calibration file
  std::string calibration_path_;  // where comedilib looks for it
  std::vector<Channel> inputs_, outputs_;
  struct Line {
    unsigned subdevice = 0, channel = 0;
    bool heartbeat = false;
    bool enabled = false;  // set_line(high): a heartbeat line toggles at each write while enabled
    bool level = false;    // what the line was last set to
  };
  std::vector<Line> lines_;
  std::vector<unsigned> locked_;
  std::vector<std::string> notes_;
  int zero_slot_ = -1;  // the last-resort zero's slot, once an output or a line is added
};

}  // namespace forcelink::daq
