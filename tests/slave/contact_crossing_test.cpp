// Ticks on which contact begins or ends, against the exact piecewise solution: each law's closed form up to
// the instant the law changes (found by bisection), then the next law's. Each tick starts from the model's
// own state, so what is measured is that tick's local error, as a fraction of the tick's own change of
// velocity. Before crossings were located inside the substep, contact began or ended at a substep boundary
// and on crossing ticks these fractions reached 0.3–4.8 (docs/MODELS.md, "Contact changes").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "slave/arm1dof.hpp"
#include "slave/scalpel_skin.hpp"
#include "support/closed_forms.hpp"

namespace forcelink::slave {
namespace {

using test::first_time_when;
using test::linear_response;
using test::Phase;

struct Law {
  double c, k;  // damping and stiffness of m·ẍ + c·ẋ + k·x = F on one axis
};

/// Where a body is, for its force laws: off the surface, pressing into it, or inside it but leaving faster
/// than it recovers (the no-pull clamp: no normal force).
enum class Region { kFree, kPressing, kClamped };

/// A body moving along a normal axis n (the surface at n = 0, contact where side·n < 0) and one tangential
/// axis t; `clamped(n)` is when the contact law's normal force would pull.
struct Body {
  double mass, side;
  Law free, pressing, clamped_normal, cutting;  // cutting: the tangential law in contact
  std::function<bool(Phase n)> clamped;

