#include "master/devices/falcon/falcon_kind.hpp"

#include "master/devices/falcon/falcon_device.hpp"

namespace forcelink::master {

void provide_falcon_kind() {
  DeviceFactorySlot<falcon::FalconSettings>::fill(&falcon::FalconDevice::configure);
}

}  // namespace forcelink::master
