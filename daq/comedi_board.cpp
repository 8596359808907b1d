#include "daq/comedi_board.hpp"

#include <comedilib.h>
#include <sys/ioctl.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "common/error.hpp"
#include "daq/last_resort_zero.hpp"
#include "daq/range_choice.hpp"

namespace forcelink::daq {

namespace {
constexpr std::size_t kMaxChannels = 16;  // one tick's instructions fit a fixed array: no allocation

comedi_t* as_dev(void* p) {
  return static_cast<comedi_t*>(p);
}

/// A channel's range table as the kernel reports it, RF_EXTERNAL included (comedilib's comedi_range keeps
/// only the unit). An ioctl the kernel refuses is a DeviceError naming `where` and the request (not an empty
/// table, which would read as "range N does not exist").
std::vector<ConverterRange> ranges_of(comedi_t* dev, unsigned subdevice, unsigned channel,
                                      const std::string& where) {
  const int fd = comedi_fileno(dev);
  const auto refused = [&](const char* request) {
    return DeviceError(where + ": the kernel refused " + request + " (" + std::strerror(errno) +
                       "): the board's range table cannot be read");
  };
  const int n = comedi_get_n_subdevices(dev);
  if (n < 0 || subdevice >= static_cast<unsigned>(n)) throw refused("COMEDI_DEVINFO");
  std::vector<comedi_subdinfo> subdevices(static_cast<std::size_t>(n));
  if (ioctl(fd, COMEDI_SUBDINFO, subdevices.data()) < 0) throw refused("COMEDI_SUBDINFO");
  unsigned type = subdevices[subdevice].range_type;
  if (subdevices[subdevice].subd_flags & SDF_RANGETYPE) {  // a range table per channel
    std::vector<unsigned> types(subdevices[subdevice].n_chan);
    comedi_chaninfo chaninfo{};
    chaninfo.subdev = subdevice;
    chaninfo.rangelist = types.data();
    if (channel >= types.size()) throw DeviceError(where + ": no such channel");
    if (ioctl(fd, COMEDI_CHANINFO, &chaninfo) < 0) throw refused("COMEDI_CHANINFO");
    type = types[channel];
  }
  std::vector<comedi_krange> k(RANGE_LENGTH(type));
  comedi_rangeinfo info{type, k.data()};
  if (ioctl(fd, COMEDI_RANGEINFO, &info) < 0) throw refused("COMEDI_RANGEINFO");
  std::vector<ConverterRange> ranges;
  for (const comedi_krange& r : k) {
    const unsigned unit = RF_UNIT(r.flags);
    ranges.push_back({r.min * 1e-6, r.max * 1e-6,
                      unit == UNIT_volt ? RangeUnit::kVolt
                      : unit == UNIT_mA ? RangeUnit::kMilliampere
                                        : RangeUnit::kNone,
                      (r.flags & RF_EXTERNAL) != 0});
  }
  return ranges;
}

int aref_of(Reference r) {
  switch (r) {
    case Reference::kCommon:
      return AREF_COMMON;
    case Reference::kDifferential:
      return AREF_DIFF;
    default:
      return AREF_GROUND;
  }
}

}  // namespace

double ComediBoard::Polynomial::operator()(double x) const {
  double y = 0, power = 1;
  for (double k : coefficients) {
    y += k * power;
    power *= x - origin;
  }
  return y;
}

ComediBoard::ComediBoard(const std::string& path, const std::string& calibration_file) : path_(path) {
  comedi_t* dev = comedi_open(path.c_str());
  if (!dev) {
    const int e = errno;
    std::string why = std::strerror(e);
    if (e == ENOENT) why = "no such device (is the board's comedi driver loaded and configured?)";
    if (e == EACCES) why = "permission denied (add the user to the iocard group, or a udev rule)";
    if (e == ENOTTY || e == EINVAL) why = "not a comedi device";
    if (e == ENODEV)
      why =
          "no driver is attached to it: a PCI or USB board attaches when its driver's module loads "
          "(modprobe the driver; dmesg says why it did not), other boards with (as root) comedi_config " +
          path + " <driver> [options] (man comedi_config)";
    throw DeviceError(path + ": " + why);
  }
  dev_ = dev;
  calibration_path_ = calibration_file;
  if (calibration_path_.empty()) {
    if (char* cal = comedi_get_default_calibration_path(dev)) {
      calibration_path_ = cal;
      std::free(cal);
    }
  }
  std::error_code ignored;
  if (!calibration_file.empty() && !std::filesystem::exists(calibration_file, ignored)) {
    comedi_close(dev);
    throw DeviceError(path + ": calibration_file " + calibration_file +
                      " does not exist (make it with comedi_calibrate or comedi_soft_calibrate, whose "
                      "--save-file names where it goes, or leave calibration_file empty for comedilib's own "
                      "place)");
  }
  if (!calibration_path_.empty() && std::filesystem::exists(calibration_path_, ignored)) {
    auto* cal = comedi_parse_calibration_file(calibration_path_.c_str());
    calibration_ = cal;
    const std::string board = std::string(comedi_get_driver_name(dev)) + " " + comedi_get_board_name(dev);
    if (!cal || board != std::string(cal->driver_name) + " " + cal->board_name) {
      const std::string found = cal ? std::string("is for ") + cal->driver_name + " " + cal->board_name
                                    : std::string("cannot be parsed");
      if (cal) comedi_cleanup_calibration(cal);  // the constructor does not finish: no destructor runs
      comedi_close(dev);
      throw DeviceError(path + ": its calibration file " + calibration_path_ + " " + found + ", not " +
                        board +
                        ": calibrate this board again (comedi_calibrate, or comedi_soft_calibrate for a "
                        "soft-calibrated one, with -f " +
                        path + ")");
    }
  }
}

ComediBoard::~ComediBoard() {
  zero_outputs();
  for (std::size_t i = 0; i < lines_.size(); ++i) set_line(i, false);
  disarm_last_resort_zero(zero_slot_);  // before the descriptor closes (and its number is reused)
  for (unsigned s : locked_) comedi_unlock(as_dev(dev_), s);
  if (calibration_) comedi_cleanup_calibration(static_cast<comedi_calibration_t*>(calibration_));
  comedi_close(as_dev(dev_));
}

unsigned ComediBoard::checked_subdevice(int asked, int channel, bool digital, int type,
                                        const std::string& where) {
  comedi_t* dev = as_dev(dev_);
  const char* kind = digital ? "digital output" : type == COMEDI_SUBD_AI ? "analog input" : "analog output";
  const auto fits = [&](int s) {
    const int t = comedi_get_subdevice_type(dev, s);
    return digital ? t == COMEDI_SUBD_DIO || t == COMEDI_SUBD_DO : t == type;
  };
  int subdevice = asked;
  if (subdevice < 0) {
    subdevice = comedi_find_subdevice_by_type(dev, type, 0);
    if (digital && subdevice < 0) subdevice = comedi_find_subdevice_by_type(dev, COMEDI_SUBD_DO, 0);
  }
  if (subdevice < 0) throw DeviceError(where + ": the board has no " + kind + " subdevice");
  if (subdevice >= comedi_get_n_subdevices(dev) || !fits(subdevice))
    throw DeviceError(where + ": subdevice " + std::to_string(subdevice) + " is not " +
                      (digital ? "a " : "an ") + kind);
  const int channels = comedi_get_n_channels(dev, subdevice);
  if (channel >= channels)
    throw DeviceError(where + ": channel " + std::to_string(channel) + " does not exist (subdevice " +
                      std::to_string(subdevice) + " has " + std::to_string(channels) + ")");
  if (std::find(locked_.begin(), locked_.end(), unsigned(subdevice)) == locked_.end()) {
    if (comedi_lock(dev, subdevice) != 0)
      throw DeviceError(where + ": subdevice " + std::to_string(subdevice) +
                        " is locked by another process (another forcelink daemon on this board?)");
    locked_.push_back(subdevice);
  }
  return static_cast<unsigned>(subdevice);
}

ComediBoard::Channel ComediBoard::open_channel(const AnalogChannel& c, int type, double limit_v,
                                               const std::string& what) {
  comedi_t* dev = as_dev(dev_);
  const std::string where = path_ + ", " + what;
  // A tick's read list holds the inputs, its write list the outputs and the lines: each within the array.
  if (inputs_.size() + outputs_.size() + lines_.size() >= kMaxChannels)
    throw DeviceError(where + ": more than " + std::to_string(kMaxChannels) + " channels on one board");
  const unsigned subdevice = checked_subdevice(c.subdevice, c.channel, false, type, where);
  const auto channel = static_cast<unsigned>(c.channel);
  const std::string at = path_ + " (" + comedi_get_driver_name(dev) + " " + comedi_get_board_name(dev) +
                         "), " + what + ": subdevice " + std::to_string(subdevice) + ", channel " +
                         std::to_string(channel);
  const bool output = type == COMEDI_SUBD_AO;
  const int range = choose_range(ranges_of(dev, subdevice, channel, at), c.range, {output, limit_v}, at);
  Channel ch;
  ch.subdevice = subdevice;
  ch.chanspec = CR_PACK(channel, range, aref_of(c.reference));
  ch.maxdata = comedi_get_maxdata(dev, subdevice, channel);
  ch.to_volts = converter(ch, range, true, at);
  if (output) ch.to_raw = converter(ch, range, false, at);
  return ch;
}

// The conversion: a soft-calibrated subdevice's from its calibration file (which it must have: without one
// its raw values are not volts to better than the converter's untrimmed error), any other's from the
// kernel's range after its calibration file's caldac settings, where it has one, are applied.
ComediBoard::Polynomial ComediBoard::converter(const Channel& ch, int range, bool to_physical,
                                               const std::string& where) const {
  comedi_t* dev = as_dev(dev_);
  const unsigned channel = CR_CHAN(ch.chanspec);
  const auto* cal = static_cast<const comedi_calibration_t*>(calibration_);
  const std::string again = "(as root) comedi_soft_calibrate -f " + path_ + ", then start again";
  comedi_polynomial_t poly{};
  const auto direction = to_physical ? COMEDI_TO_PHYSICAL : COMEDI_FROM_PHYSICAL;
  if (comedi_get_subdevice_flags(dev, ch.subdevice) & SDF_SOFT_CALIBRATED) {
    if (!cal)
      throw DeviceError(where + ": the subdevice is soft-calibrated and has no calibration file (" +
                        calibration_path_ + "): make it once with " + again);
    if (comedi_get_softcal_converter(ch.subdevice, channel, range, direction, cal, &poly) != 0)
      throw DeviceError(where + ": the calibration file " + calibration_path_ + " has nothing for range " +
                        std::to_string(range) + ": make it again with " + again);
  } else {
    if (cal && to_physical &&
        comedi_apply_parsed_calibration(dev, ch.subdevice, channel, range, CR_AREF(ch.chanspec), cal) < 0)
      throw DeviceError(where + ": the calibration file " + calibration_path_ + " has no setting for range " +
                        std::to_string(range) + ": calibrate again with (as root) comedi_calibrate -f " +
                        path_);
    if (comedi_get_hardcal_converter(dev, ch.subdevice, channel, range, direction, &poly) != 0)
      throw DeviceError(where + ": comedilib has no converter for channel " + std::to_string(channel));
  }
  return {std::vector<double>(poly.coefficients, poly.coefficients + poly.order + 1), poly.expansion_origin};
}

std::size_t ComediBoard::add_input(const AnalogChannel& c, const std::string& what) {
  inputs_.push_back(open_channel(c, COMEDI_SUBD_AI, 0.0, what));
  return inputs_.size() - 1;
}

std::size_t ComediBoard::add_output(const AnalogChannel& c, double limit_v, const std::string& what) {
  Channel ch = open_channel(c, COMEDI_SUBD_AO, std::abs(limit_v), what);
  ch.limit_v = std::abs(limit_v);
  outputs_.push_back(ch);
  zero_outputs();
  arm_last_resort_zero(path_ + ", " + what);
  return outputs_.size() - 1;
}

std::size_t ComediBoard::add_line(const DigitalLine& line, const std::string& what) {
  const std::string where = path_ + ", " + what;
  const unsigned subdevice = checked_subdevice(line.subdevice, line.channel, true, COMEDI_SUBD_DIO, where);
  const auto channel = static_cast<unsigned>(line.channel);
  if (comedi_get_subdevice_type(as_dev(dev_), subdevice) == COMEDI_SUBD_DIO) {
    const std::vector<bool> before = outputs_among_lines(subdevice);
    if (comedi_dio_config(as_dev(dev_), subdevice, channel, COMEDI_OUTPUT) < 0)
      throw DeviceError(where + ": line " + std::to_string(channel) +
                        " cannot be made an output: " + comedi_strerror(comedi_errno()));
    note_lines_made_outputs(before, outputs_among_lines(subdevice), subdevice, channel, where);
  }
  if (outputs_.size() + lines_.size() >= kMaxChannels)
    throw DeviceError(where + ": more than " + std::to_string(kMaxChannels) + " outputs on one board");
  lines_.push_back({subdevice, channel, line.heartbeat});
  if (!set_line(lines_.size() - 1, false))
    throw DeviceError(where + ": line " + std::to_string(channel) + " cannot be written");
  arm_last_resort_zero(where);
  return lines_.size() - 1;
}

std::vector<bool> ComediBoard::outputs_among_lines(unsigned subdevice) const {
  comedi_t* dev = as_dev(dev_);
  std::vector<bool> outputs(static_cast<std::size_t>(std::max(0, comedi_get_n_channels(dev, subdevice))));
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    unsigned direction = COMEDI_INPUT;
    outputs[i] = comedi_dio_get_config(dev, subdevice, static_cast<unsigned>(i), &direction) == 0 &&
                 direction == COMEDI_OUTPUT;
  }
  return outputs;
}

