#pragma once
// What a device doing seed 001's reach task checks before its trial — the slave's arm in the frame it needs,
// a task with targets — and how its script ends. Shared by the devices that do the task (the simulated
// 3-DOF arm, the Falcon) and the reach operator, so that no device includes an operator model.
#include <string>

#include "common/model/reach_plan.hpp"
#include "common/model/task.hpp"
#include "master/devices/scenario_end.hpp"
#include "protocol/messages.hpp"

namespace forcelink::master {

/// Throws ConfigError naming `who` unless the Welcome is the manipulator3's in the frame asked for.
void require_arm_frame(const protocol::Welcome& welcome, bool cartesian, const std::string& who);
/// Throws ConfigError naming `who` unless the task has targets.
void require_targets(const TaskConfig& task, const std::string& who);
/// The end reason of a reach script: the task finished, some targets given up, or the time limit.
ScenarioEnd reach_end_reason(const ReachPlan& plan);

}  // namespace forcelink::master
