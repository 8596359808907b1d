#include "tests/comedi_sim/simulated_board.hpp"

#include <comedi.h>
#include <sys/ioctl.h>
#include <umockdev.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <random>

#include "tests/support/umockdev.hpp"

namespace forcelink::comedi_sim {

namespace {
constexpr int kInputs = 0, kOutputs = 1, kDigital = 2;  // the subdevices
constexpr double kExternalReferenceV = 10.0;            // wired to the board's reference input

double span_min(const BoardRange& r) {
  return r.external ? r.min_v * kExternalReferenceV : r.min_v;
}
double span_max(const BoardRange& r) {
  return r.external ? r.max_v * kExternalReferenceV : r.max_v;
}
/// The client's memory behind an ioctl's pointer, or — when it cannot be read (the client was killed while
/// its ioctl waited) — an Unreadable the handler answers with EFAULT rather than dereference nothing.
struct Unreadable {};
UMockdevIoctlData* readable(UMockdevIoctlData* d, std::size_t offset, std::size_t len) {
  UMockdevIoctlData* out = testing::resolve(d, offset, len);
  if (!out) throw Unreadable{};
  return out;
}

double to_volts(unsigned raw, const BoardRange& r, unsigned maxdata) {
  return span_min(r) + static_cast<double>(raw) / maxdata * (span_max(r) - span_min(r));
}
unsigned to_raw(double v, const BoardRange& r, unsigned maxdata) {
  const double x = std::round((v - span_min(r)) / (span_max(r) - span_min(r)) * maxdata);
  return static_cast<unsigned>(std::clamp(x, 0.0, double(maxdata)));
}
}  // namespace

/// One board: what its node's ioctl handler works on (on umockdev's worker thread, under `mutex`).
class SimulatedBoard : public testing::HandlerState {
 public:
  SimulatedBoard(SimulatedBoardConfig config, Plant plant)
      : outputs_(static_cast<std::size_t>(config.analog_outputs), 0.0),
        lines_(static_cast<std::size_t>(std::max(config.digital_lines, config.profile.digital_lines))),
        caldacs_(static_cast<std::size_t>(config.profile.caldacs), kCaldacMiddle),
        config_(config),
        plant_(std::move(plant)),
        inputs_(static_cast<std::size_t>(config.analog_inputs), 0.0),
        rng_(config.seed),
        written_(outputs_),
        off_(outputs_) {}

  static gboolean on_ioctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer data) {
    auto& me = testing::IoctlHandler<SimulatedBoard>::state_of(data);
    std::lock_guard lock(me.mutex);
    // A board whose test bed has let go reaches no plant: the plant may be gone.
    long r = -ENODEV;
    try {
      if (!me.detached)
        r = me.handle(umockdev_ioctl_client_get_request(client), umockdev_ioctl_client_get_arg(client));
    } catch (const Unreadable&) {
      r = -EFAULT;
    }
    umockdev_ioctl_client_complete(client, r < 0 ? -1 : r, r < 0 ? static_cast<int>(-r) : 0);
    return TRUE;
  }

  std::vector<double> outputs_;
  std::uint64_t lists_ = 0;
  struct Line {
    bool output = false, high = false;
    std::uint64_t edges = 0;
    double last_edge_s = 0;  // [s] on the board's time
    [[nodiscard]] bool driven_high() const { return output && high; }
  };
  std::vector<Line> lines_;
  std::vector<unsigned> caldacs_;  // the calibration subdevice's channels, as last written

  /// The amplifier passes the outputs only while its enable line is driven high, or, behind a heartbeat
  /// watchdog, for heartbeat_hold_s after each edge of it.
  [[nodiscard]] bool amplifier_enabled(double after_s = 0) const {
    if (config_.amplifier_enable < 0) return true;
    const Line& line = lines_.at(static_cast<std::size_t>(config_.amplifier_enable));
    if (config_.heartbeat_hold_s <= 0) return line.driven_high();
    return line.output && line.edges > 0 && now_s_ + after_s - line.last_edge_s <= config_.heartbeat_hold_s;
  }
  [[nodiscard]] double heartbeat_hold_s() const { return config_.heartbeat_hold_s; }
  void set_open_input(int channel, OpenInput mode) {
    config_.open_input = channel;
    config_.open_mode = mode;
    config_.open_after_s = now_s_;
  }

