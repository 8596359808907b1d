#pragma once
// When the loader checks the file a path key names (v.path's last argument; common/config/loader.hpp).

namespace forcelink::config {

/// Most files a config names are read by the program as it starts (a task, an operator, a certificate), so
/// the loader checks them at load, naming the config's file, line and key, before any connection; a device's
/// file (the Falcon's firmware) is the device's to check when it is configured, as a config names it before
/// the file is there (docs/DEVICES.md).
enum class FileCheck { kAtLoad, kByTheDevice };

}  // namespace forcelink::config
