#pragma once
// The command line of every forcelink program parsed the one way: --help and --version exit 0, and every
// usage error (an unknown flag, a value CLI11 cannot convert, one its check refuses such as --duration 1e300
// or nan) exits 2, as a configuration error does (common/app/cli.hpp), not with CLI11's own codes (101–114),
// which a systemd unit's RestartPreventExitStatus and a script would have to list one by one.
#include <CLI/CLI.hpp>

#include "common/app/cli.hpp"

namespace forcelink {

/// -1: parsed, go on; otherwise the exit code, after CLI11 printed the help, the version or the error.
inline int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : static_cast<int>(ProcessExit::kConfig);
  }
}

}  // namespace forcelink
