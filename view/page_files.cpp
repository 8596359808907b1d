#include "view/page_files.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <utility>

namespace forcelink::view {

namespace {
struct Allowed {
  std::string_view target;
  bool three;  ///< in three.js's build folder, not the page's
  std::string_view file;
};
// view/web/index.html loads view.css and view.js; view.js imports /three/three.module.js, which imports
// ./three.core.js.
constexpr std::array<Allowed, 6> kAllowed{{{"/", false, "index.html"},
                                           {"/index.html", false, "index.html"},
                                           {"/view.js", false, "view.js"},
                                           {"/view.css", false, "view.css"},
                                           {"/three/three.module.js", true, "three.module.js"},
                                           {"/three/three.core.js", true, "three.core.js"}}};

const char* content_type(const std::filesystem::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js") return "text/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  return "application/octet-stream";
}
}  // namespace

std::filesystem::path PageFiles::resolve(std::string_view target) const {
  namespace fs = std::filesystem;
  target = target.substr(0, target.find('?'));
  const auto allowed = std::find_if(kAllowed.begin(), kAllowed.end(),
                                    [&](const Allowed& a) { return a.target == target; });
  if (allowed == kAllowed.end()) return {};
  std::error_code ec;
  const fs::path base = fs::canonical(allowed->three ? three_dir_ : web_root_, ec);
  if (ec) return {};
  const fs::path file = fs::weakly_canonical(base / allowed->file, ec);
  if (ec || !fs::is_regular_file(file, ec)) return {};
  // A symbolic link out of the folder is outside it too.
  const auto [b, f] = std::mismatch(base.begin(), base.end(), file.begin(), file.end());
  if (b != base.end()) return {};
  return file;
}

const PageFile* PageFiles::find(std::string_view target) {
  const std::filesystem::path file = resolve(target);
  if (file.empty()) return nullptr;
  if (const auto it = cache_.find(file); it != cache_.end()) return &it->second;
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec || size > kMaxPageFileBytes) return nullptr;
  std::ifstream in(file, std::ios::binary);
  auto body = std::make_shared<std::string>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) return nullptr;
  return &cache_.emplace(file, PageFile{std::move(body), content_type(file)}).first->second;
}

}  // namespace forcelink::view