// Some DIO chips set directions a port at a time (an 8255: ports A and B whole, C in halves): configuring the
// enable line made others outputs too, driven low. Nothing else of forcelink's uses them (the subdevice is
// locked), but whatever is wired to them as inputs now meets a driven line: said once, at configure.
void ComediBoard::note_lines_made_outputs(const std::vector<bool>& before, const std::vector<bool>& after,
                                          unsigned subdevice, unsigned channel, const std::string& where) {
  std::string lines;
  for (std::size_t i = 0; i < before.size() && i < after.size(); ++i)
    if (i != channel && after[i] && !before[i])
      lines.append(lines.empty() ? "" : ", ").append(std::to_string(i));
  if (lines.empty()) return;
  notes_.push_back(where + ": making line " + std::to_string(channel) + " an output made lines " + lines +
                   " of subdevice " + std::to_string(subdevice) +
                   " outputs too (its DIO sets a port's direction as a whole, as an 8255 does), driven low: "
                   "nothing wired to them may drive them (move inputs to another port)");
  spdlog::warn("{}", notes_.back());
}

bool ComediBoard::set_line(std::size_t i, bool high) noexcept {
  const WriteInFlight writing;
  if (dying()) return false;  // the last-resort zero has the line low
  Line& line = lines_.at(i);
  line.enabled = line.level = high;
  return comedi_dio_write(as_dev(dev_), line.subdevice, line.channel, high ? 1 : 0) >= 0;
}

