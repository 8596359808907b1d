// Seed 001's 3-DOF manipulator's dynamics (common/model/manipulator3.hpp): energy, friction, a wall, a stop.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "common/model/manipulator3.hpp"
#include "support/loop_tick.hpp"

using namespace forcelink;

namespace {
using forcelink::testing::kDt;

Manipulator3Params free_arm() {
  Manipulator3Params p;
  p.friction.setZero();
  return p;
}
}  // namespace

TEST(Manipulator3, WithoutFrictionItsEnergyIsConserved) {
  Manipulator3 arm(free_arm());
  arm.set_state({0.0, M_PI / 2, 0.25}, {0.5, 0.3, 0.0});
  const double e0 = arm.kinetic_energy();
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {
    arm.step(Vec3::Zero(), kDt);
    worst = std::max(worst, std::abs(arm.kinetic_energy() - e0) / e0);
  }
  std::printf("free arm, 1 s: worst relative energy drift %.2e (reach now %.3f m)\n", worst, arm.joints()[2]);
  EXPECT_GT(arm.joints()[2], 0.25);  // the spin flung the tool outward: the velocity terms act
  EXPECT_LT(arm.joints()[2], 0.4);   // but not into the stop, which would take energy
  EXPECT_LT(worst, 1e-3);
}

TEST(Manipulator3, WithFrictionItsEnergyDecays) {
  Manipulator3 arm(Manipulator3Params{});
  arm.set_state({0.0, M_PI / 2, 0.25}, {0.5, 0.3, 0.0});
  double last = arm.kinetic_energy();
  const double e0 = last;
  for (int k = 0; k < 1000; ++k) {
    arm.step(Vec3::Zero(), kDt);
    ASSERT_LE(arm.kinetic_energy(), last * (1 + 1e-9));
    last = arm.kinetic_energy();
  }
  EXPECT_LT(last, 0.5 * e0);
}

TEST(Manipulator3, AWallPushesBackAlongItsNormalWithTheForceTheContactModelPredicts) {
  Manipulator3Params p;
  Obstacle wall;
  wall.name = "wall";
  wall.shape = ObstacleShape::kPlane;
  wall.centre = {0.3, 0, 0};
  wall.normal = {-1, 1, 0};  // a slanted wall: its normal is no joint's direction
  p.obstacles = {wall};
  Manipulator3 arm(p);
  const Vec3 n = wall.normal.normalized();
  const Vec3 push = -5.0 * n;  // [N] at the tip, square into the wall
  for (int k = 0; k < 4000; ++k) arm.step(arm.kinematics().jacobian(arm.joints()).transpose() * push, kDt);
  const Manipulator3Contact& c = arm.contact();
  ASSERT_EQ(c.obstacle, 0);
  // At rest the wall carries the whole push (a push with a part along a frictionless wall would slide the
  // tip until a joint stop shared the load).
  const double expected = 5.0;
  std::printf("wall: force %.4f N at depth %.3f mm (k*delta = %.4f N, the push %.4f N)\n", c.force.norm(),
              c.depth * 1e3, wall.stiffness_npm * c.depth, expected);
  EXPECT_LT((c.force.normalized() - n).norm(), 1e-9);  // along the normal, outward
  EXPECT_NEAR(c.force.norm(), wall.stiffness_npm * c.depth, 1e-3);
  EXPECT_NEAR(c.force.norm(), expected, 0.01 * expected);
  EXPECT_LT(arm.rates().norm(), 1e-3);
}

TEST(Manipulator3, AJointStopHoldsAtItsTravelPlusTorqueOverStiffness) {
  Manipulator3 arm(Manipulator3Params{});
  for (int k = 0; k < 5000; ++k) arm.step({0, 1.0, 0}, kDt);
  EXPECT_NEAR(arm.joints()[1], 2.8 + 1.0 / 200.0, 1e-4);
}

TEST(Manipulator3, ItsSubstepRuleTakesEachJointsStiffnessOverThatJointsOwnInertia) {
  // ω·h ≤ 0.1 on the stiffest joint, each joint's stiffness over its own inertia in consistent units
  // (docs/MODELS.md, "3-DOF manipulator", Integrator): with no friction and the cap out of the way,
  //   θ1: 200 N·m/rad / (I1 + m2·l2² + I2 = 0.02 + 1·0.05² + 0.01 = 0.0325 kg·m²) = 6 154 s⁻²
  //   θ2: 200 N·m/rad / (I2 = 0.01 kg·m²)                                         = 20 000 s⁻²
  //   d3: 200 N/m / (m3 = 0.5 kg)                                                  =    400 s⁻²
  // plus, on every joint, the obstacles' 8 link points × 2000 N/m / 0.5 kg = 32 000 s⁻² (k·r² against the
  // tool's own m3·r²). The stiffest is θ2: ω = √52 000 = 228.0 rad/s, h = 0.1/ω = 0.4385 ms. (Before issue 38
  // the rule took 2000 N/m over min(0.5 kg, 0.01 kg·m²): 0.2236 ms.)
  Manipulator3Params p;
  p.friction.setZero();
  p.stop_damping = 0.0;
  p.max_substep_s = 0.01;
  p.obstacles.push_back(Obstacle{});  // k = 2000 N/m
  p.obstacles.back().damping_nspm = 0.0;
  EXPECT_NEAR(Manipulator3(p).substep(), 0.1 / std::sqrt(52000.0), 1e-9);
}

