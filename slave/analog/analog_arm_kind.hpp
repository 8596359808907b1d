#pragma once
// The slave's analog arm row in the environment registry (environment.model: analog_arm) takes its factory
// from here. A program that drives the arm links forcelink_slave_analog_arm (and through it comedilib) and
// calls provide_analog_arm_kind() first thing in main; every other program still loads, prints and describes
// the arm's config (its Welcome's parameters need no board), but cannot open it (docs/ARCHITECTURE.md).
namespace forcelink::slave {

void provide_analog_arm_kind();

}  // namespace forcelink::slave
