// The passivity observer and controller (common/model/passivity.hpp) against their definitions: W_in counts
// only input, the controller never lets W_out pass the input received, and what it removes is exactly the
// excess, by a damper (a force against the velocity).
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "common/model/passivity.hpp"

namespace forcelink {
namespace {

TEST(Passivity, TheObserverIntegratesOnlyThePowerGoingIn) {
  EnergyInput in;
  in.add({2, 0, 0}, {0.5, 0, 0}, 0.1);   // +1 W for 0.1 s
  in.add({2, 0, 0}, {-0.5, 0, 0}, 0.1);  // −1 W: out, not in
  in.add({0, 3, 0}, {0, 0, 1}, 0.1);     // orthogonal: none
  EXPECT_DOUBLE_EQ(in.energy(), 0.1);
}

TEST(Passivity, WithinTheInputReceivedTheForceGoesOutUntouched) {
  PassivityController pc;
  const Vec3 f(1, 0, 0), v(0.2, 0, 0);
  EXPECT_EQ(pc.output(f, v, 1.0, 0.01, true), f);
  EXPECT_DOUBLE_EQ(pc.energy(), 0.002);
  EXPECT_EQ(pc.alpha(), 0.0);
}

TEST(Passivity, BeyondItADamperDissipatesExactlyTheExcessAndWOutStopsAtWIn) {
  PassivityController pc;
  const double dt = 0.001;
  double w_in = 0.0005;  // what the other side has put in so far [J]
  const Vec3 v(0.3, -0.1, 0.2);
  for (int k = 0; k < 200; ++k) {
    const Vec3 f(4, 1, -0.5);
    const double before = pc.energy();
    const Vec3 g = pc.output(f, v, w_in, dt, true);
    EXPECT_LE(pc.energy(), w_in + 1e-15) << k;
    if (pc.alpha() > 0) {
      EXPECT_TRUE((f - g).cross(v).norm() < 1e-12) << "the change is along v: a damper";
      EXPECT_NEAR(g.dot(v) * dt, w_in - before, 1e-15) << "output brought exactly to W_in";
      EXPECT_LE(g.norm(), 2 * f.norm());  // |α·v| ≤ |f| while W_out ≤ W_in held before
    }
    if (k == 100) w_in += 0.0002;  // more arrives: output resumes up to it
  }
  EXPECT_NEAR(pc.energy(), 0.0007, 1e-12);
  EXPECT_GT(pc.active_ticks(), 0u);
}

TEST(Passivity, DisabledItOnlyObserves) {
  PassivityController pc;
  const Vec3 f(4, 0, 0), v(1, 0, 0);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(pc.output(f, v, 0.0, 0.001, false), f);
  EXPECT_NEAR(pc.energy(), 0.04, 1e-12);  // the output it let through, beyond the zero input
  EXPECT_EQ(pc.active_ticks(), 0u);
}

}  // namespace
}  // namespace forcelink
