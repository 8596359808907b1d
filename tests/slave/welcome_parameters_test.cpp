// The Welcome's parameters are what docs/PROTOCOL.md lists for each environment, no more and no fewer.
#include <gtest/gtest.h>

#include "slave/arm1dof.hpp"
#include "slave/manipulator3.hpp"
#include "slave/scalpel_skin.hpp"
#include "slave/slave_core.hpp"
#include "support/protocol_doc.hpp"

namespace forcelink::slave {
namespace {

using testing::documented_parameters;
using testing::welcome_parameter_names;

TEST(WelcomeParameters, AreTheOnesDocumentedForEachEnvironment) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  EXPECT_EQ(welcome_parameter_names(ScalpelSkin(ScalpelSkinParams{})), documented_parameters("scalpel_skin"));
  EXPECT_EQ(welcome_parameter_names(Arm1Dof(RotaryArmParams{})), documented_parameters("arm1dof"));
  EXPECT_EQ(welcome_parameter_names(Manipulator3Environment(Manipulator3EnvParams{})),
            documented_parameters("manipulator3"));
  EXPECT_FALSE(documented_parameters("arm1dof").empty());
  // analog_arm needs a board: tests/daq/analog_arm_env_test.cpp checks it.
}

TEST(WelcomeParameters, EndWithTheSlavesDemandLimit) {
  const auto list = welcome_parameters(ScalpelSkin(ScalpelSkinParams{}), 7.5);
  ASSERT_FALSE(list.empty());
  EXPECT_EQ(list.back().first, "max_demand");
  EXPECT_EQ(list.back().second, 7.5);
}

}  // namespace
}  // namespace forcelink::slave
