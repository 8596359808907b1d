// Each shipped kind's description (common/model/environment_kind.hpp) against closed forms: where the scene
// puts the tip for a position (what the page and Foxglove both draw), the units of each axis, what the kind
// offers a task, the scene's constants from the model's own defaults, and the Welcome structs that carry
// them, encoded and decoded through one visit(). And: every environment the slave can run has a row.
#include <gtest/gtest.h>

#include <cmath>

#include "common/model/environment_kind.hpp"
#include "common/model/manipulator3_kinematics.hpp"
#include "common/model/manipulator3_welcome.hpp"
#include "common/model/rotary_arm.hpp"
#include "common/trial/link_welcome.hpp"
#include "slave/environments.hpp"
#include "slave/manipulator3.hpp"
#include "view/scene_json.hpp"

namespace forcelink {
namespace {

protocol::EnvFeedback at(const protocol::Vec3& position) {
  protocol::EnvFeedback fb;
  fb.slave_position_m = position;
  return fb;
}

const SceneBody* body(const Scene& s, const std::string& id) {
  for (const SceneBody& b : s.bodies)
    if (b.id == id) return &b;
  return nullptr;
}

TEST(EnvironmentKinds, TheScalpelsTipIsItsPositionTurnedIntoTheWorld) {
  const EnvironmentKind& k = environment_kind_of("scalpel_skin");
  const Scene s = k.moving_scene(at({0.001, 0.02, -0.03}), {});
  EXPECT_EQ(s.tip, Vec3(0.02, -0.03, 0.001));  // (u2, u3, u1): the skin's surface is z = 0
  const AxisUnits u = k.units({});
  EXPECT_EQ(u.position, (std::array<std::string, 3>{"m", "m", "m"}));
  EXPECT_EQ(u.force, (std::array<std::string, 3>{"N", "N", "N"}));
  EXPECT_TRUE(k.offers({}).skin_cut);
  EXPECT_FALSE(k.offers({}).reach_task);
  SceneSetup setup;
  EXPECT_NE(body(k.fixed_scene(setup), "skin"), nullptr);
  EXPECT_EQ(body(k.fixed_scene(setup), "path")->shapes[0].points.size(), setup.task.path_m.size());
}

TEST(EnvironmentKinds, BothOneDofArmsAreAnAngleInNewtonMetres) {
  for (const char* name : {"arm1dof", "analog_arm"}) {
    const EnvironmentKind& k = environment_kind_of(name);
    EXPECT_EQ(k.moving_scene(at({0.7, 0, 0}), {}).tip, Vec3(std::cos(0.7), 0, std::sin(0.7))) << name;
    const AxisUnits u = k.units({});
    EXPECT_EQ(u.position, (std::array<std::string, 3>{"rad", "", ""})) << name;
    EXPECT_EQ(u.force, (std::array<std::string, 3>{"N·m", "", ""})) << name;  // not N (issue 32)
    EXPECT_EQ(u.depth, "rad") << name;
  }
  EXPECT_EQ(body(environment_kind_of("analog_arm").fixed_scene({}), "wall"), nullptr);  // not modelled
}

TEST(EnvironmentKinds, TheWallIsWhereTheWelcomeSaysElseWhereTheModelPutsIt) {
  const EnvironmentKind& k = environment_kind_of("arm1dof");
  const auto wall_end = [&](const config::NamedValues& welcome) {
    SceneSetup setup;
    setup.parameters = welcome;
    return body(k.fixed_scene(setup), "wall")->shapes.at(0).points.at(1);
  };
  const double model = RotaryArmParams{}.wall_angle_rad;  // 0.3, not the page's old 0.5
  EXPECT_EQ(wall_end({}), 1.3 * Vec3(std::cos(model), 0, std::sin(model)));
  EXPECT_EQ(wall_end({{"wall_angle_rad", 0.9}}), 1.3 * Vec3(std::cos(0.9), 0, std::sin(0.9)));
}

TEST(EnvironmentKinds, TheThreeDofArmsTipIsItsKinematicsInTheJointFrameAndItselfInTheCartesian) {
  const EnvironmentKind& k = environment_kind_of("manipulator3");
  const Vec3 q(0.4, 1.1, 0.3);
  // No geometry in the Welcome: the model's own (d1 = 0.10 m, not the page's old 0.3).
  const Vec3 fk = Manipulator3Kinematics(Manipulator3Geometry{}).tip(q);
  EXPECT_LT((k.moving_scene(at(to_wire(q)), {}).tip - fk).norm(), 1e-15);
  EXPECT_LT((k.tip(q, {}) - fk).norm(), 1e-15);
  EXPECT_EQ(k.units({}).position, (std::array<std::string, 3>{"rad", "rad", "m"}));
  EXPECT_EQ(k.units({}).force, (std::array<std::string, 3>{"N·m", "N·m", "N"}));
  EXPECT_TRUE(k.offers({}).arm_joints);
  const config::NamedValues cartesian{{"cartesian_frame", 1.0}};
  EXPECT_EQ(k.tip(q, cartesian), q);
  EXPECT_EQ(k.units(cartesian).force, (std::array<std::string, 3>{"N", "N", "N"}));
  EXPECT_TRUE(k.offers(cartesian).cartesian_tip);
  EXPECT_TRUE(k.offers(cartesian).reach_task);
}

TEST(EnvironmentKinds, AKindThisBuildDoesNotKnowIsDrawnWhereItsPositionSays) {
  const EnvironmentKind& k = environment_kind_of("arm7dof");
  EXPECT_EQ(&k, &unknown_environment());
  EXPECT_EQ(k.moving_scene(at({1, 2, 3}), {}).tip, Vec3(1, 2, 3));
  EXPECT_EQ(k.units({}).force, (std::array<std::string, 3>{"", "", ""}));
  EXPECT_EQ(with_units({1, 2, 3}, k.units({}).position, 1), "(1.0, 2.0, 3.0)");
  EXPECT_EQ(with_units({0.5, 0, 0}, environment_kind_of("arm1dof").units({}).position, 2), "(0.50 rad)");
}

TEST(EnvironmentKinds, EveryEnvironmentTheSlaveRunsHasARow) {
  for (std::string_view name : slave::EnvironmentKinds::registry().names())
    EXPECT_TRUE(EnvironmentKindTable::instance().knows(name)) << name;
}

TEST(EnvironmentKinds, TheSceneGoesToThePageAsShapes) {
  const protocol::Welcome w{{1, 0}, 1, 1'000'000, "arm1dof", {{"wall_angle_rad", 0.3}}};
  const view::ViewScene scene(w, {}, {});
  const nlohmann::json j = view::page_scene_json(scene);
  EXPECT_EQ(j.at("units").at("force"), nlohmann::json::array({"N·m", "", ""}));
  EXPECT_EQ(j.at("fixed").at(0).at("id"), "wall");
  EXPECT_EQ(j.at("fixed").at(0).at("shapes").at(0).at("kind"), "line");
  const nlohmann::json moving = view::scene_json(scene.moving(view::ViewState{}));
  EXPECT_EQ(moving.at(0).at("id"), "link");
}

TEST(WelcomeStructs, TheThreeDofArmsParametersDecodeBackIntoTheStructTheyCameFrom) {
  slave::Manipulator3EnvParams p;
  p.geometry.base_height_m = 0.25;
  p.frame = slave::ArmFrame::kCartesian;
  p.obstacles.resize(2);
  const auto sent = slave::Manipulator3Environment(p).parameters();
  const auto w = config::read_numbers<Manipulator3Welcome>(sent);
  EXPECT_EQ(w.geometry.base_height_m, 0.25);
  EXPECT_TRUE(w.cartesian());
  EXPECT_EQ(w.obstacles, 2.0);
  EXPECT_EQ(config::collect_numbers(w), sent);  // the same keys, in the same order
}

TEST(WelcomeStructs, TheLinksParametersLeaveOutWhatTheSlaveDoesNotDo) {
  LinkWelcome link;
  link.max_demand = 9.0;
  EXPECT_EQ(link.encode(), (config::NamedValues{{"max_demand", 9.0}}));
  link.coupling_stiffness = {1, 2, 3};
  link.coupling_damping = {0.1, 0.2, 0.3};
  link.passivity_tdpa = 1.0;
  link.demand_window_s = 2.5e-4;
  const config::NamedValues sent = link.encode();
  ASSERT_EQ(sent.size(), 9u);
  EXPECT_EQ(sent.front(), (std::pair<std::string, double>{"coupling_stiffness_x", 1.0}));
  const LinkWelcome back = LinkWelcome::decode(sent);
  EXPECT_TRUE(back.closes_coupling());
  EXPECT_EQ(back.coupling_damping, Vec3(0.1, 0.2, 0.3));
  EXPECT_TRUE(back.runs_tdpa());
  EXPECT_EQ(back.demand_window_or_zero(), 2.5e-4);
  EXPECT_FALSE(LinkWelcome::decode({{"max_demand", 9.0}}).closes_coupling());
  EXPECT_EQ(LinkWelcome::decode({}).demand_window_or_zero(), 0.0);
}

}  // namespace
}  // namespace forcelink
