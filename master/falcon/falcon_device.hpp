#pragma once
// The Novint Falcon as the master's device (device.kind: falcon; docs/DEVICES.md). Each tick render()
// makes one exchange with the firmware: the motor commands for the force out, the encoder counts,
// buttons and homing state in; read() gives the handle that answer put it at. Until the three legs are
// homed (LED red) the device is not ready and renders nothing; an enable button, if configured, must be
// held too (LED blue while it is not). Zero torque at start, when not ready, on any USB error and on exit.
#include <memory>
#include <string>

#include "common/rt/latency_histogram.hpp"
#include "master/devices.hpp"
#include "master/falcon/falcon_kinematics.hpp"
#include "master/falcon/falcon_motors.hpp"
#include "master/falcon/falcon_packet.hpp"
#include "master/falcon/ftdi_link.hpp"

namespace forcelink::master::falcon {

struct FalconSettings {
  int device_index = 0;       ///< which Falcon, in bus order (--list-devices)
  std::string serial;         ///< or: the one with this serial number
  std::string firmware_file;  ///< loaded when the Falcon has no firmware running
  int enable_button = -1;     ///< −1: none; 0–3: the grip button that must be held to engage
  int reply_timeout_ms = 3;   ///< how long an exchange waits for the firmware's answer
  int lost_after = 5;         ///< unanswered exchanges in a row that mean the device is gone
  FalconGeometry geometry;
  FalconMotors motors;

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.integer("device_index", device_index, 0, 63,
              "which Falcon, in bus order (forcelink-master --list-devices)");
    v.text("serial", serial, "the Falcon with this serial number (instead of device_index)");
    v.path("firmware_file", firmware_file,
           "firmware image to load when none runs (not shipped: docs/DEVICES.md)");
    v.integer("enable_button", enable_button, -1, 3,
              "grip button to hold for the master to engage (-1: none)");
    v.integer("reply_timeout_ms", reply_timeout_ms, 1, 100, "wait for the firmware's answer [ms]");
    v.integer("lost_after", lost_after, 1, 1000,
              "unanswered exchanges in a row that mean the device is lost");
    v.section("geometry", geometry, "the mechanism's dimensions (docs/DEVICES.md)");
    v.section("motors", motors, "encoders, drums and motor commands (docs/DEVICES.md)");
  }
};

class FalconDevice final : public Device {
 public:
  static Rig rig(const FalconSettings& settings, const DeviceContext& context);

  /// Opens, loads the firmware if none runs, and makes the first (zero) exchange; throws DeviceError.
  FalconDevice(const FalconSettings& settings, const DeviceLimits& limits);
  ~FalconDevice() override;  ///< zero torque, LEDs off

  [[nodiscard]] std::string name() const override { return "falcon"; }
  [[nodiscard]] DeviceLimits limits() const override { return limits_; }
  [[nodiscard]] HandleState read() const override { return handle_; }
  void render(const Vec3& force, double dt) override;
  [[nodiscard]] const char* fault() const override { return fault_.empty() ? nullptr : fault_.c_str(); }

  [[nodiscard]] const Status& status() const { return status_; }
  [[nodiscard]] std::uint64_t corrupt_packets() const { return stream_.corrupt(); }
  [[nodiscard]] const LatencyHistogram& exchange_latency() const { return latency_; }
  [[nodiscard]] std::uint64_t saturations() const { return saturations_; }

 private:
  /// Sends `c`, waits for an answer; false when none came in time.
  bool exchange(const Command& c);
  void update_handle();
  [[nodiscard]] std::uint8_t leds() const;

  FalconSettings settings_;
  DeviceLimits limits_;
  FalconKinematics kinematics_;
  std::unique_ptr<FtdiLink> link_;
  PacketStream<Status> stream_{&decode_status};
  Status status_;
  HandleState handle_;
  Vec3 absolute_;  // the handle in the mechanism's frame (the forward kinematics' next guess)
  bool homed_logged_ = false;
  int unanswered_ = 0;
  std::string fault_;
  LatencyHistogram latency_;
  std::uint64_t exchanges_ = 0;
  std::uint64_t saturations_ = 0;
};

}  // namespace forcelink::master::falcon
