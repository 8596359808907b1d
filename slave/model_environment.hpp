#pragma once
// A simulated environment (scalpel_skin, arm1dof, manipulator3): state only, so it can be copied — each
// independent lockstep session steps a fresh one, and a replay is reproducible bit for bit. It has nothing to
// configure, activate or make safe, and does not fault (a state that stops being finite is the core's
// finiteness guard's business, slave/slave_core.hpp).
#include <memory>

#include "slave/environment.hpp"

namespace forcelink::slave {

class ModelEnvironment : public Environment {
 public:
  /// A new instance of the same model, at its initial state.
  [[nodiscard]] virtual std::unique_ptr<Environment> fresh() const = 0;
};

}  // namespace forcelink::slave
