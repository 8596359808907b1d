#pragma once
// The slave's dynamics behind one interface: a pure stepper, state = step(demand, dt). No clock, no socket,
// no thread, no allocation per step — the server's real-time loop, its lockstep sessions and the in-process
// link all drive the same object. Every environment is one of two kinds of it: a model
// (slave/model_environment.hpp: copied for each independent session) or hardware
// (slave/hardware_environment.hpp: one physical thing, with a lifecycle, a fault state and a lease).
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/config/numbers.hpp"
#include "common/types.hpp"

namespace forcelink::slave {

/// What the slave reports each tick. Sign convention (docs/MODELS.md): env_force is F_e of seed 000, the
/// force the slave exerts on its environment; the environment pushes the slave with −F_e.
struct EnvState {
  Vec3 position = Vec3::Zero();   ///< [m] (1-DOF arm: x is the angle [rad])
  Vec3 velocity = Vec3::Zero();   ///< [m/s] (arm: [rad/s])
  Vec3 env_force = Vec3::Zero();  ///< F_e [N] (arm: x is the wall torque [N·m])
  bool in_contact = false;
  double depth = 0.0;  ///< [m] penetration below the surface (arm: [rad] past the wall), ≥ 0
  /// Which of several obstacles, and where (the 3-DOF arm's deepest contact) [m]; −1: one surface, or none.
  int contact_obstacle = -1;
  Vec3 contact_point = Vec3::Zero();
};

using ParameterList = config::NamedValues;

class Environment {
 public:
  virtual ~Environment() = default;
  /// The start of a tick of dt [s], before the demand is computed from state(): hardware reads its sensors
  /// here, so that the tick's demand comes from the state just read and goes out within the same tick
  /// (docs/MODELS.md, "The loop's delay"). A model does nothing: its state is already the tick's.
  virtual void sense(double /*dt*/) noexcept {}
  /// Advances the model by dt [s] under the demand F_s (held constant over dt); hardware writes F_s, which it
  /// holds until the next tick's step.
  virtual const EnvState& step(const Vec3& demand, double dt) noexcept = 0;
  [[nodiscard]] virtual const EnvState& state() const noexcept = 0;
  [[nodiscard]] virtual std::string name() const = 0;
  /// Name → SI value of every model parameter, as sent in Welcome.
  [[nodiscard]] virtual ParameterList parameters() const = 0;
};

}  // namespace forcelink::slave
