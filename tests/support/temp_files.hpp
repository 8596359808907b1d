#pragma once
// Temporary files for tests, named after the test program's pid and removed when it exits.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace forcelink::testing {

/// The temporary files of this test program, removed when it exits (logs and recordings a test printed
/// on failure have been shown by then).
class TemporaryFiles {
 public:
  ~TemporaryFiles() {
    std::error_code ignored;
    for (const auto& p : paths_) std::filesystem::remove(p, ignored);
  }
  const std::string& add(std::string path) {
    paths_.push_back(std::move(path));
    return paths_.back();
  }

 private:
  std::vector<std::string> paths_;
};

inline std::string temp_file(const std::string& name) {
  static TemporaryFiles files;
  return files.add(
      (std::filesystem::temp_directory_path() / ("forcelink_" + std::to_string(::getpid()) + "_" + name))
          .string());
}

}  // namespace forcelink::testing
