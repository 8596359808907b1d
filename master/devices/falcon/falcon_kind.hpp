#pragma once
// The Falcon's row in the master's device registry (device.kind: falcon) takes its factory from here. A
// program that drives a Falcon links forcelink_falcon and calls provide_falcon_kind() first thing in main;
// every other program still loads and prints a Falcon's config, but cannot open one (docs/ARCHITECTURE.md).
namespace forcelink::master {

void provide_falcon_kind();

}  // namespace forcelink::master
