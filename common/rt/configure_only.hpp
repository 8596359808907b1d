#pragma once
// The tag that asks a hardware component's constructor to stop after configuring (docs/ARCHITECTURE.md,
// "Hardware lifecycle"): files, permissions and the device checked and opened, nothing enabled; activate()
// follows when its owner is ready. Without it, the constructor configures and activates (tools, tests).

namespace forcelink {

struct ConfigureOnly {};

}  // namespace forcelink
