// Seed 001's 3-DOF manipulator's kinematics (common/model/manipulator3_kinematics.hpp) against the
// Denavit–Hartenberg matrices they are derived from, against themselves (IK of FK), and against finite
// differences.
#include <gtest/gtest.h>

#include <random>

#include "common/model/manipulator3_kinematics.hpp"

using namespace forcelink;

namespace {
const Manipulator3Kinematics kin;

Vec3 random_joints(std::mt19937& rng) {
  std::uniform_real_distribution<double> any(-M_PI, M_PI), reach(0.05, 0.5);
  return {any(rng), any(rng), reach(rng)};
}
}  // namespace

TEST(Manipulator3Kinematics, TheClosedFormIsTheProductOfTheDhMatrices) {
  std::mt19937 rng(1);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 q = random_joints(rng);
    const Eigen::Matrix4d T = kin.transform(q);
    ASSERT_LT((T.block<3, 1>(0, 3) - kin.tip(q)).norm(), 1e-12) << q.transpose();
    // Link 3's axis is T's z column: the reach is along it, from the shoulder.
    ASSERT_LT((kin.tip(q) - kin.shoulder(q) - q[2] * T.block<3, 1>(0, 2)).norm(), 1e-12);
    ASSERT_LT((T.block<3, 3>(0, 0).transpose() * T.block<3, 3>(0, 0) - Eigen::Matrix3d::Identity()).norm(),
              1e-12);
  }
}

TEST(Manipulator3Kinematics, InverseOfForwardIsTheJointsOnBothBranches) {
  double worst = 0;
  int points = 0;
  for (double t1 = -2.6; t1 <= 2.6; t1 += 0.2)
    for (double t2 = 0.3; t2 <= 2.8; t2 += 0.1)
      for (double d3 = 0.1; d3 <= 0.4; d3 += 0.05)
        for (const double sign : {1.0, -1.0}) {
          const Vec3 q(t1, sign * t2, d3);  // θ2 > 0: the positive branch's posture; θ2 < 0: the negative's
          const auto back = kin.inverse(kin.tip(q), sign > 0 ? ArmBranch::kPositive : ArmBranch::kNegative);
          ASSERT_TRUE(back) << q.transpose();
          Vec3 d = *back - q;
          d[0] = std::remainder(d[0], 2 * M_PI);
          worst = std::max(worst, d.cwiseAbs().maxCoeff());
          ++points;
        }
  std::printf("IK(FK(q)) over %d joint sets on both branches: worst error %.2e\n", points, worst);
  EXPECT_LT(worst, 1e-9);
}

TEST(Manipulator3Kinematics, BothBranchesReachTheSamePointWithDifferentPostures) {
  const Vec3 p = kin.tip({0.4, 1.2, 0.3});
  const auto a = kin.inverse(p, ArmBranch::kPositive), b = kin.inverse(p, ArmBranch::kNegative);
  ASSERT_TRUE(a && b);
  EXPECT_LT((kin.tip(*a) - p).norm(), 1e-12);
  EXPECT_LT((kin.tip(*b) - p).norm(), 1e-12);
  EXPECT_GT((*a - *b).norm(), 0.5);
  EXPECT_TRUE(kin.limit_problem(*a).empty());
  EXPECT_EQ(kin.limit_problem(*b), "theta2 beyond its travel");  // the other posture is outside the travel
}

TEST(Manipulator3Kinematics, TheJacobianAndItsVelocityTermAreTheDerivatives) {
  std::mt19937 rng(2);
  const double h = 1e-6;
  for (int k = 0; k < 200; ++k) {
    const Vec3 q = random_joints(rng), qd = random_joints(rng);
    const double s = 0.3 * q[2];  // a point along link 3, and the tip
    for (const double at : {s, q[2]}) {
      Eigen::Matrix3d numeric;
      for (int j = 0; j < 3; ++j) {
        Vec3 e = Vec3::Zero();
        e[j] = h;
        // The point rides on link 3: moving d3 moves it by the same amount along the link's axis.
        const double ds = j == 2 ? h : 0.0;
        numeric.col(j) = (kin.point(q + e, at + ds) - kin.point(q - e, at - ds)) / (2 * h);
      }
      ASSERT_LT((numeric - kin.jacobian(q, at)).cwiseAbs().maxCoeff(), 1e-8);
      // J̇q̇: the point's acceleration along q(t) = q + q̇·t (q̈ = 0), by a second difference.
      const double g = 1e-4;
      const auto along = [&](double t) { return kin.point(q + qd * t, at + qd[2] * t); };
      const Vec3 second = (along(g) - 2 * along(0) + along(-g)) / (g * g);
      ASSERT_LT((second - kin.bias_acceleration(q, qd, at)).cwiseAbs().maxCoeff(),
                1e-5 * (1 + second.norm()));
    }
  }
}

TEST(Manipulator3Kinematics, NearItsSingularitiesItRefusesClearlyAndNeverGivesNan) {
  const double l2 = kin.geometry().shoulder_offset_m, d1 = kin.geometry().base_height_m;
  std::string why;
  EXPECT_FALSE(kin.inverse({0.01, 0.0, 0.2}, ArmBranch::kPositive, &why));  // inside the offset's cylinder
  EXPECT_NE(why.find("out of reach"), std::string::npos) << why;
  EXPECT_FALSE(kin.inverse({0.0, l2, d1}, ArmBranch::kPositive, &why));  // at the shoulder: d3 = 0
  EXPECT_NE(why.find("d3 = 0"), std::string::npos) << why;
  // On the offset cylinder's surface and on the vertical through the shoulder: finite, and exact.
  for (const Vec3& p : {Vec3(0.0, l2, 0.4), Vec3(l2, 1e-17, 0.3), Vec3(0.0, l2 * (1 + 1e-15), d1 + 1e-9)}) {
    const auto q = kin.inverse(p, ArmBranch::kPositive);
    ASSERT_TRUE(q) << p.transpose();
    EXPECT_TRUE(q->allFinite()) << q->transpose();
    EXPECT_LT((kin.tip(*q) - p).norm(), 1e-9) << p.transpose();
  }
  EXPECT_EQ(kin.manipulability({0.3, 0.0, 0.2}), 0.0);
  EXPECT_NEAR(kin.manipulability({0.3, M_PI / 2, 0.2}), 0.04, 1e-15);
  EXPECT_NEAR(std::abs(kin.jacobian({0.3, 1.0, 0.2}).determinant()), kin.manipulability({0.3, 1.0, 0.2}),
              1e-15);
}
