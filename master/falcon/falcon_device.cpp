#include "master/falcon/falcon_device.hpp"

#include <spdlog/spdlog.h>

#include "common/error.hpp"
#include "common/rt/clock.hpp"
#include "master/falcon/falcon_firmware.hpp"
#include "master/reach_operator.hpp"

namespace forcelink::master::falcon {

namespace {
constexpr std::uint64_t ns_of_ms(int ms) {
  return static_cast<std::uint64_t>(ms) * 1'000'000;
}
}  // namespace

Rig FalconDevice::rig(const FalconSettings& settings, const DeviceContext& context) {
  // A Cartesian handle: on the 3-DOF arm it can only drive the tip, never joints.
  if (context.welcome.environment_name == "manipulator3")
    require_arm_frame(context.welcome, /*cartesian=*/true, "device.kind falcon");
  auto falcon = std::make_shared<FalconDevice>(settings, context.limits);
  if (settings.finish_button < 0)
    return {falcon, nullptr};  // a person holds it: --duration or a signal ends it
  return {falcon, falcon};
}

FalconDevice::FalconDevice(const FalconSettings& settings, const DeviceLimits& limits)
    : settings_(settings), limits_(limits), kinematics_(settings.geometry), absolute_(kinematics_.centre()) {
  link_ = std::make_unique<FtdiLink>(settings.device_index, settings.serial);
  enter_firmware_mode(*link_);
  if (firmware_answers(*link_)) {
    spdlog::info("{}: firmware running", link_->description());
  } else {
    const auto image = read_firmware_file(settings.firmware_file);  // checked before the device is touched
    spdlog::info("{}: loading firmware {} ({} bytes)", link_->description(), settings.firmware_file,
                 image.size());
    upload_firmware(*link_, image);
  }
  stream_.clear();
  // The first exchange (zero torque, homing mode); an answer may come late, so as long as lost_after_ms.
  const std::uint64_t give_up = monotonic_ns() + ns_of_ms(settings.lost_after_ms);
  while (!exchange(Command{{}, leds(), true}))
    if (monotonic_ns() > give_up)
      throw DeviceError(link_->description() + ": the firmware stopped answering");
  update_handle(0.0);
  if (!status_.all_homed())
    spdlog::info(
        "{}: not homed (LED red): pull the handle all the way out, push it all the way in, then hold it "
        "still",
        link_->description());
}

FalconDevice::~FalconDevice() {
  if (link_ && !link_->lost()) {
    try {
      exchange(Command{});  // zero torque, LEDs off
    } catch (const std::exception& e) {
      spdlog::warn("falcon: the last zero command failed: {}", e.what());
    }
  }
  if (exchanges_ > 0)
    spdlog::info(
        "falcon: {} exchanges, p50 {:.0f} us, p99 {:.0f} us, max {:.0f} us; {} corrupt packets, {} torque "
        "saturations",
        exchanges_, latency_.quantile(0.5) * 1e-3, latency_.quantile(0.99) * 1e-3, latency_.max() * 1e-3,
        stream_.corrupt(), saturations_);
}

std::uint8_t FalconDevice::leds() const {
  if (!status_.all_homed()) return kLedRed;
  return handle_.ready ? kLedGreen : kLedBlue;
}

bool FalconDevice::exchange(const Command& c) {
  const std::uint64_t start = monotonic_ns();
  link_->write(encode(c), settings_.reply_timeout_ms + 10);
  bool answered = false;
  std::uint8_t buf[64];
  const std::uint64_t deadline = start + ns_of_ms(settings_.reply_timeout_ms);
  while (!answered && monotonic_ns() < deadline) {
    const std::size_t n = link_->read(buf, settings_.reply_timeout_ms);
    stream_.feed(std::span<const std::uint8_t>(buf, n), [&](const Status& s) {
      status_ = s;  // several queued: the newest wins
      answered = true;
    });
  }
  if (answered) {
    last_answer_ns_ = monotonic_ns();
    latency_.add(last_answer_ns_ - start);
    ++exchanges_;
  }
  return answered;
}

void FalconDevice::update_handle(double dt) {
  const bool homed = status_.all_homed();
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

void FalconDevice::render(const Vec3& force, double dt) {
  if (!fault_.empty()) return;
  Command c;
  c.leds = leds();
  c.homing = !status_.all_homed();
  // Torque only on a fresh answer: after an unanswered exchange the handle's position is stale.
  if (handle_.ready && unanswered_ == 0 && force.squaredNorm() > 0) {
    if (auto tau = kinematics_.torques_for(absolute_, force)) {
      saturations_ += settings_.motors.saturate(*tau) ? 1 : 0;
      for (int i = 0; i < 3; ++i) c.motor[i] = settings_.motors.command((*tau)[i]);
    }  // outside the reach or singular: no torque
  }
  try {
    if (exchange(c)) {
      unanswered_ = 0;
      update_handle(dt);
    } else {
      ++unanswered_;
      if (monotonic_ns() - last_answer_ns_ > ns_of_ms(settings_.lost_after_ms))
        fault_ = "device lost: the Falcon has not answered for " + std::to_string(settings_.lost_after_ms) +
                 " ms (" + std::to_string(unanswered_) + " exchanges)";
    }
  } catch (const DeviceError& e) {
    fault_ = std::string("device lost: ") + e.what();
  }
  if (!fault_.empty()) {
    handle_.ready = false;
    spdlog::error("falcon: {}", fault_);
  }
}

}  // namespace forcelink::master::falcon
