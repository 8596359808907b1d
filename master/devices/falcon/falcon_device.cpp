#include "master/devices/falcon/falcon_device.hpp"

#include <spdlog/spdlog.h>

#include "common/error.hpp"
#include "common/model/environment_kind.hpp"
#include "common/rt/clock.hpp"
#include "master/devices/falcon/falcon_firmware.hpp"
#include "master/devices/reach_task.hpp"

namespace forcelink::master::falcon {


namespace {

class ConfiguredFalcon final : public ConfiguredDevice {
 public:
  ConfiguredFalcon(const FalconSettings& settings, const DeviceLimits& limits)
      : settings_(settings), limits_(limits), hardware_(FalconHardware::configure(settings)) {}

  Rig activate(const DeviceContext& context) override {
    // A Cartesian handle: on the 3-DOF arm it can only drive the tip, never joints.
    if (environment_kind_of(context.welcome).offers(context.welcome.parameters).arm_joints)
      require_arm_frame(context.welcome, /*cartesian=*/true, "device.kind falcon");
    auto falcon = std::make_shared<FalconDevice>(settings_, limits_, std::move(hardware_));
    if (context.realtime && settings_.pipelined) falcon->start_pipeline(context.realtime_priority);
    if (settings_.finish_button < 0)
      return {falcon, nullptr};  // a person holds it: --duration or a signal ends it
    return {falcon, falcon};
  }

