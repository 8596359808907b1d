#pragma once
// A haptic device as the master sees it — read the handle, render a force — and, apart from it, what may
// drive it. A Device is what hardware can do (the Novint Falcon over USB, the ±10 V arm over Comedi, or a
// simulation of one); a Scenario is what a person would otherwise do: the scripted operator, a recorded
// trajectory, a torque profile — it watches the slave and says when the trial is over. A device held by a
// person has no scenario: its trial ends on --duration or a signal.
//
// Hardware has a lifecycle (ros2_control's hardware components; docs/ARCHITECTURE.md, "Hardware
// lifecycle"): a kind is *configured* from its parameters before any network step (ConfiguredDevice: files,
// permissions and the device's presence checked), *activated* once the slave's Welcome is known (the Rig:
// firmware loaded, homing started), *deactivated* when the trial's loop ends (Device::deactivate, zero
// force), and *faulted* when it fails while active (Device::fault). A simulated device's configure and
// activate are trivial: it is built at activation.
#include <cstdint>
#include <memory>
#include <string>

#include "common/rt/fault.hpp"
#include "common/trial/trial_row.hpp"
#include "common/types.hpp"
#include "master/devices/scenario_end.hpp"
#include "protocol/messages.hpp"

namespace forcelink::master {

/// What the hardware can do: part of the device's description, so mappings and saturation use it.
struct DeviceLimits {
  double max_force_n = 9.0;        ///< [N] largest force it renders (arm: [N·m]); the Falcon's is about 9 N
  double workspace_half_m = 0.05;  ///< [m] half the side of its workspace cube (Falcon: about 0.1 m a side)
};

struct HandleState {
  Vec3 position = Vec3::Zero();  ///< [m] from the workspace centre (arm: x is the angle [rad])
  Vec3 velocity =
      Vec3::Zero();  ///< [m/s] valid only when velocity_measured (the Falcon gives positions only)
  bool velocity_measured = false;
  /// The device may be engaged: a Falcon is homed and, if it has an enable button, the button is held.
  /// While false the controller stays disabled: zero demand, zero force.
  bool ready = true;
  std::uint8_t buttons = 0;  ///< grip buttons held, a bit each (Falcon: up to four)
  /// [s] how old the measurement is when the tick reads it (a device whose I/O runs on its own thread, the
  /// Falcon in real time); −1: not measured (simulated devices, a device read in the tick itself).
  double age_s = -1;
};

class Device {
 public:
  virtual ~Device() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual DeviceLimits limits() const = 0;
  /// The start of a tick, before read(): the device takes this tick's measurement — the ±10 V arm reads its
  /// sensors apart from its command, the Falcon takes the newest status its exchange thread has — so that the
  /// tick's force comes from the state just taken. Others do nothing: their read() is the last exchange's.
  virtual void sense() {}
  [[nodiscard]] virtual HandleState read() const = 0;
  /// Renders `force` [N] on the handle for the next dt [s] (a simulated device advances its dynamics).
  virtual void render(const Vec3& force, double dt) = 0;
  /// The fault state: why the device can no longer be used (unplugged, a USB error, a broken wire), or
  /// none. A faulted device renders nothing more, and the trial ends with this as its reason.
  [[nodiscard]] virtual Fault fault() const { return {}; }
  /// Deactivate: the trial's loop has ended, nothing more will be rendered. A device whose output holds the
  /// last value rendered (the ±10 V arm's converter, the Falcon's motor words) commands zero now rather than
  /// when it is closed; others do nothing.
  virtual void deactivate() {}
};

class Scenario {
 public:
  virtual ~Scenario() = default;
  /// What the operator sees of the slave this tick (the screen of seed 000's setup).
  virtual void observe(const protocol::EnvFeedback& /*feedback*/, double /*t*/) {}
  /// True when the script is over (the operator finished, the trajectory ended).
  [[nodiscard]] virtual bool finished() const = 0;
  /// How the script ended, once finished().
  [[nodiscard]] virtual ScenarioEnd end_reason() const { return ScenarioOutcome::kTaskFinished; }
};

/// A device and what drives it (null for a device a person holds).
struct Rig {
  std::shared_ptr<Device> device;
  std::shared_ptr<Scenario> scenario;
};

struct DeviceContext;

/// A device kind once configured, before any network step. Activation makes the Rig for the slave the
/// Welcome describes; it is called once, on the thread that runs the trial, and may take over what
/// configuring opened (a USB handle, a board). Throws ConfigError / DeviceError.
class ConfiguredDevice {
 public:
  virtual ~ConfiguredDevice() = default;
  [[nodiscard]] virtual Rig activate(const DeviceContext& context) = 0;
};

/// A simulated device that is its own scenario (the scripted operator, a recorded trajectory).
template <class T, class... Args>
Rig simulated_rig(Args&&... args) {
  auto both = std::make_shared<T>(std::forward<Args>(args)...);
  return {both, both};
}

}  // namespace forcelink::master
