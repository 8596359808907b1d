#include "tests/falcon_sim/simulated_falcon.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "master/falcon/falcon_firmware.hpp"

namespace forcelink::falcon_sim {

namespace boot = master::falcon::boot;

namespace {
/// 0 → 1 smoothly over [0, 1].
double ease(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return 0.5 - 0.5 * std::cos(std::numbers::pi * s);
}
}  // namespace

Vec3 homing_gesture(double t) {
  constexpr double kOut = 0.035, kIn = -0.03;  // [m] along the axis: out past the index marks, then in
  double z = 0.0;
  if (t < 0.6)
    z = kOut * ease(t / 0.6);
  else if (t < 1.4)
    z = kOut + (kIn - kOut) * ease((t - 0.6) / 0.8);
  else
    z = kIn * (1.0 - ease((t - 1.4) / (kHomingGestureS - 1.4)));
  return {0.0, 0.0, z};
}

SimulatedFalcon::SimulatedFalcon(SimulatedFalconConfig config, std::shared_ptr<master::Device> hand)
    : config_(std::move(config)),
      hand_(std::move(hand)),
      kinematics_(config_.geometry),
      state_(config_.firmware_running ? State::kRunning : State::kNoFirmware),
      handle_(kinematics_.centre()) {
  last_theta_ = *kinematics_.inverse(handle_);
  std::mt19937 rng(config_.seed);
  for (int& o : offset_) o = std::uniform_int_distribution<int>(-3000, 3000)(rng);
}

void SimulatedFalcon::control(std::uint8_t request, std::uint16_t value) {
  switch (request) {
    case 0:  // reset / purge
      if (value == 0 || value == 1) to_host_.clear();
      if (value == 0 || value == 2) commands_in_.clear();
      break;
    case 1: {  // modem control: the high byte says which lines the low byte sets
      if (!(value & 0x0100)) break;
      const bool dtr = value & 1;
      // DTR pulsed high at the boot rate resets the microcontroller into its boot loader.
      if (dtr && !dtr_ && baud_divisor_ == boot::kBootBaudDivisor && config_.boot_loader_answers) {
        state_ = State::kBootSync;
        received_.clear();
        to_host_.clear();
      }
      dtr_ = dtr;
      break;
    }
    case 3:  // baud rate
      baud_divisor_ = value;
      if (state_ == State::kUpload && value == boot::kFirmwareBaudDivisor) {
        ++uploads_;
        state_ = received_ == config_.firmware ? State::kRunning : State::kDead;
      }
      break;
    case 9:
      latency_ms_ = value;
      break;
    default:
      break;  // line settings and flow control: nothing to simulate
  }
}

void SimulatedFalcon::from_host(std::span<const std::uint8_t> bytes) {
  if (state_ == State::kRunning) {
    if (baud_divisor_ == boot::kFirmwareBaudDivisor)
      commands_in_.feed(bytes, [this](const Command& c) { cycle(c); });
    return;  // at another rate the firmware sees only garbled bytes
  }
  for (std::uint8_t b : bytes) on_byte(b);
}

void SimulatedFalcon::on_byte(std::uint8_t b) {
  switch (state_) {
    case State::kBootSync:
      if (baud_divisor_ != boot::kBootBaudDivisor) return;
      received_.push_back(b);
      if (received_.size() >= sizeof boot::kSync &&
          std::equal(std::begin(boot::kSync), std::end(boot::kSync), received_.end() - sizeof boot::kSync)) {
        queue(boot::kSyncReply);
        state_ = State::kBootReady;
        received_.clear();
      }
      return;
    case State::kBootReady:
      if (baud_divisor_ == boot::kUploadBaudDivisor && b == boot::kStartUpload) {
        queue(std::span(&b, 1));
        state_ = State::kUpload;
      }
      return;
    case State::kUpload:
      if (baud_divisor_ != boot::kUploadBaudDivisor) return;
      received_.push_back(b);
      queue(std::span(&b, 1));  // the loader echoes each byte
      return;
    default:
      return;  // no firmware, or a bad image: silent
  }
}

double SimulatedFalcon::elapsed() {
  if (!config_.wall_clock) return config_.cycle_s;
  const auto now = std::chrono::steady_clock::now();
  const double dt = last_cycle_ ? std::chrono::duration<double>(now - *last_cycle_).count() : config_.cycle_s;
  last_cycle_ = now;
  return std::clamp(dt, 0.0, 0.05);  // a host stalled for longer does not fling the hand
}

void SimulatedFalcon::cycle(const Command& c) {
  const double dt = elapsed();
  t_ += dt;
  ++commands_;
  last_command_ = c;
  master::falcon::Joints tau;
  for (int i = 0; i < 3; ++i) {
    const double asked = config_.motors.torque(c.motor[i]);
    max_torque_seen_ = std::max(max_torque_seen_, std::abs(asked));
    tau[i] = std::clamp(asked, -config_.motor_limit_nm, config_.motor_limit_nm);
  }
  if (c.homing && homed_ != 0x7 && homing_started_ < 0) homing_started_ = t_;
  // The hand makes the gesture, then holds the handle still at the centre until the LED turns green.
  const bool gesturing = homing_started_ >= 0 &&
                         (t_ - homing_started_ < kHomingGestureS || !(c.leds & master::falcon::kLedGreen));
  if (gesturing) {
    handle_ = kinematics_.centre() + homing_gesture(t_ - homing_started_);  // the hand homes it
  } else {
    const Vec3 motor_force = kinematics_.force_from(handle_, tau).value_or(Vec3::Zero());
    // The hand's dynamics in steps no longer than one cycle, the motors' force held between packets.
    const int steps = std::max(1, static_cast<int>(std::ceil(dt / config_.cycle_s - 1e-9)));
    for (int k = 0; k < steps; ++k) hand_->render(motor_force, dt / steps);
    handle_ = kinematics_.centre() + hand_->read().position;
  }
  const auto theta = kinematics_.inverse(handle_).value_or(last_theta_);
  const double home = config_.motors.angle(0);
  Status s;
  for (int i = 0; i < 3; ++i) {
    if (c.homing && (theta[i] - home) * (last_theta_[i] - home) <= 0 && !(homed_ >> i & 1)) {
      homed_ |= static_cast<std::uint8_t>(1 << i);
      offset_[i] = 0;  // the index mark: the count is true from here on
    }
    const long count = std::lround((theta[i] - home) / config_.motors.radians_per_count()) + offset_[i];
    s.encoder[i] = static_cast<std::int16_t>(static_cast<std::uint16_t>(count & 0xFFFF));
  }
  last_theta_ = theta;
  s.homed = homed_;
  if (homed_ == 0x7) s.buttons = config_.buttons | (gesturing ? 0 : hand_->read().buttons);
  auto packet = master::falcon::encode(s);
  if (corrupt_next_ > 0) {
    --corrupt_next_;
    packet[5] = 0x20;  // not a nibble character
  }
  queue(packet);
}

void SimulatedFalcon::queue(std::span<const std::uint8_t> bytes) {
  to_host_.insert(to_host_.end(), bytes.begin(), bytes.end());
}

std::vector<std::uint8_t> SimulatedFalcon::to_host(std::size_t max) {
  const std::size_t n = std::min(max, to_host_.size());
  std::vector<std::uint8_t> out(to_host_.begin(), to_host_.begin() + static_cast<std::ptrdiff_t>(n));
  to_host_.erase(to_host_.begin(), to_host_.begin() + static_cast<std::ptrdiff_t>(n));
  return out;
}

}  // namespace forcelink::falcon_sim
