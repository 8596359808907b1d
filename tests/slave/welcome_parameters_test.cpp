// The Welcome's parameters are what docs/PROTOCOL.md lists for each environment, no more and no fewer.
#include <gtest/gtest.h>

#include "common/model/manipulator3_welcome.hpp"
#include "common/trial/link_welcome.hpp"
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

// What every shipped environment sends decodes into its reader's struct; a value outside the struct's range
// (a slave of another schema, or a hostile one) is refused with the key named, not taken in.
TEST(WelcomeParameters, DecodeWithinTheirRangesAndAValueOutsideIsRefusedByName) {
  const auto sent = welcome_parameters(Manipulator3Environment(Manipulator3EnvParams{}), 7.5);
  EXPECT_NO_THROW((void)config::read_numbers<Manipulator3Welcome>(sent));
  EXPECT_NO_THROW((void)LinkWelcome::decode(sent));
  EXPECT_EQ(LinkWelcome::decode(sent).max_demand, 7.5);

  auto hostile = sent;
  for (auto& [key, value] : hostile)
    if (key == "max_demand") value = -1;
  try {
    (void)LinkWelcome::decode(hostile);
    FAIL() << "a negative max_demand was taken in";
  } catch (const ProtocolViolation& e) {
    EXPECT_NE(std::string(e.what()).find("'max_demand' is -1"), std::string::npos) << e.what();
  }
  hostile = sent;
  for (auto& [key, value] : hostile)
    if (key == "cartesian_frame") value = 2;
  EXPECT_THROW((void)config::read_numbers<Manipulator3Welcome>(hostile), ProtocolViolation);
}

}  // namespace
}  // namespace forcelink::slave
