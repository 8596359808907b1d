#include "tests/falcon_sim/simulated_falcon.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace forcelink::falcon_sim {

namespace {
// The serial rates libnifalcon's host side sets (FalconCommLibUSB.cpp): the boot loader's sync at 9600 baud,
// the firmware at divisor 2 (1.5 Mbaud). A UART tolerates a few per cent; beyond, every byte is garbled.
constexpr double kSyncBaud = 9600, kFirmwareBaud = 1.5e6, kBaudTolerance = 0.03;
constexpr std::uint8_t kSyncAsk[3] = {0x0a, 0x43, 0x0d};
constexpr std::uint8_t kSyncReply[4] = {0x0a, 0x44, 0x2c, 0x0d};
constexpr std::uint8_t kAutobaud = 'A';
constexpr double kLongestCatchUpS = 0.1;
constexpr std::uint8_t kGreenLed = 0x2;  // libnifalcon's GREEN_LED  // [s] a stalled host does not make the hand jump further

/// A smooth step from a to b over [t0, t1].
double blend(double t, double t0, double t1, double a, double b) {
  const double s = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
  return a + (b - a) * (1 - std::cos(std::numbers::pi * s)) / 2;
}
}  // namespace

Vec3 homing_gesture(double t_s) {
  // Out 45 mm (every arm past its index mark, at about +25 mm on the axis), in 30 mm past the centre, back.
  constexpr double kOut = 0.045, kIn = -0.030;
  double z = 0;
  if (t_s < 0.7)
    z = blend(t_s, 0.0, 0.7, 0.0, kOut);
  else if (t_s < 1.4)
    z = blend(t_s, 0.7, 1.4, kOut, kIn);
  else
    z = blend(t_s, 1.4, kHomingGestureS, kIn, 0.0);
  return {0.0, 0.0, z};
}

SimulatedFalcon::SimulatedFalcon(SimulatedFalconConfig config, std::shared_ptr<master::Device> hand)
    : config_(std::move(config)),
      hand_(std::move(hand)),
      linkage_(config_.linkage),
      encoders_(config_.motors),
      rng_(config_.seed),
      flaky_(std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < config_.flaky_upload_fraction),
      state_(config_.firmware_running ? State::kRunning : State::kSync) {
  last_reached_ = handle();
  if (const auto theta = linkage_.arm_angles(last_reached_)) theta_ = *theta;
  encoders_.start_counting(theta_);
}

bool SimulatedFalcon::at_baud(double baud) const {
  return std::abs(chip_.baud() - baud) <= kBaudTolerance * baud;
}

bool SimulatedFalcon::control(std::uint8_t request, std::uint16_t value) {
  const bool known = chip_.control(request, value);
  // DTR drives the microcontroller's reset: a rising edge restarts it in its boot loader (the firmware, in
  // RAM, is gone) — libnifalcon's "DTR low, then high" before the sync. A hung loader ignores it.
  if (chip_.take_dtr_rise() && state_ != State::kHung) {
    ++resets_;
    state_ = State::kSync;
    received_.clear();
  }
  return known;
}

void SimulatedFalcon::host_released() {
  ++releases_;
  if (state_ != State::kHung) return;
  state_ = State::kSync;
  received_.clear();
}

std::optional<std::vector<std::uint8_t>> SimulatedFalcon::in_packet(std::size_t room) {
  return chip_.in_packet(room, Clock::now());
}

void SimulatedFalcon::from_host(std::span<const std::uint8_t> bytes) {
  const Clock::time_point at = chip_.host_bytes_arrive(bytes.size(), Clock::now());
  for (const std::uint8_t b : bytes) {
    if (state_ == State::kRunning) {
      if (!at_baud(kFirmwareBaud)) continue;  // garbled on the line
      if (const auto c = reader_.push(b)) {
        const Packet p = cycle(*c);
        chip_.device_sends({p.begin(), p.end()}, at);
      }
    } else if (state_ == State::kUpload) {
      upload_byte(b, at);
    } else {
      loader_byte(b, at);
    }
  }
}

void SimulatedFalcon::loader_byte(std::uint8_t b, Clock::time_point at) {
  if (!config_.boot_loader_answers) return;  // no power supply: the microcontroller is not running
  if (state_ == State::kSync && at_baud(kSyncBaud)) {
    received_.push_back(b);
    if (received_.size() > 3) received_.erase(received_.begin());
    if (std::equal(received_.begin(), received_.end(), std::begin(kSyncAsk), std::end(kSyncAsk))) {
      std::vector<std::uint8_t> reply(std::begin(kSyncReply), std::end(kSyncReply));
      if (config_.sync_reply == SyncReply::kLeadingZero) reply.insert(reply.begin(), 0x00);
      chip_.device_sends(reply, at);
      received_.clear();
      state_ = State::kAutobaud;
    }
  } else if (state_ == State::kAutobaud && b == kAutobaud) {
    // The loader locks its rate to the 'A' (the TMS320's serial boot: autobaud on 'A', echoed).
    upload_baud_ = chip_.baud();
    ++upload_attempts_;
    chip_.device_sends({kAutobaud}, at);
    state_ = State::kUpload;
  }
}

