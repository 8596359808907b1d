#pragma once
// The Novint Falcon as the master's device (device.kind: falcon; docs/DEVICES.md). An exchange with the
// firmware sends the motor commands for the force and brings the encoder counts, buttons and homing state
// back. In real time (pipelined) a thread of the device's own exchanges without pause, one packet in flight,
// as libnifalcon's IO loop does: the loop hands it each tick's command and takes the newest status in
// sense() (latest-value mailboxes both ways), so the control loop never waits on the USB chip; a status
// older than max_status_age_ms gets no torque. Otherwise (lockstep, tests) each render() makes one exchange.
// The homing bit is set in every packet: the firmware reports the homed legs only in homing mode, and keeps
// a leg homed only while it is set (libnifalcon: FalconFirmware.h, FalconCLIBase.cpp). The device is not
// ready, and renders nothing, until the three legs are homed (LED red) and the handle has then been held
// still (LED blue, as while a configured enable button is not held). Zero torque at start, when not ready,
// on any USB error and on exit.
//
// Its lifecycle (master/device.hpp): configure reads the firmware file the settings name and opens the
// Falcon (FalconHardware::configure: before any network step); activate — FalconDevice's constructor —
// loads the firmware if none runs and makes the first exchange, where homing starts; deactivate zeroes the
// motors; a lost Falcon is the fault state.
#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/config/file_check.hpp"
#include "common/rt/latency_histogram.hpp"
#include "common/rt/latest_value.hpp"
#include "master/devices/devices.hpp"
#include "master/devices/falcon/falcon_kinematics.hpp"
#include "master/devices/falcon/falcon_motors.hpp"
#include "master/devices/falcon/falcon_packet.hpp"
#include "master/devices/falcon/ftdi_link.hpp"

namespace forcelink::master::falcon {

/// [ns] from a settings' [ms] (the driver's timeouts and bounds).
constexpr std::uint64_t ns_of_ms(double ms) { return static_cast<std::uint64_t>(ms * 1e6); }

struct FalconSettings {
  int device_index = 0;          ///< which Falcon, in bus order (--list-devices)
  std::string serial;            ///< or: the one with this serial number
  std::string firmware_file;     ///< loaded when the Falcon has no firmware running
  int enable_button = -1;        ///< −1: none; 0–3: the grip button that must be held to engage
  int finish_button = -1;        ///< −1: none; 0–3: the grip button that ends the trial (task finished)
  int reply_timeout_ms = 3;      ///< how long an exchange waits for the firmware's answer
  int lost_after_ms = 100;       ///< silence that means the firmware is gone (a USB error is at once)
  int firmware_attempts = 10;    ///< uploads tried, the device reopened between them (libnifalcon's 10)
  bool pipelined = true;         ///< real time: exchanges on the device's own thread (false: in render())
  double max_status_age_ms = 3;  ///< real time: a status older than this gets no torque [ms]
  FalconGeometry geometry;
  FalconMotors motors;

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.integer("device_index", device_index, 0, 63,
              "which Falcon, in bus order (forcelink-master --list-devices)");
    v.text("serial", serial, "the Falcon with this serial number (instead of device_index)");
    v.path("firmware_file", firmware_file,
           "firmware image to load when none runs (not shipped: docs/DEVICES.md)", FileCheck::kByTheDevice);
    v.integer("enable_button", enable_button, -1, 3,
              "grip button to hold for the master to engage (-1: none)");
    v.integer("finish_button", finish_button, -1, 3,
              "grip button that ends the trial as finished (-1: none)");
    v.require(finish_button >= 0 && finish_button == enable_button ? "must differ from enable_button" : "",
              "finish_button");
    v.integer("reply_timeout_ms", reply_timeout_ms, 1, 100, "wait for the firmware's answer [ms]");
    v.integer("lost_after_ms", lost_after_ms, 1, 10000,
              "firmware silence that means the device is lost [ms] (a USB error: at once)");
    v.integer("firmware_attempts", firmware_attempts, 1, 10,
              "firmware uploads tried, the device closed and reopened between them");
    v.flag("pipelined", pipelined,
           "real time: exchange on the device's own thread, the loop never waiting on USB");
    v.number("max_status_age_ms", max_status_age_ms, between(0.1, 100),
             "real time: a status older than this renders no torque (zero force) [ms]");
    v.section("geometry", geometry, "the mechanism's dimensions (docs/DEVICES.md)");
    v.section("motors", motors, "encoders, drums and motor commands (docs/DEVICES.md)");
  }
};

