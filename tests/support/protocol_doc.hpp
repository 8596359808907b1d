#pragma once
// What docs/PROTOCOL.md says, for tests that hold the code to it (the run sets FORCELINK_SOURCE_DIR).
#include <fstream>
#include <string>
#include <vector>

#include "slave/slave_core.hpp"
#include "support/source_dir.hpp"

namespace forcelink::testing {

/// The names in the table rows "| `environment` | `name` | …" of docs/PROTOCOL.md, in order.
inline std::vector<std::string> documented_parameters(const std::string& environment) {
  std::ifstream in(source_file("docs/PROTOCOL.md"));
  const std::string prefix = "| `" + environment + "` | `";
  std::vector<std::string> names;
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0)
      names.push_back(line.substr(prefix.size(), line.find('`', prefix.size()) - prefix.size()));
  return names;
}

/// The names of the parameters a Welcome sends for `env`.
inline std::vector<std::string> welcome_parameter_names(const slave::Environment& env) {
  std::vector<std::string> names;
  for (const auto& [name, value] : slave::welcome_parameters(env, 9.0)) names.push_back(name);
  return names;
}

}  // namespace forcelink::testing