 private:
  /// The ioctl's result, or −errno.
  long handle(unsigned long request, UMockdevIoctlData* arg) {
    if (config_.failing_request != 0 && request == config_.failing_request &&
        failing_seen_++ >= config_.failing_after)
      return -EIO;
    if (!config_.profile.attached) return -ENODEV;  // as comedi_fops.c answers a node with no driver
    switch (request) {
      case COMEDI_DEVINFO:
        return device_info(arg);
      case COMEDI_SUBDINFO:
        return subdevice_info(arg);
      case COMEDI_CHANINFO:
        return 0;  // no per-channel lists: every channel has the subdevice's range
      case COMEDI_RANGEINFO:
        return range_info(arg);
      case COMEDI_LOCK:
        return config_.locked_elsewhere ? -EBUSY : 0;
      case COMEDI_UNLOCK:
        return 0;
      case COMEDI_INSN: {
        UMockdevIoctlData* d = readable(arg, 0, sizeof(comedi_insn));
        auto& insn = *reinterpret_cast<comedi_insn*>(d->data);
        if (acts(insn)) advance(samples(insn));
        return execute(insn, d, 0);
      }
      case COMEDI_INSNLIST:
        return instruction_list(arg);
      default:
        return -ENOTTY;
    }
  }

  long device_info(UMockdevIoctlData* arg) {
    auto* info = reinterpret_cast<comedi_devinfo*>(readable(arg, 0, sizeof(comedi_devinfo))->data);
    *info = {};
    info->version_code = 0x000761;
    info->n_subdevs = static_cast<int>(subdevices());
    std::snprintf(info->driver_name, sizeof info->driver_name, "%s", config_.profile.driver.c_str());
    std::snprintf(info->board_name, sizeof info->board_name, "%s", config_.profile.board.c_str());
    info->read_subdevice = info->write_subdevice = -1;
    return 0;
  }

  /// AI, AO, DIO, and up to the calibration subdevice (unused ones between), as its profile has them.
  [[nodiscard]] unsigned subdevices() const {
    const int calibration = config_.profile.calibration_subdevice;
    return calibration > kDigital ? static_cast<unsigned>(calibration) + 1 : 3u;
  }

  long subdevice_info(UMockdevIoctlData* arg) {
    auto* s =
        reinterpret_cast<comedi_subdinfo*>(readable(arg, 0, subdevices() * sizeof(comedi_subdinfo))->data);
    for (unsigned i = 3; i < subdevices(); ++i) {
      s[i] = {};
      s[i].type = COMEDI_SUBD_UNUSED;
    }
    if (const int c = config_.profile.calibration_subdevice; c > kDigital) {
      s[c].type = COMEDI_SUBD_CALIB;
      s[c].n_chan = static_cast<unsigned>(config_.profile.caldacs);
      s[c].subd_flags = SDF_WRITABLE | SDF_INTERNAL;
      s[c].maxdata = 255;
      s[c].range_type = (static_cast<unsigned>(c) << 24) | 1;
      s[c].len_chanlist = 1;
      s[c].insn_bits_support = COMEDI_UNSUPPORTED;
    }
    for (int i : {kInputs, kOutputs}) {
      s[i] = {};
      s[i].type = i == kInputs ? COMEDI_SUBD_AI : COMEDI_SUBD_AO;
      s[i].n_chan = static_cast<unsigned>(i == kInputs ? config_.analog_inputs : config_.analog_outputs);
      const Converter& c = converter(i);
      s[i].subd_flags =
          (i == kInputs ? SDF_READABLE | SDF_GROUND | SDF_COMMON | SDF_DIFF : SDF_WRITABLE | SDF_GROUND) |
          (c.soft_calibrated ? SDF_SOFT_CALIBRATED : 0);
      s[i].maxdata = c.maxdata;
      // The subdevice in the high byte, as the kernel's range types carry it, and the table's length.
      s[i].range_type = (static_cast<unsigned>(i) << 24) | static_cast<unsigned>(c.ranges.size());
      s[i].len_chanlist = s[i].n_chan;
      s[i].insn_bits_support = COMEDI_UNSUPPORTED;
    }
    s[kDigital] = {};
    s[kDigital].type = COMEDI_SUBD_DIO;
    s[kDigital].n_chan = static_cast<unsigned>(lines_.size());
    s[kDigital].subd_flags = SDF_READABLE | SDF_WRITABLE;
    s[kDigital].maxdata = 1;
    s[kDigital].range_type = (2u << 24) | 1;
    s[kDigital].len_chanlist = s[kDigital].n_chan;
    s[kDigital].insn_bits_support = COMEDI_SUPPORTED;
    return 0;
  }

