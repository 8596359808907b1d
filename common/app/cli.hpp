#pragma once
// What every forcelink program does the same way around its command line: logging set-up, the version line,
// and turning exceptions into exit codes (2 for a configuration error, 3 for a device that cannot be used, 1
// for anything else). A systemd unit does not restart a daemon that exited 2 or 3 (RestartPreventExitStatus,
// packaging/systemd/): the same config or the same missing hardware would fail again.
#include <functional>
#include <string>

namespace forcelink {

/// The process's exit codes for what ended it before or outside a trial.
enum class ProcessExit : int {
  kSuccess = 0,
  kFailure = 1,  ///< anything else: a network failure, a broken peer, a bug
  kConfig = 2,   ///< a ConfigError: the file or an option is wrong (and what --check found wrong)
  kDevice = 3,   ///< a DeviceError: the board or the Falcon cannot be found, opened or set up
};

/// Sets spdlog's level ("debug", "info", "warn", "error") and a pattern naming the program. When stderr is
/// the journal's stream (a systemd unit), each line starts with its syslog priority ("<3>" for an error) and
/// leaves the time to the journal.
void setup_logging(const std::string& program, const std::string& level);

/// True when stderr is the journal's stream (JOURNAL_STREAM names stderr's device and inode).
bool stderr_is_journal();

/// Runs body(); a ConfigError prints "PROGRAM: error: ..." and returns 2, a DeviceError returns 3, any other
/// exception returns 1.
int run_main(const std::string& program, const std::function<int()>& body);

}  // namespace forcelink
