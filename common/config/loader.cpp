#include "common/config/loader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace forcelink::config {

std::string located(const std::string& file, int line0, std::string_view key, const std::string& what) {
  std::ostringstream s;
  s << file << ':' << (line0 >= 0 ? line0 + 1 : 0) << ": ";
  if (!key.empty()) s << "key '" << key << "': ";
  s << what;
  return s.str();
}

std::string key_location(const std::string& path, const std::string& dotted_key) {
  int line0 = -1;
  try {
    YAML::Node n = YAML::Load(read_config_text(path));
    for (std::size_t from = 0; n && n.IsMap();) {
      const std::size_t dot = dotted_key.find('.', from);
      n = n[dotted_key.substr(from, dot == std::string::npos ? std::string::npos : dot - from)];
      if (!n) break;
      if (dot == std::string::npos) {
        line0 = n.Mark().line;
        break;
      }
      from = dot + 1;
    }
  } catch (const std::exception&) {  // it loaded once; if it changed since, the line is unknown
  }
  if (line0 < 0) return path + ": key '" + dotted_key + "' (not set there: its default)";
  std::string where = located(path, line0, dotted_key, "");
  return where.substr(0, where.size() - 2);  // without located()'s ": "
}

std::string read_config_text(const std::filesystem::path& path) {
  std::error_code ec;
  const bool regular = std::filesystem::is_regular_file(path, ec);  // a symlink loop is ec, not a throw
  if (ec || !regular)
    throw ConfigError(path.string() + ": cannot open configuration file" + (ec ? ": " + ec.message() : ""));
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxConfigBytes)
    throw ConfigError(path.string() + ": " + std::to_string(size) +
                      " bytes; a configuration file is at most " + std::to_string(kMaxConfigBytes) +
                      " bytes");
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open configuration file");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

YamlLoader::YamlLoader(YAML::Node node, std::shared_ptr<const std::string> file, std::string prefix)
    : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)) {}

YAML::Node YamlLoader::take(std::string_view key) {
  used_.emplace_back(key);
  const YAML::Node n = node_[std::string(key)];
  if (n && n.IsNull()) fail(n, key, "has no value");
  return n;
}

void YamlLoader::fail(const YAML::Node& n, std::string_view key, const std::string& what) const {
  throw ConfigError(located(*file_, n ? n.Mark().line : node_.Mark().line, full_key(key), what));
}

double YamlLoader::read_number(const YAML::Node& n, std::string_view key) const {
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
    fail(n, key,
         "expected a finite number, got " +
             (n.IsScalar() ? "'" + n.Scalar() + "'" : std::string("a collection")));
  return v;
}

void YamlLoader::number(std::string_view key, double& value, Range range, std::string_view /*doc*/) {
  const YAML::Node n = take(key);
  if (!n) return;
  const double v = read_number(n, key);
  if (!range.contains(v)) {
    std::ostringstream s;
    s << "must be " << range.describe() << ", got " << v;
    fail(n, key, s.str());
  }
  value = v;
}

void YamlLoader::integer(std::string_view key, int& value, int min, int max, std::string_view /*doc*/) {
  const YAML::Node n = take(key);
  if (!n) return;
  int v = 0;
  if (!n.IsScalar() || !YAML::convert<int>::decode(n, v))
    fail(n, key,
         "expected a whole number, got '" + (n.IsScalar() ? n.Scalar() : std::string("a collection")) + "'");
  if (v < min || v > max)
    fail(n, key,
         "must be between " + std::to_string(min) + " and " + std::to_string(max) + ", got " +
             std::to_string(v));
  value = v;
}

void YamlLoader::flag(std::string_view key, bool& value, std::string_view /*doc*/) {
  const YAML::Node n = take(key);
  if (!n) return;
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v))
    fail(n, key,
         "expected true or false, got '" + (n.IsScalar() ? n.Scalar() : std::string("a collection")) + "'");
  value = v;
}

void YamlLoader::text(std::string_view key, std::string& value, std::string_view /*doc*/) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsScalar()) fail(n, key, "expected a string");
  value = n.Scalar();
}

void YamlLoader::choice(std::string_view key, std::string& value,
                        const std::vector<std::string_view>& choices, std::string_view doc) {
  std::string v = value;
  text(key, v, doc);
  if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
    std::string list;
    for (auto c : choices) list += (list.empty() ? "" : ", ") + std::string(c);
    fail(node_[std::string(key)], key, "must be one of {" + list + "}, got '" + v + "'");
  }
  value = v;
}

