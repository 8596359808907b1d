// The 3-DOF arm as the slave's environment in its Cartesian frame (slave/manipulator3.hpp): what a Falcon
// drives. The demand is a tip force applied as τ = Jᵀ·F; the feedback is the tip, its velocity and −ΣF_c.
#include <gtest/gtest.h>

#include "slave/manipulator3.hpp"
#include "support/loop_tick.hpp"

namespace forcelink::slave {
namespace {
using forcelink::testing::kDt;

Manipulator3EnvParams cartesian_arm() {
  Manipulator3EnvParams p;
  p.frame = ArmFrame::kCartesian;
  return p;
}

/// The slave side of the Cartesian coupling: τ = Jᵀ·(K·(x_d − x) − B·ẋ), as coupling.at_slave closes it.
Vec3 pull_toward(const EnvState& s, const Vec3& target, double k = 300, double b = 10) {
  return k * (target - s.position) - b * s.velocity;
}

bool finite(const EnvState& s) {
  return s.position.allFinite() && s.velocity.allFinite() && s.env_force.allFinite();
}
}  // namespace

TEST(Manipulator3Cartesian, ReportsTheTipAndAppliesTheDemandThroughJTranspose) {
  Manipulator3Environment env(cartesian_arm());
  Manipulator3 twin(cartesian_arm());  // the same arm driven in joint space by hand
  const Vec3 force(1.0, -2.0, 0.5);
  for (int k = 0; k < 200; ++k) {
    twin.step(twin.kinematics().jacobian(twin.joints()).transpose() * force, kDt);
    env.step(force, kDt);
  }
  const Manipulator3Kinematics& kin = twin.kinematics();
  EXPECT_EQ(env.state().position, kin.tip(twin.joints()));
  EXPECT_EQ(env.state().velocity, Vec3(kin.jacobian(twin.joints()) * twin.rates()));
  EXPECT_GT(env.state().velocity.norm(), 0.01);  // it moved
  const auto params = env.parameters();
  EXPECT_NE(std::find(params.begin(), params.end(), std::pair<std::string, double>("cartesian_frame", 1.0)),
            params.end());
}

TEST(Manipulator3Cartesian, AWallTakesTheTipsPushAlongItsNormalAtTheModelsDepth) {
  Manipulator3EnvParams p = cartesian_arm();
  Obstacle wall;
  wall.shape = ObstacleShape::kPlane;
  wall.centre = {0.3, 0, 0};
  wall.normal = {-1, 1, 0};
  p.obstacles = {wall};
  Manipulator3Environment env(p);
  const Vec3 n = wall.normal.normalized();
  const Vec3 push = -4.0 * n;  // [N] at the tip, square into the wall
  for (int k = 0; k < 4000; ++k) env.step(push, kDt);
  const EnvState& s = env.state();
  ASSERT_TRUE(s.in_contact);
  // At rest the wall carries the whole push: F_c = −push, so F_e = −ΣF_c = push, along the normal; and the
  // penalty k·depth equals it.
  std::printf("wall: F_e = (%.4f, %.4f, %.4f) N, depth %.5f m\n", s.env_force.x(), s.env_force.y(),
              s.env_force.z(), s.depth);
  EXPECT_LT((s.env_force - push).norm(), 1e-3 * push.norm());
  EXPECT_NEAR(s.depth, push.norm() / wall.stiffness_npm, 1e-3 * push.norm() / wall.stiffness_npm);
}

TEST(Manipulator3Cartesian, AtASingularityTheCouplingStaysFiniteAndLeavesIt) {
  for (const Vec3& q0 : {Vec3(0.3, 0.0, 0.25), Vec3(-0.4, M_PI, 0.2)}) {  // the reach straight up, or down
    Manipulator3EnvParams p = cartesian_arm();
    p.geometry.pitch_min_rad = -0.5;  // let the arm sit on S2 = 0 (the shipped travel keeps off it)
    p.geometry.pitch_max_rad = 3.5;
    p.initial_joints = q0;
    Manipulator3Environment env(p);
    ASSERT_LT(env.arm().kinematics().manipulability(q0), 1e-12) << "the start must be singular";
    // A target sideways, along the direction the singular Jacobian cannot move the tip in at first.
    const Vec3 target = env.state().position + Vec3(0.05, 0.05, -0.05);
    const double d0 = (target - env.state().position).norm();
    for (int k = 0; k < 3000; ++k) {
      env.step(pull_toward(env.state(), target), kDt);
      ASSERT_TRUE(finite(env.state())) << "tick " << k;
    }
    const double d1 = (target - env.state().position).norm();
    std::printf("from q2 = %.2f: %.4f m from the target, %.4f m at the start\n", q0[1], d1, d0);
    EXPECT_LT(d1, 0.1 * d0);
  }
}

}  // namespace forcelink::slave
