#pragma once
// The files forcelink-view serves: an allow-list of what the page loads, and nothing else — not the folder's
// package.json, not node_modules/ beyond three.js's two module files. Each is read once, on its first
// request, and then shared by every response, so a client that does not read its response holds a reference,
// not a copy.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>

namespace forcelink::view {

/// [bytes] The largest file served (three.core.js is about 1.4 MB).
inline constexpr std::uintmax_t kMaxPageFileBytes = 8 << 20;

struct PageFile {
  std::shared_ptr<const std::string> body;
  const char* content_type = "application/octet-stream";
};

class PageFiles {
 public:
  PageFiles(std::filesystem::path web_root, std::filesystem::path three_dir)
      : web_root_(std::move(web_root)), three_dir_(std::move(three_dir)) {}
  /// The file a request target names ("/", "/index.html", "/view.js", "/view.css", "/three/three.module.js",
  /// "/three/three.core.js"; a query is ignored); null when it is not one of them, or it is not a regular
  /// file inside its folder, or cannot be read.
  const PageFile* find(std::string_view target);
  /// Where that file is on disk (empty: not one of the page's files, or not inside its folder).
  [[nodiscard]] std::filesystem::path resolve(std::string_view target) const;

 private:
  std::filesystem::path web_root_, three_dir_;
  std::map<std::filesystem::path, PageFile> cache_;
};

}  // namespace forcelink::view
