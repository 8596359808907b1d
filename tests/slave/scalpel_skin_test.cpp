#include "slave/scalpel_skin.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace forcelink::slave {
namespace {

ScalpelSkinParams free_space(double mass, double B) {
  ScalpelSkinParams p;
  p.mass_kg = mass;
  p.free_damping_nspm = B;
  p.initial_position_m = {1.0, 0.0, 0.0};  // far above the skin
  return p;
}

TEST(ScalpelSkin, FreeMotionWithDampingFollowsTheExponential) {
  // m·dv/dt = F − B·v, v(0) = 0  ⇒  v(t) = (F/B)(1 − e^(−B·t/m)).
  const double m = 0.05, B = 2.0, F = 0.5, dt = 0.001;
  ScalpelSkin s(free_space(m, B));
  for (int k = 1; k <= 200; ++k) {
    s.step({0, F, 0}, dt);
    const double t = k * dt;
    const double expected = F / B * (1 - std::exp(-B * t / m));
    // First-order integrator, substep h: error ≲ (B/m)·h·v_max ≈ 40·0.00025·0.25 = 2.5e-3 m/s at worst; the
    // bound below (1 % of the terminal speed) holds with margin.
    ASSERT_NEAR(s.state().velocity.y(), expected, 0.01 * F / B) << "t = " << t;
  }
}

TEST(ScalpelSkin, FreeMotionWithoutDampingAcceleratesUniformly) {
  // B = 0: x(t) = x0 + F·t²/(2m); symplectic Euler gives x_n = F·h²·n(n+1)/(2m), so the error is F·h·t/(2m).
  const double m = 0.05, F = 0.1, dt = 0.002;
  ScalpelSkin s(free_space(m, 0.0));
  for (int k = 0; k < 500; ++k) s.step({0, 0, F}, dt);
  const double t = 1.0;
  EXPECT_NEAR(s.state().velocity.z(), F / m * t, 1e-9);
  EXPECT_NEAR(s.state().position.z(), F * t * t / (2 * m), F * 0.0005 * t / (2 * m) * 1.01 + 1e-12);
}

TEST(ScalpelSkin, StaticDepthUnderAConstantPushIsForceOverStiffness) {
  // Equilibrium inside the skin: F_s,x = F_e,x = k_e·x  ⇒  depth = F/k_e.
  ScalpelSkinParams p;
  p.initial_position_m = {0.0, 0.0, 0.0};
  ScalpelSkin s(p);
  const double F = 0.6;
  for (int k = 0; k < 5000; ++k) s.step({-F, 0, 0}, 0.001);
  EXPECT_NEAR(s.state().depth, F / p.skin_stiffness_npm, 1e-6);
  EXPECT_TRUE(s.state().in_contact);
  EXPECT_NEAR(s.state().env_force.x(), -F, 1e-6);  // the scalpel pushes the skin down (−x)
}

TEST(ScalpelSkin, SkinNeverPullsTheScalpel) {
  ScalpelSkinParams p;
  ScalpelSkin s(p);
  // Inside the skin and leaving fast: k_e·x + c_e·ẋ = 150·(−0.001) + 1.5·(+1) > 0 would pull; clamped to 0.
  EXPECT_EQ(s.skin_force({-0.001, 0, 0}, {1.0, 0, 0}).x(), 0.0);
  EXPECT_LT(s.skin_force({-0.001, 0, 0}, {0.0, 0, 0}).x(), 0.0);
}

TEST(ScalpelSkin, CuttingForceOpposesMotionInsideAndVanishesOutside) {
  ScalpelSkinParams p;
  ScalpelSkin s(p);
  const Vec3 v{0, 0.2, -0.1};
  const Vec3 inside = s.skin_force({-0.002, 0, 0}, v);
  // F_e = b·v along u2, u3 (eq. 7); the skin acts on the scalpel with −F_e: against the motion.
  EXPECT_DOUBLE_EQ(inside.y(), p.cutting_damping_nspm * 0.2);
  EXPECT_DOUBLE_EQ(inside.z(), p.cutting_damping_nspm * -0.1);
  EXPECT_LT((-inside).dot(v), 0.0);
  EXPECT_EQ(s.skin_force({0.002, 0, 0}, v), Vec3::Zero());
}

TEST(ScalpelSkin, ContactIsPassiveOverAPressAndReleaseCycle) {
  ScalpelSkinParams p;
  p.initial_position_m = {0.01, 0, 0};
  ScalpelSkin s(p);
  for (int k = 0; k < 400; ++k) s.step({-1.5, 0.3, 0}, 0.001);  // press in while sliding
  EXPECT_TRUE(s.state().in_contact);
  for (int k = 0; k < 400; ++k) s.step({+2.0, 0, 0}, 0.001);  // pull out fast
  EXPECT_FALSE(s.state().in_contact);
  // The skin returned no more energy than it absorbed.
  EXPECT_GE(s.skin_energy_absorbed(), 0.0);
}

TEST(ScalpelSkin, AnUndampedSampledSkinWithCoarseStepsIsNotPassive) {
  // The passivity test above can fail: with c_e = 0 and one coarse substep, the sampled spring creates
  // energy (Colgate: needs c_e > k_e·h/2). The substep rule is what keeps the default model passive.
  ScalpelSkinParams p;
  p.skin_damping_nspm = 0.0;
  p.cutting_damping_nspm = 0.0;
  p.free_damping_nspm = 0.0;
  p.skin_stiffness_npm = 2000.0;
  p.max_substep_s = 0.002;
  p.mass_kg = 1.0;  // ω·h = √2000·0.002 ≈ 0.09: the rule allows one 2 ms substep
  p.initial_position_m = {0.001, 0, 0};
  ScalpelSkin s(p);
  for (int k = 0; k < 200; ++k) s.step({k < 20 ? -20.0 : 0.0, 0, 0}, 0.002);
  EXPECT_LT(s.skin_energy_absorbed(), 0.0);
}

double trajectory_error(int substeps_per_tick) {
  // Free damped motion under a sine force held over each 1 ms tick. The reference is the same model with
  // 1024 substeps per tick: what remains is the integrator's own error at the coarse substep.
  ScalpelSkinParams coarse = free_space(0.05, 2.0);
  coarse.max_substep_s = 0.001 / substeps_per_tick;
  ScalpelSkinParams fine = coarse;
  fine.max_substep_s = 0.001 / 1024;
  ScalpelSkin t(coarse), r(fine);
  const double w = 2 * M_PI * 2.0, F0 = 0.5, dt = 0.001;
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {
    const Vec3 f{0, F0 * std::sin(w * k * dt), 0};
    t.step(f, dt);
    r.step(f, dt);
    worst = std::max(worst, std::fabs(t.state().position.y() - r.state().position.y()));
  }
  return worst;
}

TEST(ScalpelSkin, HalvingTheSubstepHalvesTheErrorAsAFirstOrderMethodShould) {
  const double e1 = trajectory_error(4), e2 = trajectory_error(8), e3 = trajectory_error(16);
  // Semi-implicit Euler is first order: error ∝ h, so each halving divides the error by about 2.
  EXPECT_NEAR(e1 / e2, 2.0, 0.3) << e1 << " " << e2;
  EXPECT_NEAR(e2 / e3, 2.0, 0.3) << e2 << " " << e3;
}

TEST(ScalpelSkin, StaysStableWithStiffSkinAt500Hz) {
  ScalpelSkinParams p;
  p.skin_stiffness_npm = 5000.0;  // 33× the default
  p.mass_kg = 0.01;
  p.initial_position_m = {0.0, 0, 0};
  ScalpelSkin s(p);
  for (int k = 0; k < 2000; ++k) s.step({-1.0, 0, 0}, 0.002);
  EXPECT_NEAR(s.state().depth, 1.0 / 5000.0, 1e-6);
  EXPECT_LT(s.state().velocity.norm(), 1e-6);
}

}  // namespace
}  // namespace forcelink::slave