  Region region(Phase n) const {
    if (side * n.x >= 0) return Region::kFree;
    return clamped(n) ? Region::kClamped : Region::kPressing;
  }
  Law normal_law(Region r) const {
    return r == Region::kFree ? free : r == Region::kPressing ? pressing : clamped_normal;
  }
  Law tangential_law(Region r) const { return r == Region::kFree ? free : cutting; }
};

struct ExactTick {
  double vn, vt;
  bool crossed;  // the body met or left the surface
};

/// The exact velocities after dt from (n, t) under the constant forces (Fn, Ft), through every change of law.
ExactTick exact_tick(const Body& body, double Fn, double Ft, Phase n, Phase t, double dt) {
  const double m = body.mass;
  bool crossed = false;
  Region r = body.region(n);
  for (double left = dt; left > 0;) {
    const Law ln = body.normal_law(r), lt = body.tangential_law(r);
    const auto at = [&](double s) { return linear_response(m, ln.c, ln.k, Fn, n, s); };
    const double change = first_time_when([&](double s) { return body.region(at(s)) != r; }, left);
    const double s = change > 0 ? change : left;
    n = at(s);
    t = linear_response(m, lt.c, lt.k, Ft, t, s);
    left -= s;
    if (change > 0) {
      const Region next = body.region(n);
      crossed |= (next == Region::kFree) != (r == Region::kFree);
      r = next;
    }
  }
  return {n.v, t.v, crossed};
}

/// The worst fraction on the ticks where contact began or ended, and on the others. A tick's change of
/// velocity counts as at least a tenth of the run's largest: near rest, or when the velocity turns within the
/// tick, the net change is tiny and a fraction of it meaningless.
struct TickErrors {
  double crossing = 0.0, ordinary = 0.0;
  int crossings = 0;
};

/// Steps `env` from its initial state under a constant demand (x normal, y tangential), the surface at
/// position x = `offset`, and measures each tick against the exact solution.
TickErrors measure(Environment& env, const Body& body, const Vec3& demand, double offset, int ticks) {
  struct Tick {
    double error, change;
    bool crossed;
  };
  std::vector<Tick> run;
  for (int k = 0; k < ticks; ++k) {
    const EnvState before = env.state();
    const ExactTick exact =
        exact_tick(body, demand.x(), demand.y(), {before.position.x() - offset, before.velocity.x()},
                   {before.position.y(), before.velocity.y()}, 0.001);
    const EnvState& after = env.step(demand, 0.001);
    const double change = std::hypot(exact.vn - before.velocity.x(), exact.vt - before.velocity.y());
    const double error = std::hypot(after.velocity.x() - exact.vn, after.velocity.y() - exact.vt);
    run.push_back({error, change, exact.crossed || after.in_contact != before.in_contact});
  }
  double largest = 0;
  for (const Tick& t : run) largest = std::max(largest, t.change);
  TickErrors e;
  for (const Tick& t : run) {
    double& worst = t.crossed ? e.crossing : e.ordinary;
    worst = std::max(worst, t.error / std::max(t.change, 0.1 * largest));
    e.crossings += t.crossed;
  }
  return e;
}

Body scalpel_body(const ScalpelSkinParams& p) {
  const double B = p.free_damping_nspm;
  return {p.mass_kg,
          +1.0,
          {B, 0},
          {B + p.skin_damping_nspm, p.skin_stiffness_npm},
          {B, 0},
          {B + p.cutting_damping_nspm, 0},
          [p](Phase n) { return p.skin_stiffness_npm * n.x + p.skin_damping_nspm * n.v >= 0; }};
}

// Measured from the wall angle, the wall's side is θ − θ_w > 0.
Body arm_body(const RotaryArmParams& p) {
  const double B = p.friction_nms;
  return {p.inertia_kgm2,
          -1.0,
          {B, 0},
          {B + p.wall_damping_nms, p.wall_stiffness_nmprad},
          {B, 0},
          {B, 0},
          [p](Phase n) { return p.wall_stiffness_nmprad * n.x + p.wall_damping_nms * n.v <= 0; }};
}

/// Twenty starting points put the crossings at twenty places within a tick and its substeps.
template <class Run>
TickErrors over_phases(const Run& run) {
  TickErrors worst;
  for (int phase = 0; phase < 20; ++phase) {
    const TickErrors e = run(phase);
    EXPECT_GE(e.crossings, 1) << "phase " << phase;
    worst.crossing = std::max(worst.crossing, e.crossing);
    worst.ordinary = std::max(worst.ordinary, e.ordinary);
    worst.crossings += e.crossings;
  }
  return worst;
}

// A crossing tick is as accurate as the model's ordinary ticks: within twice their worst, and below 10 %.
void expect_as_accurate_as_ordinary_ticks(const TickErrors& e) {
  std::printf("worst fraction of a tick's change: crossing ticks %.4f, ordinary ticks %.4f\n", e.crossing,
              e.ordinary);
  EXPECT_LT(e.crossing, 2.0 * e.ordinary) << e.crossings << " crossing ticks";
  EXPECT_LT(e.crossing, 0.1);
}

TEST(ContactCrossing, ScalpelEnteringTheSkinWhileSliding) {
  expect_as_accurate_as_ordinary_ticks(over_phases([](int phase) {
    ScalpelSkinParams p;
    p.initial_position_m = {0.001 + 0.00005 * phase, 0, 0};
    ScalpelSkin s(p);
    return measure(s, scalpel_body(p), {-0.2, 0.05, 0}, 0.0, 60);
  }));
}

TEST(ContactCrossing, ScalpelPulledOutOfTheSkinWhileSliding) {
  expect_as_accurate_as_ordinary_ticks(over_phases([](int phase) {
    ScalpelSkinParams p;
    p.initial_position_m = {-0.002 - 0.00005 * phase, 0, 0};
    ScalpelSkin s(p);
    return measure(s, scalpel_body(p), {1.0, 1.0, 0}, 0.0, 40);
  }));
}

TEST(ContactCrossing, ArmDrivenIntoTheWallBouncesAndSettles) {
  expect_as_accurate_as_ordinary_ticks(over_phases([](int phase) {
    RotaryArmParams p;  // Table 1: the wall's own period is 5.4 ms, a few ticks
    p.initial_angle_rad = p.wall_angle_rad - 0.002 - 0.0001 * phase;
    Arm1Dof arm(p);
    return measure(arm, arm_body(p), {2e-4, 0, 0}, p.wall_angle_rad, 40);
  }));
}

}  // namespace
}  // namespace forcelink::slave
