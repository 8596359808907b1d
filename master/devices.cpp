#include "master/devices.hpp"

#include "master/analog_arm_device.hpp"
#include "master/arm_device.hpp"
#include "master/falcon/falcon_device.hpp"
#include "master/manipulator3_device.hpp"
#include "master/reach_operator.hpp"
#include "master/recorded_trajectory.hpp"
#include "master/scripted_operator.hpp"

namespace forcelink::master {

config::Registry<ConfiguredDevicePtr, DeviceSetup>& DeviceKinds::registry() {
  static config::Registry<ConfiguredDevicePtr, DeviceSetup> kinds({
      device_kind("scripted_operator", "a simulated person doing the scalpel task (docs/OPERATOR_MODEL.md)",
                  &ScriptedOperator::rig),
      device_kind("recorded_trajectory", "a handle trajectory replayed from a CSV file, open loop",
                  &RecordedTrajectory::rig),
      device_kind("arm1dof", "seed 001's 1-DOF master arm under a torque profile", &ArmDevice::rig),
      hardware_device_kind("falcon", "a Novint Falcon over USB (docs/DEVICES.md)",
                           &falcon::FalconDevice::configure),
      device_kind("manipulator3", "seed 001's 3-DOF master arm, a scripted hand reaching targets at its tip",
                  &Manipulator3Device::rig),
      device_kind(
          "reach_operator",
          "a simulated person reaching targets with a Cartesian handle coupled to the 3-DOF arm's tip",
          &ReachOperator::rig),
      hardware_device_kind("analog_arm", "seed 001's 1-DOF master arm on a +-10 V board (docs/DEVICES.md)",
                           &AnalogArmDevice::configure),
  });
  return kinds;
}

}  // namespace forcelink::master
