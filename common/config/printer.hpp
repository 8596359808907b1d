#pragma once
// Prints a config struct as YAML with each key's unit and description as a comment (--print-config). The
// output loads back to the same values.
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/config/file_check.hpp"
#include "common/config/schema.hpp"
#include "common/types.hpp"

namespace forcelink::config {

class YamlPrinter {
 public:
  explicit YamlPrinter(YAML::Emitter& out) : out_(out) {}

  void number(std::string_view key, const double& v, Range, std::string_view doc) { emit(key, v, doc); }
  void integer(std::string_view key, const int& v, int, int, std::string_view doc) { emit(key, v, doc); }
  void flag(std::string_view key, const bool& v, std::string_view doc) { emit(key, v, doc); }
  void text(std::string_view key, const std::string& v, std::string_view doc) { emit(key, v, doc); }
  void choice(std::string_view key, const std::string& v, const std::vector<std::string_view>& choices,
              std::string_view doc) {
    std::string text(doc);
    for (std::size_t i = 0; i < choices.size(); ++i)
      text += (i ? ", " : " (one of: ") + std::string(choices[i]);
    emit(key, v, text + ")");
  }
  void path(std::string_view key, const std::string& v, std::string_view doc, FileCheck = FileCheck::kAtLoad) {
    emit(key, v, doc);
  }
  void vec3(std::string_view key, const Vec3& v, Range, std::string_view doc);
  /// One number when the three axes agree, else the list.
  void gains3(std::string_view key, const Vec3& v, Range r, std::string_view doc) {
    if (v.x() == v.y() && v.y() == v.z())
      emit(key, v.x(), doc);
    else
      vec3(key, v, r, doc);
  }
  void require(const std::string&, std::string_view) const {}
  void points2(std::string_view key, const std::vector<Vec2>& v, std::size_t, std::string_view doc);

  template <class T>
  void list(std::string_view key, std::vector<T>& items, std::size_t, std::string_view doc) {
    out_ << YAML::Key << std::string(key) << YAML::Comment(std::string(doc)) << YAML::Value << YAML::BeginSeq;
    for (auto& item : items) {
      out_ << YAML::BeginMap;
      item.visit(*this);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }
  void path_list(std::string_view key, const std::vector<std::string>& v, std::size_t, std::string_view doc) {
    out_ << YAML::Key << std::string(key) << YAML::Comment(std::string(doc)) << YAML::Value << YAML::BeginSeq;
    for (const auto& p : v) out_ << p;
    out_ << YAML::EndSeq;
  }

  template <class T>
  void section(std::string_view key, T& value, std::string_view doc) {
    out_ << YAML::Key << std::string(key) << YAML::Comment(std::string(doc)) << YAML::Value << YAML::BeginMap;
    value.visit(*this);
    out_ << YAML::EndMap;
  }

 private:
  template <class V>
  void emit(std::string_view key, const V& v, std::string_view doc) {
    out_ << YAML::Key << std::string(key) << YAML::Value << v << YAML::Comment(std::string(doc));
  }
  YAML::Emitter& out_;
};

/// The effective configuration as YAML text.
template <class T>
std::string to_yaml(T value) {
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap;
  YamlPrinter p(out);
  value.visit(p);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace forcelink::config
