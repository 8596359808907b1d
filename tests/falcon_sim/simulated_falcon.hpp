#pragma once
// A Novint Falcon as its USB side sees it, written from the device's public description and sharing no code
// with forcelink's driver (docs/DEVICES.md, "The simulated Falcon"): the FTDI chip (ftdi_chip.hpp), the
// boot loader, the Novint firmware's packet exchange (novint_packet.hpp), and the mechanism — three motors
// with their torque limit and quantised encoders that learn their offset at the index mark in homing mode
// (motors_encoders.hpp), the delta linkage (delta_linkage.hpp) — with a hand on the handle. The hand is any
// simulated master::Device: it renders the force the motors put on the handle and says where the handle is
// (the scripted operator's Z_h, seed 001 eq. 12, or a test's spring).
// Not thread-safe: one thread (the USB handler's) drives it; others reach it under the test bed's mutex.
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "master/devices/device.hpp"
#include "tests/falcon_sim/delta_linkage.hpp"
#include "tests/falcon_sim/ftdi_chip.hpp"
#include "tests/falcon_sim/motors_encoders.hpp"
#include "tests/falcon_sim/novint_packet.hpp"

namespace forcelink::falcon_sim {

/// How the boot loader answers the sync `0a 43 0d`: libnifalcon accepts `0a 44 2c 0d` ("Linux case") and the
/// same after a 0x00 ("Apple case", FalconCommLibUSB.cpp setFirmwareMode).
enum class SyncReply { kPlain, kLeadingZero };
/// How a flaky unit's failing upload shows on the wire: its echo stops, or one echoed byte differs first.
enum class UploadFailure { kSilence, kWrongEcho };
/// What status byte 14 (libnifalcon: "unknown") carries: always 'A', a nibble counting up a packet, or a
/// random nibble a packet.
enum class Byte14 { kConstantA, kCounting, kRandom };

struct SimulatedFalconConfig {
  LinkageDimensions linkage;  ///< libnifalcon's FalconGeometry.h
  MotorSpec motors;           ///< libnifalcon's encoder and command figures, the motors' own torque limit
  Vec3 hand_origin_m{0.0, 0.0, 0.11};  ///< [m] the handle, mechanism frame, where the hand's zero is (the
                                       ///< workspace centre the driver reports from)
  double cycle_s = 0.001;              ///< [s] the firmware's cycle: the hand's longest integration step
  bool wall_clock = false;             ///< true: the mechanism lives in wall time, as a real one does (a
                                       ///< real-time master); false: each packet is one cycle (lockstep,
                                       ///< tests: deterministic). USB timing is physical either way.
  bool firmware_running = false;       ///< powered up with the firmware already loaded
  bool boot_loader_answers = true;     ///< false: a Falcon without its power supply
  SyncReply sync_reply = SyncReply::kPlain;  ///< the boot loader's form of the sync reply
  double flaky_upload_fraction = 0.0;  ///< [0–1] share of units whose first upload after power-up fails
                                       ///< (libnifalcon issues #24, #33, #45, #67); such a unit answers
                                       ///< nothing more until the host closes and reopens it. Which units:
                                       ///< a draw from `seed` below this fraction.
  UploadFailure upload_failure = UploadFailure::kSilence;  ///< how that failure shows
  bool homing_drops_when_bit_cleared = true;  ///< libnifalcon: the homing bit must be set in every packet
                                              ///< for the Falcon to stay homed; false: it stays homed
  bool homed_reported_only_in_homing_mode = true;  ///< libnifalcon: status bits 4–6 are valid "if homing
                                                   ///< mode on"; false: reported in every packet
  Byte14 byte14 = Byte14::kConstantA;  ///< status byte 14
  double reach_stop_npm = 2000.0;      ///< [N/m] the linkage's stiffness at the edge of its reach, pushing a
                                       ///< hand that pulls past it back to the last pose it reached
  std::vector<std::uint8_t> firmware;  ///< the image the boot loader accepts as the firmware
  std::uint8_t buttons = 0;            ///< grip buttons the hand holds once homed (besides the hand's own)
  std::uint32_t seed = 7;              ///< which units are flaky, byte 14's random nibbles
};

/// The handle's path while the hand homes it [m from the hand's zero]: out along the axis past every leg's
/// index mark, in, back to the centre, where the hand holds it.
Vec3 homing_gesture(double t_s);
inline constexpr double kHomingGestureS = 2.0;

class SimulatedFalcon {
 public:
  SimulatedFalcon(SimulatedFalconConfig config, std::shared_ptr<master::Device> hand);

