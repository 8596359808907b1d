#pragma once
// A haptic device as the master controller sees it: read the handle, render a force. Each backend (scripted
// operator, recorded trajectory, simulated 1-DOF arm; later the Novint Falcon over USB and the ±10 V arm over
// Comedi) is one implementation. Simulated backends advance their own dynamics in render(); hardware
// backends write the force to the device.
#include <string>

#include "common/types.hpp"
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
};

class Device {
 public:
  virtual ~Device() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual DeviceLimits limits() const = 0;
  /// What the operator sees of the slave this tick (the screen of seed 000's setup); only models use it.
  virtual void observe(const protocol::EnvFeedback& /*feedback*/, double /*t*/) {}
  [[nodiscard]] virtual HandleState read() const = 0;
  /// Renders `force` [N] on the handle for the next dt [s].
  virtual void render(const Vec3& force, double dt) = 0;
  /// True when the device's script is over (the operator finished, the trajectory ended).
  [[nodiscard]] virtual bool finished() const { return false; }
  /// Why the script ended, once finished(): "task finished" unless the device says otherwise.
  [[nodiscard]] virtual const char* end_reason() const { return "task finished"; }
};

}  // namespace forcelink::master
