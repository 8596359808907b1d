#include "master/device_factory.hpp"

#include "common/config/loader.hpp"
#include "master/recorded_trajectory.hpp"
#include "master/scripted_operator.hpp"

namespace forcelink::master {

TaskConfig load_task(const MasterConfig& config) {
  return config::load_or_default<TaskConfig>(config.task_file);
}

std::unique_ptr<Device> make_device(const MasterConfig& config, const protocol::Welcome& welcome, double dt) {
  const DeviceConfig& d = config.device;
  const DeviceLimits limits{d.max_force_n, d.workspace_half_m};
  if (d.kind == "recorded_trajectory") {
    if (d.trajectory_csv.empty())
      throw ConfigError("device.trajectory_csv: a recorded_trajectory device needs a CSV file");
    return std::make_unique<RecordedTrajectory>(d.trajectory_csv, limits);
  }
  if (d.kind == "arm1dof") return std::make_unique<ArmDevice>(d.arm, d.torque, limits);
  const auto op = config::load_or_default<OperatorParams>(d.operator_file);
  return std::make_unique<ScriptedOperator>(op, load_task(config), config.mapping,
                                            SlaveModel::from_welcome(welcome), limits, dt);
}

}  // namespace forcelink::master
