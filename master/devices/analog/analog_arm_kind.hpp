#pragma once
// The master's analog arm row in the device registry (device.kind: analog_arm) takes its factory from here. A
// program that drives the arm links forcelink_master_analog_arm (and through it comedilib) and calls
// provide_analog_arm_kind() first thing in main; every other program still loads and prints the arm's
// config, but cannot open its board (docs/ARCHITECTURE.md).
namespace forcelink::master {

void provide_analog_arm_kind();

}  // namespace forcelink::master