TEST(Manipulator3, ItsSubstepRuleKeepsTheFastestDampingRateWithinTheRule) {
  // rate·h ≤ 0.1 per joint: θ2's 2 N·m·s/rad over 0.01 kg·m² is 200 s⁻¹, plus the obstacle's
  // 8 × 10 N·s/m / 0.5 kg = 160 s⁻¹ → h = 0.1/360 s, where the stiffness (k = 0 everywhere) asks nothing.
  Manipulator3Params p;
  p.friction = Vec3(0.0, 2.0, 0.0);
  p.stop_damping = 0.0;
  p.stop_stiffness = 0.0;
  p.max_substep_s = 0.01;
  p.obstacles.push_back(Obstacle{});
  p.obstacles.back().stiffness_npm = 0.0;
  EXPECT_NEAR(Manipulator3(p).substep(), 0.1 / 360.0, 1e-9);
}

namespace {
/// The worst error of the tip's velocity after one tick [m/s], as a fraction of that tick's own change
/// (floored at a tenth of the run's largest change), on ticks whose contact set changes and on the others —
/// each tick from the model's own state, against the same model with substeps a hundred times finer
/// (docs/MODELS.md, "Contact changes": a crossing tick must be within twice the worst ordinary tick).
struct TickErrors {
  double crossing = 0, ordinary = 0;
  int crossings = 0;
};

template <class Tau>
TickErrors tick_errors(const Manipulator3Params& p, const Tau& tau, int ticks) {
  Manipulator3Params fine = p;
  fine.max_substep_s = p.max_substep_s / 100;
  Manipulator3 model(p), reference(fine);
  std::vector<Vec3> change, error;
  std::vector<bool> crossed;
  for (int k = 0; k < ticks; ++k) {
    const Vec3 q = model.joints(), qd = model.rates();
    const Vec3 v0 = model.kinematics().jacobian(q) * qd;
    const Vec3 in_before = model.contact_joint_force();
    reference.set_state(q, qd);
    model.step(tau(k), kDt);
    reference.step(tau(k), kDt);
    const Vec3 v_model = model.kinematics().jacobian(model.joints()) * model.rates();
    const Vec3 v_ref = reference.kinematics().jacobian(reference.joints()) * reference.rates();
    change.push_back(v_ref - v0);
    error.push_back(v_model - v_ref);
    // A contact change: a point of link 3 entered or left within the tick (the force switched on or off).
    crossed.push_back((in_before.norm() > 0) != (model.contact_joint_force().norm() > 0) ||
                      (in_before.norm() > 0) != (reference.contact_joint_force().norm() > 0));
  }
  double largest = 0;
  for (const Vec3& c : change) largest = std::max(largest, c.norm());
  TickErrors e;
  for (std::size_t k = 0; k < change.size(); ++k) {
    const double fraction = error[k].norm() / std::max(change[k].norm(), 0.1 * largest);
    (crossed[k] ? e.crossing : e.ordinary) = std::max(crossed[k] ? e.crossing : e.ordinary, fraction);
    e.crossings += crossed[k];
  }
  return e;
}
}  // namespace

TEST(Manipulator3, ATickThatMeetsOrLeavesAnObstacleIsAsAccurateAsAnOrdinaryTick) {
  // The arm pushed along d3 (4 N) into the default wall (the plane x = 0.35 m), held there, then pulled out
  // (−4 N): each point of link 3 that enters or leaves starts or stops its damping inside the substep.
  Manipulator3Params p;
  p.obstacles.push_back(Obstacle{});
  p.obstacles.back().damping_nspm = 40.0;  // c·v·h per unsplit crossing: a clear mark on the tick
  const TickErrors e = tick_errors(
      p, [](int k) { return Vec3(0.0, 0.0, k < 400 ? 4.0 : -4.0); }, 700);
  std::printf("tip velocity error, fraction of the tick's change: crossing ticks %.4f (%d), ordinary %.4f\n",
              e.crossing, e.crossings, e.ordinary);
  ASSERT_GE(e.crossings, 2);
  EXPECT_LT(e.crossing, 2.0 * e.ordinary);
}