void SimulatedFalcon::upload_byte(std::uint8_t b, Clock::time_point at) {
  if (!at_baud(upload_baud_)) return;  // the host changed its rate: the loader reads garbage
  const bool fails_here = flaky_ && received_.size() == config_.firmware.size() / 2;
  if (fails_here) {
    flaky_ = false;  // once: a reopened unit loads
    state_ = State::kHung;
    if (config_.upload_failure == UploadFailure::kWrongEcho)
      chip_.device_sends({static_cast<std::uint8_t>(b ^ 0x5A)}, at);
    return;
  }
  received_.push_back(b);
  chip_.device_sends({b}, at);
  if (received_.size() < config_.firmware.size()) return;
  if (received_ == config_.firmware)
    start_firmware();
  else
    state_ = State::kCrashed;  // it jumps into an image that is not the Falcon's firmware
}

void SimulatedFalcon::start_firmware() {
  state_ = State::kRunning;
  received_.clear();
  ++uploads_;
  encoders_.start_counting(theta_);
  homed_once_ = false;
  last_cycle_.reset();
}

double SimulatedFalcon::elapsed_s() {
  if (!config_.wall_clock) return config_.cycle_s;
  const auto now = Clock::now();
  const double dt = last_cycle_ ? std::chrono::duration<double>(now - *last_cycle_).count() : config_.cycle_s;
  last_cycle_ = now;
  return std::min(dt, kLongestCatchUpS);
}

bool SimulatedFalcon::homing_gesture_running() const {
  return gesture_start_ >= 0 && t_ - gesture_start_ < kHomingGestureS;
}

Vec3 SimulatedFalcon::handle() const {
  const Vec3 gesture = homing_gesture_running() ? homing_gesture(t_ - gesture_start_) : Vec3::Zero();
  return config_.hand_origin_m + hand_->read().position + gesture;
}

Vec3 SimulatedFalcon::force_on_hand(const JointTorques& tau) {
  const Vec3 p = handle();
  if (const auto f = linkage_.handle_force(p, tau)) {
    last_reached_ = p;
    return *f;
  }
  return config_.reach_stop_npm * (last_reached_ - p);  // at the reach's edge the linkage holds the handle
}

void SimulatedFalcon::advance(double dt_s, const JointTorques& tau, bool hand_waits) {
  while (dt_s > 1e-12) {
    const double h = std::min(dt_s, config_.cycle_s);
    if (!hand_waits) hand_->render(force_on_hand(tau), h);
    t_ += h;
    dt_s -= h;
  }
}

Packet SimulatedFalcon::cycle(const HostCommand& sent) {
  HostCommand c = sent;
  if (clear_homing_once_homed_ && homed()) c.homing = false;
  ++commands_;
  without_homing_ += c.homing ? 0 : 1;
  last_command_ = c;
  for (const std::int16_t m : c.motor)
    max_torque_seen_ = std::max(max_torque_seen_, std::abs(encoders_.asked_torque(m)));
  if (c.homing && !homed() && !homing_gesture_running()) {  // the hand homes the Falcon
    gesture_start_ = t_;
    hand_waits_ = true;
  }
  // From then on the hand makes the gesture and holds the handle at the centre, its own motion (an
  // operator's task) waiting, until the green LED says the device is ready (docs/DEVICES.md, "Setting one up").
  if (c.leds & kGreenLed) hand_waits_ = false;
  advance(elapsed_s(), encoders_.torques(c), hand_waits_);
  if (const auto theta = linkage_.arm_angles(handle())) theta_ = *theta;
  const bool was_homed = homed();
  encoders_.move_to(theta_, c.homing, !c.homing && config_.homing_drops_when_bit_cleared);
  homing_drops_ += was_homed && !homed() ? 1 : 0;
  homed_once_ = homed_once_ || homed();
  Packet p = encode_report(report(c));
  if (corrupt_next_ > 0) {
    --corrupt_next_;
    p[kPacketBytes - 1] = 0x00;  // the end byte lost on the line
  }
  if (garble_next_ > 0) {
    --garble_next_;
    p[5] = 0x20;  // encoder 2's lowest nibble, outside 'A'…'P'
  }
  return p;
}

FalconReport SimulatedFalcon::report(const HostCommand& c) {
  FalconReport r;
  r.encoder = encoders_.counts();
  r.buttons = static_cast<std::uint8_t>(hand_->read().buttons | (homed_once_ ? config_.buttons : 0));
  const bool reported = c.homing || !config_.homed_reported_only_in_homing_mode;
  r.homed = reported ? encoders_.homed_legs() : 0;
  switch (config_.byte14) {
    case Byte14::kConstantA:
      r.byte14 = 0;
      break;
    case Byte14::kCounting:
      r.byte14 = byte14_++ & 0xF;
      break;
    case Byte14::kRandom:
      r.byte14 = static_cast<std::uint8_t>(rng_() & 0xF);
      break;
  }
  return r;
}

}  // namespace forcelink::falcon_sim