  long range_info(UMockdevIoctlData* arg) {
    UMockdevIoctlData* d = readable(arg, 0, sizeof(comedi_rangeinfo));
    const auto* ri = reinterpret_cast<comedi_rangeinfo*>(d->data);
    const unsigned n = RANGE_LENGTH(ri->range_type);
    auto* k = reinterpret_cast<comedi_krange*>(
        readable(d, offsetof(comedi_rangeinfo, range_ptr), n * sizeof(comedi_krange))->data);
    const int subdevice = static_cast<int>(ri->range_type >> 24);
    if (subdevice != kInputs && subdevice != kOutputs) {  // digital lines, caldacs
      k[0] = {0, 1'000'000, UNIT_none};
      return 0;
    }
    const auto& ranges = converter(subdevice).ranges;
    for (unsigned i = 0; i < n && i < ranges.size(); ++i)  // µV, and the flags the kernel sets
      k[i] = {static_cast<int>(std::lround(ranges[i].min_v * 1e6)),
              static_cast<int>(std::lround(ranges[i].max_v * 1e6)),
              static_cast<unsigned>(ranges[i].external ? RF_EXTERNAL : UNIT_volt)};
    return 0;
  }

  [[nodiscard]] const Converter& converter(int subdevice) const {
    return subdevice == kInputs ? config_.profile.inputs : config_.profile.outputs;
  }

  long instruction_list(UMockdevIoctlData* arg) {
    UMockdevIoctlData* d = readable(arg, 0, sizeof(comedi_insnlist));
    const auto& list = *reinterpret_cast<comedi_insnlist*>(d->data);
    UMockdevIoctlData* all =
        readable(d, offsetof(comedi_insnlist, insns), list.n_insns * sizeof(comedi_insn));
    auto* insns = reinterpret_cast<comedi_insn*>(all->data);
    ++lists_;
    const auto end = insns + list.n_insns;
    if (std::any_of(insns, end, acts)) advance(std::any_of(insns, end, samples));
    // In order, as the kernel executes them: a read sees what the held outputs did up to this list, a write
    // acts from here on.
    for (unsigned i = 0; i < list.n_insns; ++i)
      if (execute(insns[i], all, i * sizeof(comedi_insn)) < 0) return -EINVAL;
    return list.n_insns;
  }

  /// An instruction that reads or changes the board (all but comedilib's INSN_GTOD probe).
  static bool acts(const comedi_insn& insn) { return insn.insn != INSN_GTOD; }
  /// An instruction that samples an analog input: on the board's own clock, a list with one is a tick.
  static bool samples(const comedi_insn& insn) { return insn.insn == INSN_READ && insn.subdev == kInputs; }

  /// Brings the plant to this list's time on the outputs held since the last one (0 V past a disabled
  /// amplifier), then lets a late converter take what was written to it.
  void advance(bool sampling) {
    double dt = 0;
    if (config_.cycle_s > 0) {
      dt = sampling && sampled_ ? config_.cycle_s : 0.0;  // the first list that reads, reads at rest
      sampled_ = sampled_ || sampling;
    } else {
      const auto now = std::chrono::steady_clock::now();
      if (sampled_) dt = std::min(std::chrono::duration<double>(now - last_).count(), 0.05);  // a stalled
      sampled_ = true;  // process does not fling the arm
      last_ = now;
    }
    now_s_ += dt;
    if (amplifier_enabled()) {
      plant_(outputs_, dt, inputs_);
    } else {
      std::fill(off_.begin(), off_.end(), 0.0);
      plant_(off_, dt, inputs_);
    }
    if (config_.writes_late && sampling) outputs_ = written_;
  }

