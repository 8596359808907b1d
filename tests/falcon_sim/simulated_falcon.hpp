#pragma once
// A Novint Falcon as its USB side sees it (docs/DEVICES.md, "The simulated Falcon"): the FTDI chip's
// serial settings and buffers, the boot loader, the firmware's packet exchange, and the mechanism — three
// motors with their torque limit, the delta linkage, quantised encoders with an unknown offset until each
// leg passes its index mark in homing mode, grip buttons — with a hand on the handle. The hand is any
// simulated master::Device: it renders the force the motors put on the handle and says where the handle is
// (the scripted operator's Z_h, seed 001 eq. 12, or a test's spring).
// Not thread-safe: one thread (the USB handler's) drives it; set_* calls from others go through a mutex.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "master/device.hpp"
#include "master/falcon/falcon_kinematics.hpp"
#include "master/falcon/falcon_motors.hpp"
#include "master/falcon/falcon_packet.hpp"

namespace forcelink::falcon_sim {

using master::falcon::Command;
using master::falcon::FalconGeometry;
using master::falcon::FalconMotors;
using master::falcon::Status;

struct SimulatedFalconConfig {
  FalconGeometry geometry;
  FalconMotors motors;                 ///< the driver's conversion, which the firmware inverts
  double motor_limit_nm = 0.8;         ///< [N·m] the motors' own torque limit at the joint
  double cycle_s = 0.001;              ///< the firmware's cycle: the hand's longest integration step
  bool wall_clock = false;             ///< true: the mechanism lives in wall time, as a real one does (a
                                       ///< real-time master); false: each packet is one cycle (lockstep,
                                       ///< tests: deterministic)
  bool firmware_running = false;       ///< powered up with the firmware already loaded
  bool boot_loader_answers = true;     ///< false: a Falcon without its power supply
  std::vector<std::uint8_t> firmware;  ///< the image the boot loader accepts as the firmware
  std::uint8_t buttons = 0;            ///< grip buttons the hand holds once homed (besides the hand's own)
  std::uint32_t seed = 7;              ///< the encoders' offsets before homing
};

/// The handle's path while the hand homes it: out along the axis, in, back to the centre [m from centre],
/// where the hand holds it until the LED turns green (the device is ready).
Vec3 homing_gesture(double t_s);
inline constexpr double kHomingGestureS = 2.0;

class SimulatedFalcon {
 public:
  SimulatedFalcon(SimulatedFalconConfig config, std::shared_ptr<master::Device> hand);

  // The FTDI chip.
  void control(std::uint8_t request, std::uint16_t value);  ///< a vendor request
  void from_host(std::span<const std::uint8_t> bytes);      ///< bulk OUT
  /// Bytes for one bulk IN packet (at most `max`), and whether any were waiting.
  std::vector<std::uint8_t> to_host(std::size_t max);
  [[nodiscard]] bool has_bytes_for_host() const { return !to_host_.empty(); }
  [[nodiscard]] int latency_ms() const { return latency_ms_; }

  // What the tests look at.
  [[nodiscard]] bool firmware_running() const { return state_ == State::kRunning; }
  [[nodiscard]] const Command& last_command() const { return last_command_; }
  [[nodiscard]] std::uint64_t commands() const { return commands_; }
  [[nodiscard]] std::uint64_t uploads() const { return uploads_; }
  [[nodiscard]] double max_joint_torque_seen() const { return max_torque_seen_; }
  [[nodiscard]] Vec3 handle_position() const { return handle_; }  ///< in the mechanism's frame
  [[nodiscard]] bool homed() const { return homed_ == 0x7; }
  /// The firmware hangs: it answers nothing more (the USB chip still does).
  void hang() { state_ = State::kDead; }
  /// Corrupts the next n status packets (one flipped payload byte each).
  void corrupt_next(int n) { corrupt_next_ = n; }

 private:
  enum class State { kNoFirmware, kBootSync, kBootReady, kUpload, kRunning, kDead };
  void on_byte(std::uint8_t b);
  void cycle(const Command& c);
  double elapsed();  ///< [s] device time since the last packet
  void queue(std::span<const std::uint8_t> bytes);

  SimulatedFalconConfig config_;
  std::shared_ptr<master::Device> hand_;
  master::falcon::FalconKinematics kinematics_;
  State state_;
  std::uint16_t baud_divisor_ = 0;
  bool dtr_ = false;
  int latency_ms_ = 16;
  std::deque<std::uint8_t> to_host_;
  std::vector<std::uint8_t> received_;  // the boot loader's sync bytes, then the image
  master::falcon::PacketStream<Command> commands_in_{&master::falcon::decode_command};
  Command last_command_;
  std::uint64_t commands_ = 0;
  std::uint64_t uploads_ = 0;
  double t_ = 0.0;  // device time [s]
  std::optional<std::chrono::steady_clock::time_point> last_cycle_;
  double homing_started_ = -1;
  Vec3 handle_;  // mechanism frame [m]
  master::falcon::Joints last_theta_;
  std::array<int, 3> offset_{};
  std::uint8_t homed_ = 0;
  double max_torque_seen_ = 0.0;
  int corrupt_next_ = 0;
};

}  // namespace forcelink::falcon_sim
