#include "slave/analog/analog_arm_kind.hpp"

#include "slave/analog/analog_arm.hpp"
#include "slave/environments.hpp"

namespace forcelink::slave {

void provide_analog_arm_kind() {
  EnvironmentFactorySlot<AnalogArmParams>::fill(
      [](const AnalogArmParams& p, const EnvironmentContext&) -> EnvironmentKinds::Product {
        return std::make_unique<AnalogArm>(p);
      });
}

}  // namespace forcelink::slave
