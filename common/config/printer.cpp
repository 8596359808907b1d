#include "common/config/printer.hpp"

namespace forcelink::config {

void YamlPrinter::vec3(std::string_view key, const Vec3& v, Range, std::string_view doc) {
  out_ << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << YAML::BeginSeq << v.x() << v.y()
       << v.z() << YAML::EndSeq << YAML::Comment(std::string(doc));
}

void YamlPrinter::points2(std::string_view key, const std::vector<Vec2>& v, std::size_t,
                          std::string_view doc) {
  out_ << YAML::Key << std::string(key) << YAML::Comment(std::string(doc)) << YAML::Value << YAML::Flow
       << YAML::BeginSeq;
  for (const auto& p : v) out_ << YAML::Flow << YAML::BeginSeq << p.x() << p.y() << YAML::EndSeq;
  out_ << YAML::EndSeq;
}

}  // namespace forcelink::config
