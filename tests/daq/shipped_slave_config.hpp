#pragma once
// The shipped analog slave config with its amplifier's enable wired, for the tests that run forcelink-slave
// on a simulated board as a process.
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include "support/source_dir.hpp"
#include "support/temp_files.hpp"

namespace forcelink::testing {

/// configs/slave-analog-arm.yaml with `amplifier_enable` set to `line` (a YAML flow map), in a temporary file
/// named `name`; its path.
inline std::string slave_config_with_enable(const std::string& line, const std::string& name) {
  std::ifstream in(source_file("configs/slave-analog-arm.yaml"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return temp_text(name,
                   std::regex_replace(text, std::regex("amplifier_enable: \\{subdevice: -1, channel: -1\\}"),
                                      "amplifier_enable: " + line));
}

}  // namespace forcelink::testing