/// What the driver counted of the firmware's packets: nothing it read is dropped without a count.
struct FalconCounters {
  std::uint64_t exchanges = 0;          ///< answered exchanges
  std::uint64_t statuses = 0;           ///< status packets read: more than exchanges when an exchange read a
                                        ///< late answer to the one before as well as its own
  double exchange_rate_hz = 0;          ///< answered exchanges per second, first to last
  std::uint64_t corrupt_packets = 0;    ///< not framed: dropped, the stream resynchronised on the next '<'
  std::uint64_t skipped_bytes = 0;      ///< bytes outside any packet
  std::uint64_t irregular_packets = 0;  ///< read, but with something the format does not define:
  std::uint64_t irregular_nibbles = 0;  ///<   a payload byte outside 'A'…'P' (masked)
  std::uint64_t irregular_info = 0;     ///<   byte 13 beyond its 7 bits (masked)
  std::uint64_t byte14_not_a = 0;       ///<   byte 14 not 'A'
  std::uint8_t last_byte14 = 'A';       ///< byte 14 as last seen
  std::uint64_t homing_losses = 0;      ///< statuses that reported a homed Falcon not homed any more
  std::uint64_t stale_ticks = 0;        ///< pipelined: ticks whose status was older than max_status_age_ms
};

/// A Falcon configured: what activation takes over.
struct FalconHardware {
  std::unique_ptr<FtdiLink> link;      ///< the Falcon the settings choose, opened
  std::vector<std::uint8_t> firmware;  ///< the settings' firmware_file, read and checked (empty: none named)

  /// The firmware file first (one that cannot be loaded is a FirmwareError naming it, whether or not the
  /// Falcon runs its firmware already), then the Falcon: found on the bus and opened (DeviceError if not).
  static FalconHardware configure(const FalconSettings& settings);
};

/// With a finish button it is also the trial's scenario: the operator presses it when the task is done.
class FalconDevice final : public Device, public Scenario {
 public:
  /// The registry's configure (FalconHardware::configure; a bad firmware file there is a ConfigError, exit
  /// 2); its activation checks the slave's frame and, in a real-time trial (context.realtime) with
  /// settings.pipelined, starts the device's exchange thread.
  static ConfiguredDevicePtr configure(const FalconSettings& settings, const DeviceSetup& setup);

  /// Configures and activates (tools, tests).
  FalconDevice(const FalconSettings& settings, const DeviceLimits& limits);
  /// Activates a configured Falcon: loads the firmware if none runs, and makes the first (zero) exchange,
  /// homing mode on; throws DeviceError.
  FalconDevice(const FalconSettings& settings, const DeviceLimits& limits, FalconHardware configured);
  ~FalconDevice() override;  ///< stops the exchange thread; zero torque, LEDs off

  /// From here on exchanges run on the device's own thread; sense() takes the newest status. priority > 0:
  /// the thread asks for SCHED_FIFO at it (the loop's realtime_priority), logging a warning if refused.
  void start_pipeline(int priority = 0);
  /// Stops the exchange thread (the destructor does too): exchange_latency() and report() may be read then.
  void stop_pipeline() noexcept;
  [[nodiscard]] bool pipelined() const { return io_.joinable(); }

  [[nodiscard]] std::string name() const override { return "falcon"; }
  [[nodiscard]] DeviceLimits limits() const override { return limits_; }
  /// Pipelined: the newest status the exchange thread has, its age in HandleState::age_s.
  void sense() override;
  [[nodiscard]] HandleState read() const override { return handle_; }
  /// Pipelined: hands the command for `force` to the exchange thread (zero torque if the status is older
  /// than max_status_age_ms). Otherwise: one exchange.
  void render(const Vec3& force, double dt) override;
  [[nodiscard]] Fault fault() const override {
    return {fault_.empty() ? FaultKind::kNone : FaultKind::kLost, fault_.c_str()};
  }
  [[nodiscard]] bool finished() const override { return finish_pressed_; }
  /// The loop has ended: the exchange thread stops and a zero goes out now (the firmware holds the last
  /// motor words until the next packet, which would otherwise be the destructor's, after the summary).
  void deactivate() override;