void YamlLoader::gains3(std::string_view key, Vec3& value, Range range, std::string_view doc) {
  const YAML::Node& all = node_;
  const YAML::Node n = all[std::string(key)];
  if (n && n.IsScalar()) {
    double v = value.x();
    number(key, v, range, doc);
    value = Vec3::Constant(v);
    return;
  }
  vec3(key, value, range, doc);
}

void YamlLoader::vec3(std::string_view key, Vec3& value, Range range, std::string_view /*doc*/) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsSequence() || n.size() != 3) fail(n, key, "expected a list of 3 numbers [x, y, z]");
  Vec3 v;
  for (std::size_t i = 0; i < 3; ++i) {
    v[static_cast<Eigen::Index>(i)] = read_number(n[i], key);
    if (!range.contains(v[static_cast<Eigen::Index>(i)]))
      fail(n[i], key, "each component must be " + range.describe());
  }
  value = v;
}

void YamlLoader::points2(std::string_view key, std::vector<Vec2>& value, std::size_t min_count,
                         std::string_view /*doc*/) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsSequence() || n.size() < min_count)
    fail(n, key, "expected a list of at least " + std::to_string(min_count) + " points [a, b]");
  std::vector<Vec2> pts;
  for (const auto& p : n) {
    if (!p.IsSequence() || p.size() != 2) fail(p, key, "each point must be a list of 2 numbers [a, b]");
    pts.emplace_back(read_number(p[0], key), read_number(p[1], key));
  }
  value = std::move(pts);
}

std::string named_file_problem(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // follows links; a loop is ec (ELOOP), not a throw
  if (st.type() == fs::file_type::not_found) return "names " + path.string() + ", which does not exist";
  if (ec) return "names " + path.string() + ", which cannot be opened: " + ec.message();
  if (st.type() == fs::file_type::directory) return "names " + path.string() + ", a directory, not a file";
  if (st.type() != fs::file_type::regular)
    return "names " + path.string() + ", which is not a regular file (a device, a pipe or a socket)";
  if (!std::ifstream(path)) return "names " + path.string() + ", which cannot be read (permissions?)";
  return "";
}

void YamlLoader::path(std::string_view key, std::string& value, std::string_view doc, FileCheck check) {
  std::string v;
  text(key, v, doc);
  if (v.empty()) return;
  std::filesystem::path p(v);
  if (p.is_relative()) p = std::filesystem::path(*file_).parent_path() / p;
  p = p.lexically_normal();
  if (check == FileCheck::kAtLoad)
    if (const std::string problem = named_file_problem(p); !problem.empty()) fail(node_[std::string(key)], key, problem);
  value = p.string();
}

void YamlLoader::path_list(std::string_view key, std::vector<std::string>& value, std::size_t min_count,
                           std::string_view /*doc*/) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsSequence() || n.size() < min_count)
    fail(n, key, "expected a list of at least " + std::to_string(min_count) + " file names");
  std::vector<std::string> out;
  for (const auto& item : n) {
    if (!item.IsScalar()) fail(item, key, "each entry must be a file name");
    std::filesystem::path p(item.Scalar());
    if (p.is_relative()) p = std::filesystem::path(*file_).parent_path() / p;
    p = p.lexically_normal();
    if (const std::string problem = named_file_problem(p); !problem.empty()) fail(item, key, problem);
    out.push_back(p.string());
  }
  value = std::move(out);
}

void YamlLoader::require(const std::string& problem, std::string_view key) const {
  if (!problem.empty()) fail(node_[std::string(key)], key, problem);
}

void YamlLoader::reject_unknown_keys() const {
  std::vector<std::pair<std::string, int>> seen;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    const auto first = std::find_if(seen.begin(), seen.end(), [&](const auto& s) { return s.first == k; });
    if (first != seen.end())
      throw ConfigError(
          located(*file_, kv.first.Mark().line, full_key(k),
                  "duplicate key (first given on line " + std::to_string(first->second + 1) + ")"));
    seen.emplace_back(k, kv.first.Mark().line);
    if (std::find(used_.begin(), used_.end(), k) == used_.end()) {
      std::string known;
      for (const auto& u : used_) known += (known.empty() ? "" : ", ") + u;
      throw ConfigError(
          located(*file_, kv.first.Mark().line, full_key(k), "unknown key (known keys here: " + known + ")"));
    }
  }
}

}  // namespace forcelink::config
