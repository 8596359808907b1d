#pragma once
// The Novint Falcon as the master's device (device.kind: falcon; docs/DEVICES.md). Each tick render()
// makes one exchange with the firmware: the motor commands for the force out, the encoder counts,
// buttons and homing state in; read() gives the handle that answer put it at. The device is not ready,
// and renders nothing, until the three legs are homed (LED red) and the handle has then been held still
// (LED blue, as while a configured enable button is not held). Zero torque at start, when not ready, on
// any USB error and on exit.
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
  int finish_button = -1;     ///< −1: none; 0–3: the grip button that ends the trial (task finished)
  int reply_timeout_ms = 3;   ///< how long an exchange waits for the firmware's answer
  int lost_after_ms = 100;    ///< silence that means the firmware is gone (a USB error is at once)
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
    v.integer("finish_button", finish_button, -1, 3,
              "grip button that ends the trial as finished (-1: none)");
    v.require(finish_button >= 0 && finish_button == enable_button ? "must differ from enable_button" : "",
              "finish_button");
    v.integer("reply_timeout_ms", reply_timeout_ms, 1, 100, "wait for the firmware's answer [ms]");
    v.integer("lost_after_ms", lost_after_ms, 1, 10000,
              "firmware silence that means the device is lost [ms] (a USB error: at once)");
    v.section("geometry", geometry, "the mechanism's dimensions (docs/DEVICES.md)");
    v.section("motors", motors, "encoders, drums and motor commands (docs/DEVICES.md)");
  }
};

/// With a finish button it is also the trial's scenario: the operator presses it when the task is done.
class FalconDevice final : public Device, public Scenario {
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
  [[nodiscard]] bool finished() const override { return finish_pressed_; }

  [[nodiscard]] const Status& status() const { return status_; }
  [[nodiscard]] std::uint64_t corrupt_packets() const { return stream_.corrupt(); }
  [[nodiscard]] const LatencyHistogram& exchange_latency() const { return latency_; }
  [[nodiscard]] std::uint64_t saturations() const { return saturations_; }

 private:
  /// Sends `c`, waits for an answer; false when none came in time.
  bool exchange(const Command& c);
  void update_handle(double dt);
  void settle(double dt);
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
  int unanswered_ = 0;
  std::uint64_t last_answer_ns_ = 0;
  std::string fault_;
  LatencyHistogram latency_;
  std::uint64_t exchanges_ = 0;
  std::uint64_t saturations_ = 0;
};

}  // namespace forcelink::master::falcon