 private:
  FalconSettings settings_;
  DeviceLimits limits_;
  FalconHardware hardware_;
};

}  // namespace

FalconHardware FalconHardware::configure(const FalconSettings& settings) {
  FalconHardware h;
  if (!settings.firmware_file.empty())
    h.firmware = read_firmware_file(settings.firmware_file);  // checked before the device is touched
  h.link = std::make_unique<FtdiLink>(settings.device_index, settings.serial);
  return h;
}

ConfiguredDevicePtr FalconDevice::configure(const FalconSettings& settings, const DeviceSetup& setup) {
  try {
    return std::make_unique<ConfiguredFalcon>(settings, setup.limits);
  } catch (const FirmwareError& e) {  // only the file's, here: a file the config names is a config error
    throw ConfigError(std::string("device.") + e.what());
  }
}

FalconDevice::FalconDevice(const FalconSettings& settings, const DeviceLimits& limits)
    : FalconDevice(settings, limits, FalconHardware::configure(settings)) {}

FalconDevice::FalconDevice(const FalconSettings& settings, const DeviceLimits& limits,
                           FalconHardware configured)
    : settings_(settings),
      limits_(limits),
      kinematics_(settings.geometry),
      link_(std::move(configured.link)),
      absolute_(kinematics_.centre()) {
  enter_firmware_mode(*link_);
  if (firmware_answers(*link_)) {
    spdlog::info("{}: firmware running", link_->description());
  } else {
    // None named: read_firmware_file says that firmware_file must be set.
    const auto image =
        configured.firmware.empty() ? read_firmware_file(settings.firmware_file) : std::move(configured.firmware);
    spdlog::info("{}: loading firmware {} ({} bytes)", link_->description(), settings.firmware_file,
                 image.size());
    FirmwareLoading how;
    how.attempts = settings.firmware_attempts;
    load_firmware(*link_, image, how);
  }
  stream_.clear();
  // The first exchange (zero torque, homing mode); an answer may come late, so as long as lost_after_ms.
  const std::uint64_t give_up = monotonic_ns() + ns_of_ms(settings.lost_after_ms);
  std::optional<Status> first;
  while (!(first = exchange(command_for(Vec3::Zero(), false))))
    if (monotonic_ns() > give_up)
      throw DeviceError(link_->description() + ": the firmware stopped answering");
  status_ = *first;
  last_answer_ns_ = monotonic_ns();
  update_handle(0.0);
  if (!status_.all_homed())
    spdlog::info(
        "{}: not homed (LED red): pull the handle all the way out, push it all the way in, then hold it "
        "still",
        link_->description());
}

FalconDevice::~FalconDevice() {
  stop_pipeline();
  if (link_ && !link_->lost()) {
    try {
      exchange(Command{{}, 0, true});  // zero torque, LEDs off; still homing, so that it stays homed
    } catch (const std::exception& e) {
      spdlog::warn("falcon: the last zero command failed: {}", e.what());
    }
  }
  if (counts_.exchanges.load() > 0) spdlog::info("falcon: {}", report());
}

void FalconDevice::deactivate() {
  stop_pipeline();
  if (!link_ || link_->lost()) return;
  try {
    exchange(Command{{}, leds(), true});  // zero torque; still homing, so that it stays homed
  } catch (const std::exception& e) {
    spdlog::warn("falcon: the zero after the trial failed: {}", e.what());
  }
}

std::string FalconDevice::report() const {
  const FalconCounters c = counters();
  std::string s = fmt::format(
      "{} exchanges at {:.0f} Hz, p50 {:.0f} us, p99 {:.0f} us, max {:.0f} us; {} corrupt packets ({} bytes "
      "skipped), {} irregular ({} nibbles, {} byte 13, {} byte 14 not 'A', last {:#04x}); {} homing losses; "
      "{} torque saturations",
      c.exchanges, c.exchange_rate_hz, latency_.quantile(0.5) * 1e-3, latency_.quantile(0.99) * 1e-3,
      latency_.max() * 1e-3, c.corrupt_packets, c.skipped_bytes, c.irregular_packets, c.irregular_nibbles,
      c.irregular_info, c.byte14_not_a, c.last_byte14, c.homing_losses, saturations_);
  if (status_age_.count() > 0)
    s += fmt::format("; status age p50 {:.0f} us, p99 {:.0f} us, max {:.0f} us, {} ticks older than {} ms",
                     status_age_.quantile(0.5) * 1e-3, status_age_.quantile(0.99) * 1e-3,
                     status_age_.max() * 1e-3, c.stale_ticks, settings_.max_status_age_ms);
  if (io_priority_ > 0)
    s += io_priority_applied_.load() ? fmt::format("; exchange thread at SCHED_FIFO {}", io_priority_)
                                     : fmt::format("; exchange thread at normal priority (SCHED_FIFO {} refused)",
                                                   io_priority_);
  return s;
}

FalconCounters FalconDevice::counters() const {
  constexpr auto r = std::memory_order_relaxed;
  FalconCounters c;
  c.exchanges = counts_.exchanges.load(r);
  c.statuses = counts_.statuses.load(r);
  const std::uint64_t first = counts_.first_ns.load(r), last = counts_.last_ns.load(r);
  if (c.exchanges > 1 && last > first)
    c.exchange_rate_hz = static_cast<double>(c.exchanges - 1) / (static_cast<double>(last - first) * 1e-9);
  c.corrupt_packets = counts_.corrupt.load(r);
  c.skipped_bytes = counts_.skipped.load(r);
  c.irregular_packets = counts_.irregular.load(r);
  c.irregular_nibbles = counts_.nibbles.load(r);
  c.irregular_info = counts_.info.load(r);
  c.byte14_not_a = counts_.byte14.load(r);
  c.last_byte14 = counts_.last_byte14.load(r);
  c.homing_losses = homing_losses_;
  c.stale_ticks = stale_ticks_;
  return c;
}

std::uint8_t FalconDevice::leds() const {
  if (!status_.all_homed()) return kLedRed;
  return handle_.ready ? kLedGreen : kLedBlue;
}

std::optional<Status> FalconDevice::exchange(const Command& c) {
  const std::uint64_t start = monotonic_ns();
  link_->write(encode(c), settings_.reply_timeout_ms + 10);
  std::optional<Status> answer;
  std::uint8_t buf[64];
  const std::uint64_t deadline = start + ns_of_ms(settings_.reply_timeout_ms);
  while (!answer && monotonic_ns() < deadline) {
    const std::size_t n = link_->read(buf, settings_.reply_timeout_ms);
    stream_.feed(std::span<const std::uint8_t>(buf, n), [&](const Status& s) {
      count(s);
      // Outside the format in the encoders or byte 13: counted and reported, but not used (a masked nibble
      // is a position jump the controller would render a spring toward, a masked byte 13 a false homed or
      // button bit). The tick goes unanswered, so no torque. Byte 14, which nothing defines, is tolerated.
      if (s.irregular & (kIrregularNibble | kIrregularInfo)) return;
      answer = s;  // several queued: the newest wins
    });
  }
  counts_.corrupt.store(stream_.corrupt(), std::memory_order_relaxed);
  counts_.skipped.store(stream_.skipped_bytes(), std::memory_order_relaxed);
  if (answer) {
    const std::uint64_t now = monotonic_ns();
    latency_.add(now - start);
    if (counts_.exchanges.fetch_add(1, std::memory_order_relaxed) == 0)
      counts_.first_ns.store(now, std::memory_order_relaxed);
    counts_.last_ns.store(now, std::memory_order_relaxed);
  }
  return answer;
}

// Nothing read is dropped silently: what the format does not define is counted (and the packet used).
void FalconDevice::count(const Status& s) {
  constexpr auto r = std::memory_order_relaxed;
  counts_.statuses.fetch_add(1, r);
  if (s.irregular == 0) return;
  counts_.irregular.fetch_add(1, r);
  if (s.irregular & kIrregularNibble) counts_.nibbles.fetch_add(1, r);
  if (s.irregular & kIrregularInfo) counts_.info.fetch_add(1, r);
  if (s.irregular & kIrregularByte14) {
    counts_.byte14.fetch_add(1, r);
    counts_.last_byte14.store(s.byte14, r);
  }
}

void FalconDevice::update_handle(double dt) {
  const bool homed = status_.all_homed();
  if (was_homed_ && !homed) {
    // The firmware dropped it (a leg slipped, or the homing bit was once missing): home again, and hold
    // still again before engaging.
    ++homing_losses_;
    settled_ = false;
    still_for_s_ = -1;
    spdlog::warn("falcon: the firmware reports it not homed any more (legs {:#x}): home it again",
                 status_.homed);
  }
  was_homed_ = homed;
  handle_.buttons = status_.buttons;
  if (homed && settings_.finish_button >= 0 && (status_.buttons >> settings_.finish_button & 1))
    finish_pressed_ = true;
  const bool enabled = settings_.enable_button < 0 || (status_.buttons >> settings_.enable_button) & 1;
  if (homed) {
    if (const auto p = kinematics_.forward(settings_.motors.angles(status_.encoder), absolute_))
      absolute_ = *p;
  }
  handle_.position = homed ? Vec3(absolute_ - kinematics_.centre()) : Vec3::Zero();
  if (homed && !settled_) settle(dt);
  handle_.ready = homed && settled_ && enabled;
}

// The legs are homed while the hand is still making the gesture: engaging then would turn that motion into
// a demand. The device is ready once the handle has been held still (within kStillM for kStillS of the
// trial's time: wall time in real time, one dt an exchange in lockstep) after.
void FalconDevice::settle(double dt) {
  constexpr double kStillM = 0.002, kStillS = 0.3;
  if (still_for_s_ < 0 || (handle_.position - still_at_).norm() > kStillM) {
    still_at_ = handle_.position;
    still_for_s_ = 0;
    return;
  }
  still_for_s_ += dt;
  if (still_for_s_ < kStillS) return;
  settled_ = true;
  spdlog::info("falcon: homed and held still: ready{}",
               settings_.enable_button >= 0
                   ? fmt::format(" while grip button {} is held", settings_.enable_button)
                   : "");
}

// Homing mode in every packet: the firmware reports the homed legs only in it, and a real Falcon keeps
// them homed only while it is on (libnifalcon never clears it once homed).
Command FalconDevice::command_for(const Vec3& force, bool fresh) {
  Command c;
  c.leds = leds();
  c.homing = true;
  if (handle_.ready && fresh && force.squaredNorm() > 0) {
    if (auto tau = kinematics_.torques_for(absolute_, force)) {
      *tau *= settings_.motors.force_scale;  // the unit's calibration, before the limit
      saturations_ += settings_.motors.saturate(*tau) ? 1 : 0;
      for (int i = 0; i < 3; ++i) c.motor[i] = settings_.motors.command((*tau)[i]);
    }  // outside the reach or singular: no torque
  }
  return c;
}

void FalconDevice::fail(const std::string& detail) {
  fault_ = std::string(to_string(FaultKind::kLost)) + ": " + detail;
  handle_.ready = false;
  spdlog::error("falcon: {}", fault_);
}

void FalconDevice::render(const Vec3& force, double dt) {
  if (!fault_.empty()) return;
  if (pipelined()) {
    const bool fresh = age_ns_ <= ns_of_ms(settings_.max_status_age_ms);
    if (!fresh && handle_.ready) ++stale_ticks_;
    last_command_ = command_for(force, fresh);
    commands_.publish({last_command_, monotonic_ns()});
    return;
  }
  // Torque only on a fresh answer: after an unanswered exchange the handle's position is stale.
  const Command c = last_command_ = command_for(force, unanswered_ == 0);
  try {
    if (const auto s = exchange(c)) {
      status_ = *s;
      last_answer_ns_ = monotonic_ns();
      unanswered_ = 0;
      update_handle(dt);
    } else {
      ++unanswered_;
      if (monotonic_ns() - last_answer_ns_ > ns_of_ms(settings_.lost_after_ms))
        fail("the Falcon has not answered for " + std::to_string(settings_.lost_after_ms) +
             " ms (" + std::to_string(unanswered_) + " exchanges)");
    }
  } catch (const DeviceError& e) {
    fail(e.what());
  }
}

}  // namespace forcelink::master::falcon
