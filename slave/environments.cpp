#include "slave/environments.hpp"

#include "slave/analog/analog_arm.hpp"
#include "slave/arm1dof.hpp"
#include "slave/manipulator3.hpp"
#include "slave/scalpel_skin.hpp"

namespace forcelink::slave {

config::Registry<EnvironmentKinds::Product, EnvironmentContext>& EnvironmentKinds::registry() {
  static config::Registry<Product, Context> kinds({
      environment_kind<ScalpelSkin, ScalpelSkinParams>("scalpel_skin",
                                                       "flying scalpel against skin (seed 000)"),
      environment_kind<Arm1Dof, RotaryArmParams>("arm1dof", "1-DOF slave arm against a wall (seed 001)"),
      hardware_environment_kind<AnalogArm, AnalogArmParams>(
          "analog_arm", "seed 001's real 1-DOF slave arm on a +-10 V board (docs/DEVICES.md)",
          "forcelink_slave_analog_arm"),
      environment_kind<Manipulator3Environment, Manipulator3EnvParams>(
          "manipulator3", "seed 001's 3-DOF manipulator among obstacles it does not know (docs/MODELS.md)"),
  });
  return kinds;
}

}  // namespace forcelink::slave
