#include "common/app/source_dir.hpp"

#include <filesystem>
#include <system_error>

namespace forcelink::app {

std::optional<std::string> installed_data_dir() {
  std::error_code ec;
  const auto bin = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
  if (ec || bin.filename() != "bin") return std::nullopt;
  const auto data = bin.parent_path() / "share" / "forcelink";
  if (!std::filesystem::is_directory(data, ec)) return std::nullopt;
  return data.string();
}

std::string shared_path(const std::string& in_checkout, const std::string& installed) {
  if (const auto data = installed_data_dir()) return *data + "/" + installed;
  return std::string(kSourceDir) + "/" + in_checkout;
}

}  // namespace forcelink::app
