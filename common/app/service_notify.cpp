#include "common/app/service_notify.hpp"

#include <cstdlib>

#include <systemd/sd-daemon.h>

namespace forcelink::app {
namespace {
/// Only a process systemd started with a notification socket sends anything (sd_notify also checks, but
/// says nothing of why it did not send).
bool under_systemd_notify() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  return socket != nullptr && *socket != '\0';
}
}  // namespace

bool notify_ready(const std::string& status) {
  if (!under_systemd_notify()) return false;
  const std::string message = "READY=1\nSTATUS=" + status;
  return sd_notify(0, message.c_str()) > 0;
}

void notify_stopping() {
  if (under_systemd_notify()) sd_notify(0, "STOPPING=1");
}

}  // namespace forcelink::app
