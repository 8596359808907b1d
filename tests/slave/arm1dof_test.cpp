#include "slave/arm1dof.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace forcelink::slave {
namespace {

TEST(Arm1Dof, FreeResponseToAConstantTorqueFollowsTheExponential) {
  // J·θ̈ = τ − B·θ̇, θ̇(0) = 0 ⇒ θ̇(t) = (τ/B)(1 − e^(−B·t/J)) (Table 1: J = m_e, B = B_e; wall far away).
  RotaryArmParams p;
  p.wall_angle_rad = 6.0;
  Arm1Dof arm(p);
  const double tau = 1e-6;  // small enough to stay clear of the wall: θ̇_max = τ/B ≈ 0.016 rad/s
  for (int k = 1; k <= 100; ++k) {
    arm.step({tau, 0, 0}, 0.001);
    const double t = k * 0.001;
    const double expected = tau / p.friction_nms * (1 - std::exp(-p.friction_nms * t / p.inertia_kgm2));
    ASSERT_NEAR(arm.state().velocity.x(), expected, 0.005 * tau / p.friction_nms) << "t = " << t;
  }
  EXPECT_FALSE(arm.state().in_contact);
}

TEST(Arm1Dof, WallEquilibriumIsTorqueOverStiffness) {
  // At rest against the wall: τ = K_e·(θ − θ_w) ⇒ θ = θ_w + τ/K_e.
  RotaryArmParams p;
  p.initial_angle_rad = p.wall_angle_rad;
  Arm1Dof arm(p);
  const double tau = 0.35;
  for (int k = 0; k < 3000; ++k) arm.step({tau, 0, 0}, 0.001);
  EXPECT_NEAR(arm.state().position.x(), p.wall_angle_rad + tau / p.wall_stiffness_nmprad, 1e-6);
  EXPECT_NEAR(arm.state().env_force.x(), tau, 1e-6);
  EXPECT_TRUE(arm.state().in_contact);
  EXPECT_NEAR(arm.state().depth, tau / p.wall_stiffness_nmprad, 1e-6);
}

TEST(Arm1Dof, WallNeverPullsTheArmBack) {
  RotaryArm arm(RotaryArmParams{});
  EXPECT_EQ(arm.wall_torque(0.301, -10.0), 0.0);  // inside the wall but leaving fast
  EXPECT_GT(arm.wall_torque(0.301, 0.0), 0.0);
}

TEST(Arm1Dof, FreshInstanceStartsFromTheInitialState) {
  Arm1Dof arm(RotaryArmParams{});
  arm.step({0.01, 0, 0}, 0.01);
  const auto again = arm.fresh();
  EXPECT_EQ(again->state().position.x(), 0.0);
  EXPECT_EQ(again->state().velocity.x(), 0.0);
}

}  // namespace
}  // namespace forcelink::slave
