#pragma once
// Files of the source tree, for tests that read the shipped configs and docs (ctest sets
// FORCELINK_SOURCE_DIR; the tests that need it assert it is set).
#include <cstdlib>
#include <string>

namespace forcelink::testing {

inline std::string source_file(const std::string& relative) {
  const char* root = std::getenv("FORCELINK_SOURCE_DIR");
  return std::string(root ? root : ".") + "/" + relative;
}

}  // namespace forcelink::testing
