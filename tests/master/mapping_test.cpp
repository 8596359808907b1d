#include "master/control/mapping.hpp"

#include <gtest/gtest.h>

#include "master/control/master_controller.hpp"
#include "master/control/velocity_estimator.hpp"

namespace forcelink::master {
namespace {

protocol::EnvFeedback feedback_with_force(const Vec3& fe) {
  protocol::EnvFeedback fb;
  fb.env_force_n = to_wire(fe);
  return fb;
}

TEST(Mapping, PositionForceIsASpringOnTheHandle) {
  MappingConfig c;
  c.kind = MappingKind::kPositionForce;
  c.stiffness_npm = 20.0;
  const Mapping m(c);
  // Eq. 1: F_s = k·p_m = 20·(0.01, −0.02, 0.005).
  EXPECT_EQ(m.demand({0.01, -0.02, 0.005}, Vec3::Zero(), {}), Vec3(0.2, -0.4, 0.1));
}

TEST(Mapping, VelocityForceIsADamperOnTheHandle) {
  MappingConfig c;
  c.kind = MappingKind::kVelocityForce;
  c.damping_nspm = 10.0;
  const Mapping m(c);
  // Eq. 5: F_s = c·v_m.
  EXPECT_EQ(m.demand({0.04, 0, 0}, {0.1, 0, -0.2}, {}), Vec3(1.0, 0, -2.0));
}

TEST(Mapping, OperatorForceAddsTheEnvironmentForce) {
  const Mapping m(MappingConfig{});
  // Eq. 2: F_m = F_s + F_e.
  EXPECT_EQ(m.operator_force({1, 0, 0}, feedback_with_force({-0.5, 0.25, 0})), Vec3(0.5, 0.25, 0));
}

TEST(Mapping, CouplingIsASpringDamperBetweenMasterAndSlave) {
  MappingConfig c;
  c.kind = MappingKind::kCoupling;
  c.coupling_stiffness.setConstant(1.0);
  c.coupling_damping.setConstant(0.01);
  const Mapping m(c);
  protocol::EnvFeedback fb;
  fb.slave_position_m = {0.1, 0, 0};
  fb.slave_velocity_mps = {0.5, 0, 0};
  fb.env_force_n = {0.3, 0, 0};
  // F_s = K_f·(0.3 − 0.1) + B_f·(1.5 − 0.5) = 0.2 + 0.01 = 0.21; the coupling renders F_s alone.
  const Vec3 fs = m.demand({0.3, 0, 0}, {1.5, 0, 0}, fb);
  EXPECT_NEAR(fs.x(), 0.21, 1e-15);
  EXPECT_EQ(m.operator_force(fs, fb), fs);
}

TEST(VelocityEstimator, IsExactOnARampOnceSettled) {
  VelocityEstimator e(30.0);
  for (int k = 0; k < 1000; ++k) e.update({0.05 * k * 0.001, 0, 0}, 0.001);
  EXPECT_NEAR(e.velocity().x(), 0.05, 1e-9);
}

TEST(VelocityEstimator, AttenuatesASineAsAFirstOrderLowPass) {
  // |H(f)| of a first-order low-pass at f = f_c is 1/√2 (the discrete filter is within 1 % at f ≪ rate).
  const double fc = 30.0, dt = 0.0001;
  VelocityEstimator e(fc);
  double peak = 0;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * dt;
    e.update({std::sin(2 * M_PI * fc * t) / (2 * M_PI * fc), 0, 0}, dt);  // velocity amplitude 1
    if (t > 1.0) peak = std::max(peak, std::fabs(e.velocity().x()));
  }
  EXPECT_NEAR(peak, 1.0 / std::sqrt(2.0), 0.01);
}

/// A handle held where the test puts it; records what the device was asked to render.
class HeldHandle final : public Device {
 public:
  Vec3 position = Vec3::Zero();
  Vec3 last_render = Vec3::Constant(99);
  [[nodiscard]] std::string name() const override { return "held"; }
  [[nodiscard]] DeviceLimits limits() const override { return {2.0, 0.05}; }
  [[nodiscard]] HandleState read() const override { return {position, Vec3::Zero(), false}; }
  void render(const Vec3& f, double) override { last_render = f; }
};

/// One tick as the trial runner does it: read the handle, step, render.
MasterTick tick(MasterController& ctl, HeldHandle& h, const protocol::EnvFeedback& fb, bool link_ok) {
  const MasterTick t = ctl.step(h.read(), fb, link_ok, 0.001);
  h.render(t.render_force, 0.001);
  return t;
}

TEST(MasterController, SaturatesTheRenderedForceAndCountsIt) {
  HeldHandle h;
  MappingConfig c;
  c.kind = MappingKind::kPositionForce;
  c.stiffness_npm = 100.0;
  c.engage_below = 10.0;
  MasterController ctl(c, h.limits());
  h.position = {0.03, 0.0, 0.0};  // F_s = 3 N > the device's 2 N
  const MasterTick t = tick(ctl, h, {}, true);
  EXPECT_TRUE(t.saturated);
  EXPECT_NEAR(t.operator_force.norm(), 2.0, 1e-12);
  EXPECT_NEAR(h.last_render.x(), -2.0, 1e-12);  // the device pushes the handle back toward the centre
  EXPECT_EQ(t.demand.force_n[0], 3.0);          // the demand itself is the slave's to clamp
  EXPECT_EQ(ctl.saturations(), 1u);
}

TEST(MasterController, RendersZeroAtOnceWhenTheLinkIsLost) {
  HeldHandle h;
  MappingConfig c;
  c.kind = MappingKind::kPositionForce;
  MasterController ctl(c, h.limits());
  tick(ctl, h, feedback_with_force({-1, 0, 0}), true);
  ASSERT_EQ(ctl.engagement(), Engagement::kEnabled);
  h.position = {0.02, 0, 0};
  const MasterTick lost = tick(ctl, h, feedback_with_force({-1, 0, 0}), false);
  EXPECT_EQ(lost.engagement, Engagement::kDisabled);
  EXPECT_EQ(h.last_render, Vec3::Zero());
  EXPECT_EQ(to_vec(lost.demand.force_n), Vec3::Zero());
  EXPECT_EQ(ctl.watchdog_trips(), 1u);
}

TEST(MasterController, ResumesAfterReconnectOnlyWithTheHandleNearTheCentre) {
  HeldHandle h;
  MappingConfig c;
  c.kind = MappingKind::kPositionForce;
  c.stiffness_npm = 20.0;
  c.engage_below = 0.2;  // neutral: |k·p| < 0.2 N ⇔ |p| < 1 cm
  MasterController ctl(c, h.limits());
  tick(ctl, h, {}, false);
  h.position = {0.03, 0, 0};  // the link comes back with the handle 3 cm off centre
  for (int k = 0; k < 10; ++k) {
    const MasterTick t = tick(ctl, h, {}, true);
    EXPECT_EQ(t.engagement, Engagement::kAligning);
    EXPECT_EQ(to_vec(t.demand.force_n), Vec3::Zero());
  }
  h.position = {0.005, 0, 0};
  const MasterTick t = tick(ctl, h, {}, true);
  EXPECT_EQ(t.engagement, Engagement::kEnabled);
  EXPECT_NEAR(t.demand.force_n[0], 0.1, 1e-12);
}

TEST(MasterController, ItsPassivityPortObservesThePowerTheHandleActuallyExchanges) {
  // The handle shakes at 8 Hz, ±2 mm, against F_e = −1 N on x. The F_e part of the rendered force does the
  // work (−F_e)·Δp on the handle over each tick: the backward port's W_out must be Σ max((−F_e)·Δp, 0),
  // the positive half of the travel, not what the 30 Hz velocity estimate (a lag and 3.4 % less amplitude
  // at 8 Hz) would make of it.
  HeldHandle h;
  MappingConfig c;
  c.kind = MappingKind::kPositionForce;
  c.stiffness_npm = 20.0;
  c.engage_below = 10.0;
  MasterController ctl(c, h.limits(), PassivityMode::kNone);
  const protocol::EnvFeedback fb = feedback_with_force({-1, 0, 0});
  const double dt = 0.001;
  double exchanged = 0;
  Vec3 last = h.position;
  for (int k = 0; k < 2000; ++k) {
    h.position = {0.002 * std::sin(2 * M_PI * 8 * k * dt), 0, 0};
    const MasterTick t = tick(ctl, h, fb, true);
    ASSERT_EQ(t.engagement, Engagement::kEnabled);
    exchanged += std::max(0.0, Vec3(1, 0, 0).dot(h.position - last));
    last = h.position;
  }
  // 16 periods × 4 mm of travel in +x, at 1 N: 64 mJ.
  EXPECT_GT(exchanged, 0.060);
  EXPECT_NEAR(ctl.energy().backward_out, exchanged, 1e-12 * exchanged);
}

TEST(HandleWorkspace, AxesAreASignedPermutationOrRefused) {
  const auto r = HandleWorkspace::parse_axes("-z,-x,y");
  ASSERT_TRUE(r);
  EXPECT_EQ(*r * Vec3(1, 2, 3), Vec3(-3, -1, 2));  // slave x = −handle z, y = −handle x, z = handle y
  EXPECT_TRUE(HandleWorkspace::parse_axes("x y z"));
  for (const char* bad : {"", "x,y", "x,x,z", "x,y,z,x", "x,y,w", "-,y,z", "x,y,zz"})
    EXPECT_FALSE(HandleWorkspace::parse_axes(bad)) << bad;
}

TEST(Mapping, ACartesianCouplingMapsTheHandleIntoTheSlavesWorkspaceAndRendersInTheHandlesAxes) {
  MappingConfig c;
  c.kind = MappingKind::kCoupling;
  c.coupling_stiffness = Vec3::Constant(300);
  c.coupling_damping = Vec3::Zero();
  c.workspace.origin_m = {0.2, 0.1, 0.15};
  c.workspace.scale = 5;
  c.workspace.axes = "-z,-x,y";
  const Mapping m(c);
  const Vec3 p(0.01, 0.02, -0.03);
  const Vec3 x = m.to_slave(p);
  EXPECT_TRUE(x.isApprox(Vec3(0.2 + 0.15, 0.1 - 0.05, 0.15 + 0.1))) << x.transpose();
  EXPECT_TRUE(m.from_slave(x).isApprox(p));
  EXPECT_TRUE(m.rate_to_slave(Vec3(1, 0, 0)).isApprox(Vec3(0, -5, 0)));
  // The slave 1 cm further along its y than the handle asks: the spring pulls the slave by +3 N along y,
  // and the operator holds 3 N along the handle axis that is the slave's y (−x), not scaled.
  protocol::EnvFeedback fb;
  fb.slave_position_m = to_wire(Vec3(x + Vec3(0, 0.01, 0)));
  const Vec3 fs = m.demand(p, Vec3::Zero(), fb);
  EXPECT_TRUE(fs.isApprox(Vec3(0, -3, 0))) << fs.transpose();
  EXPECT_TRUE(m.operator_force(fs, fb).isApprox(Vec3(3, 0, 0)));
}

TEST(Mapping, TheWorkspaceIsOnlyTheCouplings) {
  MappingConfig c;
  c.kind = MappingKind::kPositionForce;
  c.workspace.origin_m = {1, 1, 1};
  c.workspace.scale = 3;
  const Mapping m(c);
  EXPECT_EQ(m.to_slave({0.01, 0, 0}), Vec3(0.01, 0, 0));  // the scalpel's handle is not a slave point
}

}  // namespace
}  // namespace forcelink::master