  [[nodiscard]] const Status& status() const { return status_; }
  /// The command the last render() made (pipelined: the one it handed to the exchange thread).
  [[nodiscard]] const Command& last_command() const { return last_command_; }
  /// Pipelined with a priority: whether the exchange thread got SCHED_FIFO (false until it has tried).
  [[nodiscard]] bool exchange_priority_applied() const { return io_priority_applied_.load(); }
  [[nodiscard]] std::uint64_t corrupt_packets() const {
    return counts_.corrupt.load(std::memory_order_relaxed);
  }
  [[nodiscard]] FalconCounters counters() const;
  /// [ns] each exchange's round trip (pipelined: read it once the device is stopped or destroyed).
  [[nodiscard]] const LatencyHistogram& exchange_latency() const { return latency_; }
  /// [ns] pipelined: each tick's age of the status it rendered from.
  [[nodiscard]] const LatencyHistogram& status_age() const { return status_age_; }
  [[nodiscard]] std::uint64_t saturations() const { return saturations_; }
  /// The one-line report of what the device did (logged when it closes).
  [[nodiscard]] std::string report() const;

 private:
  /// Counters the exchanging thread writes and any thread reads.
  struct AtomicCounts {
    std::atomic<std::uint64_t> exchanges{0}, statuses{0}, corrupt{0}, skipped{0}, irregular{0}, nibbles{0},
        info{0}, byte14{0}, first_ns{0}, last_ns{0};
    std::atomic<std::uint8_t> last_byte14{'A'};
  };
  /// What the exchange thread hands the loop.
  struct StatusSample {
    Status status;
    std::uint64_t arrived_ns = 0;  // monotonic
  };
  /// Sends `c`, waits for an answer: the newest status it brought, or none in time.
  std::optional<Status> exchange(const Command& c);
  void count(const Status& s);
  void exchange_loop();
  void take_priority();
  [[nodiscard]] Command command_for(const Vec3& force, bool fresh);
  void update_handle(double dt);
  void settle(double dt);
  /// The fault state: the Falcon lost (every fault of its is), `detail` saying how.
  void fail(const std::string& detail);
  [[nodiscard]] std::uint8_t leds() const;

  FalconSettings settings_;
  DeviceLimits limits_;
  FalconKinematics kinematics_;
  std::unique_ptr<FtdiLink> link_;
  PacketStream<Status> stream_{&decode_status};
  Status status_;
  HandleState handle_;
  Vec3 absolute_;         // the handle in the mechanism's frame (the forward kinematics' next guess)
  bool settled_ = false;  // homed, then held still: see settle()
  Vec3 still_at_ = Vec3::Zero();
  double still_for_s_ = -1;  // [s] held within reach of still_at_ (−1: not yet watched)
  bool finish_pressed_ = false;
  bool was_homed_ = false;
  int unanswered_ = 0;
  std::uint64_t last_answer_ns_ = 0;
  std::string fault_;
  LatencyHistogram latency_;  // written by whichever thread exchanges
  AtomicCounts counts_;
  std::uint64_t saturations_ = 0, homing_losses_ = 0, stale_ticks_ = 0;
  // The pipeline (docs/DEVICES.md, "Rate"): the loop publishes commands, the thread statuses.
  std::thread io_;
  std::atomic<bool> io_stop_{false};
  std::atomic<bool> io_failed_{false};  // io_fault_ is written before it is set
  std::string io_fault_;
  struct CommandSample {
    Command command;
    std::uint64_t issued_ns = 0;  // monotonic: when the loop rendered it
  };
  LatestValue<CommandSample> commands_;
  LatestValue<StatusSample> samples_;
  std::uint64_t sampled_ns_ = 0;  // the arrival of the status sense() took last
  std::uint64_t age_ns_ = 0;      // its age when sampled
  LatencyHistogram status_age_;
  Command last_command_;
  int io_priority_ = 0;
  std::atomic<bool> io_priority_applied_{false};
};

}  // namespace forcelink::master::falcon