double ComediBoard::input_step_v(std::size_t i) const {
  const Channel& ch = inputs_.at(i);
  const double mid = static_cast<double>(ch.maxdata) / 2;
  return std::abs(ch.to_volts(mid + 1) - ch.to_volts(mid));
}

double ComediBoard::input_span_v(std::size_t i) const {
  const Channel& ch = inputs_.at(i);
  return std::abs(ch.to_volts(ch.maxdata) - ch.to_volts(0));
}

std::vector<std::string> ComediBoard::describe(const std::string& path) {
  ComediBoard board(path);
  comedi_t* dev = as_dev(board.dev_);
  std::vector<std::string> lines{path + ": driver " + comedi_get_driver_name(dev) + ", board " +
                                 comedi_get_board_name(dev)};
  const auto kind = [](int type) -> std::string {
    switch (type) {
      case COMEDI_SUBD_AI:
        return "analog input";
      case COMEDI_SUBD_AO:
        return "analog output";
      case COMEDI_SUBD_DI:
        return "digital input";
      case COMEDI_SUBD_DO:
        return "digital output";
      case COMEDI_SUBD_DIO:
        return "digital I/O";
      case COMEDI_SUBD_COUNTER:
        return "counter";
      case COMEDI_SUBD_UNUSED:
        return "unused";
      default:
        return "type " + std::to_string(type);
    }
  };
  for (int s = 0; s < comedi_get_n_subdevices(dev); ++s) {
    const int type = comedi_get_subdevice_type(dev, s);
    std::string line = "  subdevice " + std::to_string(s) + ": " + kind(type);
    if (type != COMEDI_SUBD_UNUSED) {
      line += ", " + std::to_string(comedi_get_n_channels(dev, s)) + " channels";
      if (type == COMEDI_SUBD_AI || type == COMEDI_SUBD_AO) {
        line += ", " + std::to_string(comedi_get_maxdata(dev, s, 0) + 1) + " steps, ranges";
        const auto ranges =
            ranges_of(dev, static_cast<unsigned>(s), 0, path + ", subdevice " + std::to_string(s));
        for (std::size_t r = 0; r < ranges.size(); ++r)
          line.append(" ").append(std::to_string(r)).append(": ").append(range_text(ranges[r]));
      }
    }
    lines.push_back(line);
  }
  return lines;
}

