#include "master/devices/devices.hpp"

#include "master/devices/analog/analog_arm_device.hpp"
#include "master/devices/falcon/falcon_device.hpp"
#include "master/devices/sim/arm_device.hpp"
#include "master/devices/sim/manipulator3_device.hpp"
#include "master/operators/reach_operator.hpp"
#include "master/operators/recorded_trajectory.hpp"
#include "master/operators/scripted_operator.hpp"

namespace forcelink::master {

config::Registry<ConfiguredDevicePtr, DeviceSetup>& DeviceKinds::registry() {
  static config::Registry<ConfiguredDevicePtr, DeviceSetup> kinds({
      device_kind("scripted_operator", "a simulated person doing the scalpel task (docs/OPERATOR_MODEL.md)",
                  &ScriptedOperator::rig),
      device_kind("recorded_trajectory", "a handle trajectory replayed from a CSV file, open loop",
                  &RecordedTrajectory::rig),
      device_kind("arm1dof", "seed 001's 1-DOF master arm under a torque profile", &ArmDevice::rig),
      hardware_device_kind<falcon::FalconSettings>("falcon", "a Novint Falcon over USB (docs/DEVICES.md)",
                                                   "forcelink_falcon"),
      device_kind("manipulator3", "seed 001's 3-DOF master arm, a scripted hand reaching targets at its tip",
                  &Manipulator3Device::rig),
      device_kind(
          "reach_operator",
          "a simulated person reaching targets with a Cartesian handle coupled to the 3-DOF arm's tip",
          &ReachOperator::rig),
      hardware_device_kind<AnalogArmSettings>(
          "analog_arm", "seed 001's 1-DOF master arm on a +-10 V board (docs/DEVICES.md)",
          "forcelink_master_analog_arm"),
  });
  return kinds;
}

}  // namespace forcelink::master
