#include "master/devices/reach_task.hpp"

#include "common/error.hpp"
#include "common/model/environment_kind.hpp"
#include "master/devices/device.hpp"

namespace forcelink::master {

void require_arm_frame(const protocol::Welcome& w, bool cartesian, const std::string& who) {
  const EnvironmentOffers offers = environment_kind_of(w).offers(w.parameters);
  if (cartesian ? offers.cartesian_tip : offers.arm_joints) return;
  const char* wanted = cartesian ? "cartesian" : "joint";
  throw ConfigError(who + " needs the slave's manipulator3 in its " + wanted + " frame (environment." +
                    "manipulator3.frame: " + wanted + "); the slave runs " + w.environment_name +
                    (offers.cartesian_tip ? " (cartesian)"
                     : offers.arm_joints  ? " (joint)"
                                          : ""));
}

void require_targets(const TaskConfig& task, const std::string& who) {
  if (task.targets.empty())
    throw ConfigError(who +
                      " does the reach task: its task_file must list targets (configs/tasks/reach-*.yaml)");
}

ScenarioEnd reach_end_reason(const ReachPlan& plan) {
  if (!plan.done()) return ScenarioOutcome::kTaskTimeLimit;
  return plan.given_up() ? ScenarioOutcome::kTargetsGivenUp : ScenarioOutcome::kTaskFinished;
}

}  // namespace forcelink::master