std::vector<std::string> ComediBoard::describe_all() {
  std::vector<std::string> lines;
  for (int i = 0; i < 16; ++i) {
    const std::string path = "/dev/comedi" + std::to_string(i);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) continue;
    try {
      const auto board = describe(path);
      lines.insert(lines.end(), board.begin(), board.end());
    } catch (const DeviceError& e) {
      lines.emplace_back(e.what());
    }
  }
  if (lines.empty())
    lines.emplace_back("no /dev/comedi* board (is the board's comedi driver loaded and configured?)");
  return lines;
}

void ComediBoard::read(std::span<double> inputs_v) {
  if (!read_list(inputs_v))
    throw DeviceError(path_ + ": the board refused a tick's reads: " + comedi_strerror(comedi_errno()));
}

void ComediBoard::write(std::span<const double> outputs_v) {
  if (!write_list(outputs_v))
    throw DeviceError(path_ + ": the board refused a tick's writes: " + comedi_strerror(comedi_errno()));
}

void ComediBoard::zero_outputs() noexcept {
  if (!outputs_.empty()) write_list({});  // best effort: there is nothing safer left to do on failure
}

void ComediBoard::arm_last_resort_zero(const std::string& where) {
  std::array<ZeroWrite, kMaxZeroWrites> writes{};
  std::size_t n = 0;
  for (const Channel& ch : outputs_) writes[n++] = {ch.subdevice, ch.chanspec, raw_of(ch, 0.0)};
  for (const Line& line : lines_) writes[n++] = {line.subdevice, CR_PACK(line.channel, 0, 0), 0};
  zero_slot_ = daq::arm_last_resort_zero(comedi_fileno(as_dev(dev_)), {writes.data(), n}, zero_slot_);
  if (zero_slot_ < 0)
    throw DeviceError(where + ": more than " + std::to_string(kMaxArmedBoards) +
                      " boards open in one process: this one would have no zero on a crash");
}

