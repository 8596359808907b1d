#pragma once
// What every forcelink program does the same way around its command line: logging set-up, the version line,
// and turning exceptions into exit codes (2 for a configuration error, 1 for anything else).
#include <functional>
#include <string>

namespace forcelink {

/// Sets spdlog's level ("debug", "info", "warn", "error") and a pattern naming the program.
void setup_logging(const std::string& program, const std::string& level);

/// Runs body(); a ConfigError prints "PROGRAM: error: ..." and returns 2, any other exception returns 1.
int run_main(const std::string& program, const std::function<int()>& body);

}  // namespace forcelink
