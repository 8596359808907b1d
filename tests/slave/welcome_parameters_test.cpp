// The Welcome's parameters are what docs/PROTOCOL.md lists for each environment, no more and no fewer.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "slave/arm1dof.hpp"
#include "slave/scalpel_skin.hpp"
#include "slave/slave_core.hpp"

namespace forcelink::slave {
namespace {

/// The names in the table rows "| `environment` | `name` | …" of docs/PROTOCOL.md, in order.
std::vector<std::string> documented(const std::string& environment) {
  std::ifstream in(std::string(std::getenv("FORCELINK_SOURCE_DIR")) + "/docs/PROTOCOL.md");
  const std::string prefix = "| `" + environment + "` | `";
  std::vector<std::string> names;
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0)
      names.push_back(line.substr(prefix.size(), line.find('`', prefix.size()) - prefix.size()));
  return names;
}

std::vector<std::string> sent(const Environment& env) {
  std::vector<std::string> names;
  for (const auto& [name, value] : welcome_parameters(env, 9.0)) names.push_back(name);
  return names;
}

TEST(WelcomeParameters, AreTheOnesDocumentedForEachEnvironment) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  EXPECT_EQ(sent(ScalpelSkin(ScalpelSkinParams{})), documented("scalpel_skin"));
  EXPECT_EQ(sent(Arm1Dof(RotaryArmParams{})), documented("arm1dof"));
  EXPECT_FALSE(documented("arm1dof").empty());
}

TEST(WelcomeParameters, EndWithTheSlavesDemandLimit) {
  const auto list = welcome_parameters(ScalpelSkin(ScalpelSkinParams{}), 7.5);
  ASSERT_FALSE(list.empty());
  EXPECT_EQ(list.back().first, "max_demand");
  EXPECT_EQ(list.back().second, 7.5);
}

}  // namespace
}  // namespace forcelink::slave