std::uint32_t ComediBoard::raw_of(const Channel& ch, double volts) noexcept {
  const double asked = std::isfinite(volts) ? volts : 0.0;
  const double raw = std::round(ch.to_raw(std::clamp(asked, -ch.limit_v, ch.limit_v)));
  return static_cast<std::uint32_t>(std::clamp(raw, 0.0, static_cast<double>(ch.maxdata)));
}

// One instruction list of every output: the value given (0 V where none is), clamped to its limit, converted,
// clamped to the converter's steps; and each enabled heartbeat line's next level. False when the kernel
// refuses it.
bool ComediBoard::write_list(std::span<const double> outputs_v) noexcept {
  const WriteInFlight writing;
  if (dying()) return false;  // the last-resort zero has the outputs at 0 V: nothing may follow it
  std::array<comedi_insn, kMaxChannels> insns{};
  std::array<lsampl_t, kMaxChannels> data{};
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    const Channel& ch = outputs_[i];
    data[i] = raw_of(ch, i < outputs_v.size() ? outputs_v[i] : 0.0);
    insns[i] = {INSN_WRITE, 1, &data[i], ch.subdevice, ch.chanspec, {0, 0, 0}};
  }
  std::size_t n = outputs_.size();
  for (Line& line : lines_)
    if (line.heartbeat && line.enabled) {
      line.level = !line.level;
      data[n] = line.level ? 1 : 0;
      insns[n] = {INSN_WRITE, 1, &data[n], line.subdevice, CR_PACK(line.channel, 0, 0), {0, 0, 0}};
      ++n;
    }
  comedi_insnlist list{static_cast<unsigned>(n), insns.data()};
  if (comedi_do_insnlist(as_dev(dev_), &list) != static_cast<int>(n)) return false;
  for (std::size_t i = 0; i < outputs_.size(); ++i) outputs_[i].volts = outputs_[i].to_volts(data[i]);
  return true;
}

// One instruction list of every input, converted. False when the kernel refuses it.
bool ComediBoard::read_list(std::span<double> inputs_v) noexcept {
  std::array<comedi_insn, kMaxChannels> insns{};
  std::array<lsampl_t, kMaxChannels> data{};
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    insns[i] = {INSN_READ, 1, &data[i], inputs_[i].subdevice, inputs_[i].chanspec, {0, 0, 0}};
  comedi_insnlist list{static_cast<unsigned>(inputs_.size()), insns.data()};
  if (comedi_do_insnlist(as_dev(dev_), &list) != static_cast<int>(inputs_.size())) return false;
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    Channel& ch = inputs_[i];
    ch.at_end = data[i] == 0 || data[i] >= ch.maxdata;
    ch.volts = ch.to_volts(data[i]);
    if (i < inputs_v.size()) inputs_v[i] = ch.volts;
  }
  return true;
}

}  // namespace forcelink::daq