  // The USB side (the test bed's handler).
  bool control(std::uint8_t request, std::uint16_t value);  ///< a vendor request; false: unknown
  void from_host(std::span<const std::uint8_t> bytes);      ///< bulk OUT
  /// The bulk IN packet the chip answers now (two status bytes, then data), or nothing yet.
  std::optional<std::vector<std::uint8_t>> in_packet(std::size_t room);
  /// The host released the interface (closed the device): a hung boot loader starts over.
  void host_released();
  [[nodiscard]] int latency_ms() const { return chip_.latency_ms(); }
  [[nodiscard]] const FtdiChip& chip() const { return chip_; }

  // What the tests look at.
  [[nodiscard]] bool firmware_running() const { return state_ == State::kRunning; }
  [[nodiscard]] const HostCommand& last_command() const { return last_command_; }
  [[nodiscard]] std::uint64_t commands() const { return commands_; }
  [[nodiscard]] std::uint64_t uploads() const { return uploads_; }  ///< images accepted and started
  [[nodiscard]] std::uint64_t upload_attempts() const { return upload_attempts_; }  ///< uploads begun
  [[nodiscard]] std::uint64_t resets() const { return resets_; }      ///< boot loader restarts (DTR rises)
  [[nodiscard]] std::uint64_t releases() const { return releases_; }  ///< the host closed the device
  /// Command packets whose homing bit was clear (as the firmware read them).
  [[nodiscard]] std::uint64_t packets_without_homing() const { return without_homing_; }
  /// Times the legs went from all homed to not (the host cleared the homing bit on a unit that drops it).
  [[nodiscard]] std::uint64_t homing_drops() const { return homing_drops_; }
  [[nodiscard]] double mechanism_time_s() const { return t_; }  ///< [s] the mechanism's own time
  [[nodiscard]] double max_joint_torque_seen() const { return max_torque_seen_; }  ///< [N·m] asked for
  [[nodiscard]] Vec3 handle_position() const { return handle(); }  ///< [m] in the mechanism's frame
  [[nodiscard]] bool homed() const { return encoders_.homed_legs() == 0x7; }
  /// A fault on the host's side, for the tests that must fail against it: from now on every command that
  /// reaches a homed Falcon has its homing bit cleared on the way, as the driver before issue 33 sent them
  /// (`homing = !all_homed()`). What the firmware then does is its own (homing_drops_when_bit_cleared).
  void clear_homing_bit_once_homed(bool on) { clear_homing_once_homed_ = on; }
  /// The firmware hangs: it answers nothing more (the USB chip still does) until a reset.
  void hang() { state_ = State::kCrashed; }
  /// Breaks the framing of the next n status packets (the end byte lost).
  void corrupt_next(int n) { corrupt_next_ = n; }
  /// Puts 0x20 (outside 'A'…'P') in byte 5 of the next n status packets, framing kept: a garbled payload.
  void garble_next(int n) { garble_next_ = n; }

 private:
  enum class State { kSync, kAutobaud, kUpload, kHung, kRunning, kCrashed };
  void loader_byte(std::uint8_t b, Clock::time_point at);
  void upload_byte(std::uint8_t b, Clock::time_point at);
  void start_firmware();
  [[nodiscard]] Packet cycle(const HostCommand& c);
  void advance(double dt_s, const JointTorques& tau, bool hand_waits);
  [[nodiscard]] double elapsed_s();
  [[nodiscard]] bool homing_gesture_running() const;
  [[nodiscard]] Vec3 handle() const;
  [[nodiscard]] Vec3 force_on_hand(const JointTorques& tau);
  [[nodiscard]] FalconReport report(const HostCommand& c);
  [[nodiscard]] bool at_baud(double baud) const;

  SimulatedFalconConfig config_;
  std::shared_ptr<master::Device> hand_;
  DeltaLinkage linkage_;
  MotorsEncoders encoders_;
  FtdiChip chip_;
  std::mt19937 rng_;
  bool flaky_;  // this unit's first upload fails
  State state_;
  std::vector<std::uint8_t> received_;  // the sync's last bytes, then the image
  double upload_baud_ = 0;              // [baud] the rate the loader locked to on 'A'
  CommandReader reader_;
  HostCommand last_command_;
  std::uint64_t commands_ = 0, uploads_ = 0, upload_attempts_ = 0, resets_ = 0, releases_ = 0;
  std::uint64_t without_homing_ = 0, homing_drops_ = 0;
  bool clear_homing_once_homed_ = false;
  double t_ = 0.0;                       // [s] mechanism time
  std::optional<Clock::time_point> last_cycle_;
  double gesture_start_ = -1.0;          // [s] mechanism time the hand began homing, or < 0
  bool homed_once_ = false;
  bool hand_waits_ = false;              // the hand holds the handle still: homing, then until ready
  JointAngles theta_{};                  // the arms' last angles
  Vec3 last_reached_;                    // [m] the last handle position within reach
  double max_torque_seen_ = 0.0;
  int corrupt_next_ = 0;
  int garble_next_ = 0;
  std::uint8_t byte14_ = 0;
};

}  // namespace forcelink::falcon_sim
