#pragma once
// Loads a YAML file into a config struct through the struct's visit(v). Every refusal is a ConfigError whose
// message starts "FILE:LINE: key 'a.b': ..." — a wrong type, an out-of-range value, or an unknown key (a typo
// is never silently ignored). Keys that are absent keep their declared default.
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/config/file_check.hpp"
#include "common/config/schema.hpp"
#include "common/error.hpp"
#include "common/types.hpp"

namespace forcelink::config {

class YamlLoader {
 public:
  YamlLoader(YAML::Node node, std::shared_ptr<const std::string> file, std::string prefix);

  void number(std::string_view key, double& value, Range range, std::string_view doc);
  void integer(std::string_view key, int& value, int min, int max, std::string_view doc);
  void flag(std::string_view key, bool& value, std::string_view doc);
  void text(std::string_view key, std::string& value, std::string_view doc);
  void choice(std::string_view key, std::string& value, const std::vector<std::string_view>& choices,
              std::string_view doc);
  void vec3(std::string_view key, Vec3& value, Range range, std::string_view doc);
  /// Per-axis gains: one number for all three axes, or a list of three [x, y, z].
  void gains3(std::string_view key, Vec3& value, Range range, std::string_view doc);
  /// A rule across keys: a non-empty problem is an error at `key`'s line.
  void require(const std::string& problem, std::string_view key) const;
  void points2(std::string_view key, std::vector<Vec2>& value, std::size_t min_count, std::string_view doc);
  /// A file name; a relative one is taken relative to the folder of the file that names it. With kAtLoad
  /// (the default) the file must be there, a regular file and readable: missing, a directory, a device such
  /// as /dev/zero, a symbolic link loop is an error at this key's line.
  void path(std::string_view key, std::string& value, std::string_view doc,
            FileCheck check = FileCheck::kAtLoad);

  template <class T>
  void section(std::string_view key, T& value, std::string_view /*doc*/) {
    const YAML::Node child = take(key);
    if (!child) return;
    if (!child.IsMap()) fail(child, key, "expected a mapping of keys");
    YamlLoader sub(child, file_, full_key(key) + ".");
    value.visit(sub);
    sub.reject_unknown_keys();
  }

  /// A list of sections, each a mapping visited by T::visit; at least min_count of them.
  template <class T>
  void list(std::string_view key, std::vector<T>& value, std::size_t min_count, std::string_view /*doc*/) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsSequence() || n.size() < min_count)
      fail(n, key, "expected a list of at least " + std::to_string(min_count) + " entries");
    std::vector<T> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (!n[i].IsMap()) fail(n[i], key, "each entry must be a mapping of keys");
      YamlLoader sub(n[i], file_, full_key(key) + "[" + std::to_string(i) + "].");
      T item{};
      item.visit(sub);
      sub.reject_unknown_keys();
      out.push_back(std::move(item));
    }
    value = std::move(out);
  }
  /// A list of file names, each resolved as path() resolves one.
  void path_list(std::string_view key, std::vector<std::string>& value, std::size_t min_count,
                 std::string_view doc);

  /// Refuses any key of this mapping that no visit() call asked for.
  void reject_unknown_keys() const;

 private:
  YAML::Node take(std::string_view key);
  double read_number(const YAML::Node& n, std::string_view key) const;
  [[noreturn]] void fail(const YAML::Node& n, std::string_view key, const std::string& what) const;
  std::string full_key(std::string_view key) const { return prefix_ + std::string(key); }

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string prefix_;
  std::vector<std::string> used_;
};

/// "FILE:LINE: key 'a.b'", where `dotted_key` is in the configuration file `path` (for an error found after
/// load, such as a host that does not resolve); "FILE: key 'a.b' (not set there: its default)" when the file
/// does not set it.
std::string key_location(const std::string& path, const std::string& dotted_key);

/// What is wrong with `path` as a file a config names (empty: a readable regular file).
std::string named_file_problem(const std::filesystem::path& path);

/// "FILE:LINE: key 'k': what" — the one shape of every configuration error.
std::string located(const std::string& file, int line0, std::string_view key, const std::string& what);

/// Parses YAML text into a default-constructed T; `name` is the file name errors give (relative paths in
/// the text are taken relative to its folder). Throws ConfigError.
template <class T>
T load_string(const std::string& text, const std::string& name) {
  YAML::Node root;
  auto file = std::make_shared<const std::string>(name);
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(located(*file, e.mark.line, "", "not valid YAML: " + e.msg));
  }
  T value{};
  if (!root || root.IsNull()) return value;
  if (!root.IsMap()) throw ConfigError(located(*file, root.Mark().line, "", "expected a mapping of keys"));
  YamlLoader loader(root, file, "");
  value.visit(loader);
  loader.reject_unknown_keys();
  return value;
}

/// The text of a configuration file; throws ConfigError if it cannot be read.
/// A configuration is a page of YAML, not a data set: larger files are refused before they are read.
inline constexpr std::uintmax_t kMaxConfigBytes = 1 << 20;
std::string read_config_text(const std::filesystem::path& path);

/// Loads `path` into a default-constructed T. Throws ConfigError.
template <class T>
T load_file(const std::filesystem::path& path) {
  return load_string<T>(read_config_text(path), path.string());
}

/// Loads `path` when it is non-empty, else returns T's defaults.
template <class T>
T load_or_default(const std::string& path) {
  return path.empty() ? T{} : load_file<T>(path);
}

}  // namespace forcelink::config
