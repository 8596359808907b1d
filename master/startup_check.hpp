#pragma once
// forcelink-master --check: the config as the master would run it, checked without running a trial and
// without taking the device (docs/INSTALL.md): the task, where the slave is, the certificates, the device.
#include <string>

namespace forcelink::master {

/// Loads the config at `config_path` (`slave`: --slave's override, or empty), prints each finding and what
/// would run. Returns 0 when the master would start, 2 when not. The slave itself is not contacted.
int check_start(const std::string& config_path, const std::string& slave);

}  // namespace forcelink::master