  /// One instruction (its data resolved from `parent` at `offset`); its sample count, or −errno.
  long execute(comedi_insn& insn, UMockdevIoctlData* parent, std::size_t offset) {
    UMockdevIoctlData* d = readable(parent, offset + offsetof(comedi_insn, data), insn.n * sizeof(lsampl_t));
    auto* v = reinterpret_cast<lsampl_t*>(d->data);
    const unsigned chan = CR_CHAN(insn.chanspec);
    if (insn.insn == INSN_GTOD) {  // comedilib's probe for the instruction ioctls
      v[0] = v[1] = 0;
      return 2;
    }
    if (insn.subdev == kDigital) return digital(insn, v, chan);
    if (static_cast<int>(insn.subdev) == config_.profile.calibration_subdevice) return caldac(insn, v, chan);
    const bool analog = insn.subdev == kInputs || insn.subdev == kOutputs;
    const Converter& c = converter(static_cast<int>(insn.subdev));
    if (!analog || CR_RANGE(insn.chanspec) >= c.ranges.size()) return -EINVAL;  // as the kernel checks it
    const BoardRange& range = c.ranges[CR_RANGE(insn.chanspec)];
    if (insn.insn == INSN_WRITE && insn.subdev == kOutputs && chan < outputs_.size()) {
      if (std::any_of(v, v + insn.n, [&](lsampl_t x) { return x > c.maxdata; })) return -EINVAL;  // as the
      for (unsigned k = 0; k < insn.n; ++k)  // kernel checks each sample against maxdata
        (config_.writes_late ? written_ : outputs_)[chan] = to_volts(v[k], range, c.maxdata) + offset_v(c);
      return insn.n;
    }
    if (insn.insn == INSN_READ && insn.subdev == kInputs && chan < inputs_.size()) {
      for (unsigned k = 0; k < insn.n; ++k) {
        v[k] = to_raw(volts_in(chan, range) + offset_v(c), range, c.maxdata);
        held_charge_v_ = to_volts(v[k], range, c.maxdata);
      }
      return insn.n;
    }
    return -EINVAL;
  }

  /// [V] what input `chan` presents to the converter: its wire's volts (with noise), or, cut, the charge the
  /// sample-and-hold kept from the last conversion (wandering, if it floats), within the range.
  double volts_in(unsigned chan, const BoardRange& range) {
    const bool cut = config_.open_input == static_cast<int>(chan) &&
                     config_.open_mode != OpenInput::kConnected && now_s_ >= config_.open_after_s;
    if (!cut) return inputs_[chan] + config_.noise_v * noise_(rng_);
    if (config_.open_mode == OpenInput::kPreviousChannel) return held_charge_v_;
    return std::clamp(held_charge_v_ + config_.float_step_v * noise_(rng_), span_min(range), span_max(range));
  }

  /// [V] converter c's offset as its caldac trims it now.
  [[nodiscard]] double offset_v(const Converter& c) const {
    if (c.trim_caldac < 0 || static_cast<std::size_t>(c.trim_caldac) >= caldacs_.size()) return c.offset_v;
    const double steps =
        static_cast<double>(caldacs_[static_cast<std::size_t>(c.trim_caldac)]) - kCaldacMiddle;
    return c.offset_v - steps * c.trim_v_per_step;
  }

  /// The calibration subdevice: each caldac channel written (within its 8 bits, as the kernel checks) or
  /// read.
  long caldac(const comedi_insn& insn, lsampl_t* v, unsigned chan) {
    if (chan >= caldacs_.size() || insn.n < 1) return -EINVAL;
    if (insn.insn == INSN_WRITE) {
      if (std::any_of(v, v + insn.n, [](lsampl_t x) { return x > 255; })) return -EINVAL;
      caldacs_[chan] = v[insn.n - 1];
      return insn.n;
    }
    if (insn.insn == INSN_READ) {
      std::fill(v, v + insn.n, caldacs_[chan]);
      return insn.n;
    }
    return -EINVAL;
  }

  /// The lines a direction change of `chan` sets: the line, or on an 8255 its whole port (A: 0–7, B: 8–15,
  /// C: 16–19 and 20–23, as comedi_8255.c masks them).
  [[nodiscard]] std::pair<unsigned, unsigned> port_of(unsigned chan) const {
    if (!config_.profile.dio_8255) return {chan, chan + 1};
    if (chan < 8) return {0, 8};
    if (chan < 16) return {8, 16};
    if (chan < 20) return {16, 20};
    return {20, 24};
  }

  void set_level(Line& line, bool high) const {
    if (line.high != high) ++line.edges, line.last_edge_s = now_s_;
    line.high = high;
  }

  /// The digital subdevice: lines configured as inputs or outputs, written one at a time or as bits.
  long digital(const comedi_insn& insn, lsampl_t* v, unsigned chan) {
    if (insn.insn == INSN_CONFIG && chan < lines_.size() && insn.n >= 1) {
      if (v[0] == INSN_CONFIG_DIO_QUERY && insn.n >= 2) {
        v[1] = lines_[chan].output ? COMEDI_OUTPUT : COMEDI_INPUT;
        return insn.n;
      }
      if (v[0] != COMEDI_OUTPUT && v[0] != COMEDI_INPUT) return -EINVAL;
      const auto [first, end] = port_of(chan);
      for (unsigned i = first; i < end && i < lines_.size(); ++i) {
        lines_[i].output = v[0] == COMEDI_OUTPUT;
        if (config_.profile.dio_8255) set_level(lines_[i], false);  // a mode word clears the port's latch
      }
      return insn.n;
    }
    if (insn.insn == INSN_WRITE && chan < lines_.size() && insn.n >= 1) {
      set_level(lines_[chan], v[insn.n - 1] != 0);
      return insn.n;
    }
    if (insn.insn == INSN_BITS && insn.n == 2) {
      for (std::size_t i = 0; i < lines_.size() && i < 32; ++i)
        if (v[0] & (1u << i)) set_level(lines_[i], (v[1] >> i) & 1u);
      v[1] = 0;
      for (std::size_t i = 0; i < lines_.size() && i < 32; ++i) v[1] |= lines_[i].high ? 1u << i : 0u;
      return insn.n;
    }
    return -EINVAL;
  }

