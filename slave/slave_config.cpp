#include "slave/slave_config.hpp"

#include "slave/arm1dof.hpp"

namespace forcelink::slave {

std::unique_ptr<Environment> make_environment(const EnvironmentConfig& c) {
  if (c.model == "arm1dof") return std::make_unique<Arm1Dof>(c.arm1dof);
  return std::make_unique<ScalpelSkin>(c.scalpel_skin);
}

}  // namespace forcelink::slave
