// The Falcon's kinematics against themselves and against finite differences (docs/DEVICES.md).
#include <gtest/gtest.h>

#include <random>

#include "master/devices/falcon/falcon_kinematics.hpp"
#include "master/devices/falcon/falcon_motors.hpp"

using namespace forcelink;
using namespace forcelink::master::falcon;

namespace {
/// A grid over the workspace cube (±4 cm about the centre, the default config's workspace_half_m).
std::vector<Vec3> workspace_grid(const FalconKinematics& k, int n = 9) {
  std::vector<Vec3> out;
  const double h = 0.04;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < n; ++l)
        out.push_back(k.centre() +
                      Vec3(-h + 2 * h * i / (n - 1), -h + 2 * h * j / (n - 1), -h + 2 * h * l / (n - 1)));
  return out;
}
}  // namespace

TEST(FalconKinematics, ForwardOfInverseIsTheIdentityOverTheWorkspace) {
  const FalconKinematics k;
  double worst = 0;
  for (const Vec3& p : workspace_grid(k)) {
    const auto theta = k.inverse(p);
    ASSERT_TRUE(theta) << "unreachable: " << p.transpose();
    // From the centre: the driver's guess after a jump (the hardest start).
    const auto back = k.forward(*theta, k.centre());
    ASSERT_TRUE(back) << p.transpose();
    worst = std::max(worst, (*back - p).norm());
  }
  EXPECT_LE(worst, 1e-6);
  std::printf("forward(inverse(p)) worst error over 729 points: %.2e m\n", worst);
}

TEST(FalconKinematics, TheLegsAreSymmetricOnTheAxis) {
  const FalconKinematics k;
  const auto theta = k.inverse(k.centre());
  ASSERT_TRUE(theta);
  EXPECT_NEAR((*theta)[0], (*theta)[1], 1e-12);
  EXPECT_NEAR((*theta)[1], (*theta)[2], 1e-12);
  // Pulling the handle out (+z) turns every arm the same way.
  EXPECT_GT((*k.inverse(k.centre() + Vec3(0, 0, 0.01)))[0], (*theta)[0]);
}

TEST(FalconKinematics, TheJacobianAgreesWithFiniteDifferences) {
  const FalconKinematics k;
  double worst = 0;
  for (const Vec3& p : workspace_grid(k, 5)) {
    const Mat3 analytic = *k.inverse_jacobian(p);
    Mat3 numeric;
    const double h = 1e-7;
    for (int c = 0; c < 3; ++c) {
      const Vec3 dp = Vec3::Unit(c) * h;
      numeric.col(c) = (*k.inverse(p + dp) - *k.inverse(p - dp)) / (2 * h);
    }
    worst = std::max(worst, (analytic - numeric).cwiseAbs().maxCoeff() / analytic.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(FalconKinematics, TorquesThroughTheTransposeBalanceTheForceByVirtualWork) {
  // Statics: τ = Jᵀ·F does the same work on any small joint motion as F does on the handle's motion, and
  // the statics F = J⁻ᵀ·τ give F back.
  const FalconKinematics k;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const Vec3& p : workspace_grid(k, 4)) {
    const Vec3 force(8 * u(rng), 8 * u(rng), 8 * u(rng));
    const auto tau = k.torques_for(p, force);
    ASSERT_TRUE(tau);
    EXPECT_LT((*k.force_from(p, *tau) - force).norm(), 1e-9 * force.norm());
    const Vec3 dp = Vec3(u(rng), u(rng), u(rng)) * 1e-6;
    const double handle_work = force.dot(dp);
    const double joint_work = tau->dot(*k.inverse(p + dp) - *k.inverse(p));
    EXPECT_NEAR(joint_work, handle_work, 1e-3 * std::abs(handle_work) + 1e-12);
  }
}

TEST(FalconKinematics, OutsideTheReachThereIsNoAnswer) {
  const FalconKinematics k;
  EXPECT_FALSE(k.inverse(k.centre() + Vec3(0, 0, 0.5)));
  EXPECT_FALSE(k.torques_for(k.centre() + Vec3(0.3, 0, 0), Vec3(1, 0, 0)));
}

TEST(FalconMotors, CountsTurnTheArmByTheCapstanRatio) {
  const FalconMotors m;
  // One motor turn (1280 counts) turns the drum by shaft/drum of a turn.
  EXPECT_NEAR(m.angle(1280) - m.angle(0), 2 * M_PI * 0.01425 / 0.110, 1e-12);
  EXPECT_NEAR(m.angle(0), 35 * M_PI / 180, 1e-12);
}

TEST(FalconMotors, SaturationKeepsTheTorquesDirectionAndTheCommandInRange) {
  const FalconMotors m;
  Joints tau(3.0, -1.5, 0.3);
  EXPECT_TRUE(m.saturate(tau));
  EXPECT_NEAR(tau.cwiseAbs().maxCoeff(), m.max_joint_torque_nm, 1e-12);
  EXPECT_NEAR(tau[1] / tau[0], -0.5, 1e-12);
  EXPECT_EQ(m.command(1e9), -32767);  // clamped to the int16 range, symmetric
  EXPECT_EQ(m.command(-1e9), 32767);
  EXPECT_EQ(m.command(0.1), -1000);  // sign and scale: −10000 per N·m
  EXPECT_NEAR(m.torque(m.command(0.1234)), 0.1234, 1e-4);
}

TEST(FalconMotors, TheRatedForceFitsUnderTheTorqueLimitAtTheCentre) {
  // The defaults let the Falcon render its rated ~9 N along each axis at the centre of the workspace.
  const FalconKinematics k;
  const FalconMotors m;
  for (int axis = 0; axis < 3; ++axis) {
    const auto tau = k.torques_for(k.centre(), Vec3::Unit(axis) * 9.0);
    ASSERT_TRUE(tau);
    EXPECT_LE(tau->cwiseAbs().maxCoeff(), m.max_joint_torque_nm) << "axis " << axis;
  }
}