  SimulatedBoardConfig config_;
  Plant plant_;
  std::vector<double> inputs_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::vector<double> written_, off_;  // what a late converter takes at the next tick; 0 V on every output
  bool sampled_ = false;               // the board's clock has started
  double held_charge_v_ = 0;           // [V] the last conversion, as the sample-and-hold keeps it
  unsigned failing_seen_ = 0;          // the failing request's calls so far
  double now_s_ = 0;                   // [s] the board's time
  std::chrono::steady_clock::time_point last_{};
};

/// A board plugged in at its node /dev/comediN: umockdev routes the node's ioctls to its handler.
class BoardNode {
 public:
  BoardNode(SimulatedBoardConfig config, Plant plant)
      : handler(std::make_shared<SimulatedBoard>(config, std::move(plant))) {
    handler.connect("handle-ioctl", G_CALLBACK(&SimulatedBoard::on_ioctl));
  }

  void plug(UMockdevTestbed* tb, int minor) {
    const std::string name = "comedi" + std::to_string(minor);
    node = "/dev/" + name;
    g_free(umockdev_testbed_add_device(tb, "comedi", name.c_str(), nullptr, "dev",
                                       ("98:" + std::to_string(minor)).c_str(), nullptr, "DEVNAME",
                                       node.c_str(), nullptr));
    testing::attach_node(tb, node, handler.get(), "board");
  }
  [[nodiscard]] SimulatedBoard& board() const { return handler.state(); }

  testing::IoctlHandler<SimulatedBoard> handler;
  std::string node;
};

ComediTestbed::ComediTestbed() : testbed_(umockdev_testbed_new()) {}
ComediTestbed::~ComediTestbed() {
  boards_.clear();  // first: from here on no ioctl reaches a plant
  g_object_unref(testbed_);
}

std::string ComediTestbed::add(SimulatedBoardConfig config, Plant plant) {
  boards_.push_back(std::make_unique<BoardNode>(config, std::move(plant)));
  boards_.back()->plug(testbed_, static_cast<int>(boards_.size()) - 1);
  return boards_.back()->node;
}

std::mutex& ComediTestbed::mutex_of(std::size_t index) const {
  return boards_.at(index)->board().mutex;
}

double ComediTestbed::output_v(std::size_t index, int channel) const {
  return with(index, [&] { return boards_[index]->board().outputs_.at(static_cast<std::size_t>(channel)); });
}

bool ComediTestbed::line_high(std::size_t index, int channel) const {
  return with(index, [&] {
    return boards_[index]->board().lines_.at(static_cast<std::size_t>(channel)).driven_high();
  });
}

std::uint64_t ComediTestbed::line_edges(std::size_t index, int channel) const {
  return with(index,
              [&] { return boards_[index]->board().lines_.at(static_cast<std::size_t>(channel)).edges; });
}

bool ComediTestbed::amplifier_enabled(std::size_t index, double after_s) const {
  return with(index, [&] { return boards_[index]->board().amplifier_enabled(after_s); });
}

std::string ComediTestbed::root() const {
  return testing::root_of(testbed_);
}

void ComediTestbed::set_open_input(std::size_t index, int channel, OpenInput mode) {
  with(index, [&] { boards_[index]->board().set_open_input(channel, mode); });
}

unsigned ComediTestbed::caldac(std::size_t index, int channel) const {
  return with(index, [&] { return boards_[index]->board().caldacs_.at(static_cast<std::size_t>(channel)); });
}

bool ComediTestbed::line_is_output(std::size_t index, int channel) const {
  return with(index,
              [&] { return boards_[index]->board().lines_.at(static_cast<std::size_t>(channel)).output; });
}

std::uint64_t ComediTestbed::instruction_lists(std::size_t index) const {
  return with(index, [&] { return boards_[index]->board().lists_; });
}

}  // namespace forcelink::comedi_sim
