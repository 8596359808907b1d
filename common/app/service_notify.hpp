#pragma once
// What a daemon tells systemd when a unit of Type=notify runs it (packaging/systemd/, docs/INSTALL.md): that
// it is ready — listening — so that `systemctl start` returns then and units ordered after it find the port
// open; and that it is stopping. Outside systemd (no NOTIFY_SOCKET) nothing is sent.
#include <string>

namespace forcelink::app {

/// READY=1 with a STATUS line (what `systemctl status` shows). True when systemd was told.
bool notify_ready(const std::string& status);

/// STOPPING=1: the clean shutdown has begun (the hardware is being made safe).
void notify_stopping();

}  // namespace forcelink::app
