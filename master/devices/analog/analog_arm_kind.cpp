#include "master/devices/analog/analog_arm_kind.hpp"

#include "master/devices/analog/analog_arm_device.hpp"

namespace forcelink::master {

void provide_analog_arm_kind() {
  DeviceFactorySlot<AnalogArmSettings>::fill(&AnalogArmDevice::configure);
}

}  // namespace forcelink::master