#include "common/config/loader.hpp"
#include "slave/slave_config.hpp"

namespace forcelink::slave {
namespace {

std::string slave_config_error(const std::string& text) {
  try {
    config::load_string<SlaveConfig>(text, "slave.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelBounds, ConfigsThatWouldMakeTheIntegratorSpinOrDivergeAreRefusedAtLoad) {
  // Each was accepted before: the slave then spun at 100 % CPU (1e-12 s substeps) or sent NaN.
  EXPECT_NE(slave_config_error("environment:\n  scalpel_skin:\n    mass_kg: 1e-300\n")
                .find("slave.yaml:3: key 'environment.scalpel_skin.mass_kg': the model is too stiff"),
            std::string::npos);
  EXPECT_NE(slave_config_error("environment:\n  scalpel_skin:\n    max_substep_s: 1e-12\n")
                .find("key 'environment.scalpel_skin.max_substep_s': must be"),
            std::string::npos);
  EXPECT_NE(slave_config_error("environment:\n  model: arm1dof\n  arm1dof:\n    inertia_kgm2: 1e-12\n")
                .find("key 'environment.arm1dof.inertia_kgm2': the model is too stiff"),
            std::string::npos);
  EXPECT_EQ(slave_config_error("environment:\n  scalpel_skin:\n    mass_kg: 0.01\n"),
            "");  // still well posed
}

}  // namespace
}  // namespace forcelink::slave
