// The slave's loop in physical time, at the shipped rate and gains (configs/slave-analog-arm.yaml): seed
// 001's slave arm on a simulated board, held by the coupling closed at the slave against a master 0.1 rad
// away. The board integrates the arm over each tick on the torque held during it and executes each list in
// order; the loop reads, computes and writes within the tick. It must settle within its converters'
// quantisation — and the same check must fail when the write comes a tick late (the loop's old order), or
// the test could not tell the two apart.
#include <gtest/gtest.h>

#include <cmath>

#include "common/config/loader.hpp"
#include "slave/analog/analog_arm.hpp"
#include "slave/slave_config.hpp"
#include "slave/slave_core.hpp"
#include "support/source_dir.hpp"
#include "tests/comedi_sim/arm_plant.hpp"
#include "tests/comedi_sim/simulated_board.hpp"

using namespace forcelink;

namespace {
constexpr double kMasterRad = 0.1;  // where the master arm is held [rad]
constexpr double kSeconds = 2.0;

struct Hold {
  double dt = 0;               ///< [s] the shipped period
  double band_rad = 0;         ///< the converters' quantisation, as an angle (below)
  double last_outside_s = -1;  ///< [s] the last tick the arm was outside the band (−1: never)
  double worst_after_rad = 0;  ///< the largest |θ − θ_m| in the last half second
  double peak_v = 0;           ///< [V] the largest output
  bool faulted = false;
};

/// The shipped slave, coupled to a master held still at kMasterRad, for kSeconds of the board's time.
Hold hold_against_master(bool writes_late) {
  const auto config = config::load_or_default<slave::SlaveConfig>(
      forcelink::testing::source_file("configs/slave-analog-arm.yaml"));
  slave::AnalogArmParams params = config.environment.model.params<slave::AnalogArmParams>();
  Hold h;
  h.dt = 1.0 / config.rate_hz;
  // The band: one input step (the angle the loop sees is within it), plus the angle error whose coupling
  // torque is one output step (an error under it may leave the output on the code it was on).
  // 16-bit converters on ±10 V: 20 V / 65535 a step.
  const double step_v = 20.0 / 65535;
  const double k_f = config.coupling.stiffness.x();
  h.band_rad =
      std::abs(params.joint.rad_per_volt) * step_v + std::abs(params.joint.nm_per_volt) * step_v / k_f;
  comedi_sim::ArmPlant plant(RotaryArmParams{}, params.joint);  // Table 1's slave arm, its wall at 0.3 rad
  comedi_sim::ComediTestbed bed;
  params.joint.board = bed.add({.cycle_s = h.dt, .writes_late = writes_late},
                               [&](auto held, double dt, auto in) { plant(held, dt, in); });
  slave::SlaveCore core(std::make_unique<slave::AnalogArm>(params), config.demand_rules());
  protocol::ForceDemand d;
  d.master_position_m = {kMasterRad, 0, 0};
  d.force_n = {k_f * kMasterRad, 0, 0};  // the master's own half of the coupling: not zero, so engaged
  const int ticks = static_cast<int>(kSeconds / h.dt);
  for (int k = 0; k < ticks && !h.faulted; ++k) {
    h.faulted = core.step(d, false, static_cast<std::uint32_t>(k), 0, h.dt).model_fault;
    const double error = std::abs(bed.with(0, [&] { return plant.arm().angle(); }) - kMasterRad);
    if (error > h.band_rad) h.last_outside_s = k * h.dt;
    if (k * h.dt >= kSeconds - 0.5) h.worst_after_rad = std::max(h.worst_after_rad, error);
    h.peak_v = std::max(h.peak_v, std::abs(bed.output_v(0, 0)));
  }
  std::printf(
      "%s: %s; last outside the %.0f urad band at %.3f s; worst in the last 0.5 s %.0f urad; peak output "
      "%.2f V\n",
      writes_late ? "write a tick late (the old order)" : "read, compute, write in the tick",
      h.faulted ? "faulted" : "no fault", h.band_rad * 1e6, h.last_outside_s, h.worst_after_rad * 1e6,
      h.peak_v);
  return h;
}

/// The check: no fault, outside the band at first (the check could fail), inside it from kSettleS on. The
/// discrete loop's closed-loop poles at the shipped gains (docs/MODELS.md, "The loop's delay"): the slowest
/// pair at |z| = 0.771 a tick, a time constant of −T/ln|z| = 3.84 ms; 0.1 rad down to the 179 µrad band is
/// ln(0.1/179e-6) = 6.3 time constants, 24 ms; the bound is four times that. A write a tick late puts the
/// slowest pair at |z| = 0.975 (39 ms: 250 ms to the band), past it.
constexpr double kSettleS = 0.1;
bool settled(const Hold& h) {
  return !h.faulted && h.last_outside_s >= 0 && h.last_outside_s < kSettleS &&
         h.worst_after_rad <= h.band_rad;
}
}  // namespace

TEST(AnalogLoopTiming, TheShippedSlaveSettlesWithinItsQuantisationAgainstAMasterATenthOfARadianAway) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  EXPECT_TRUE(settled(hold_against_master(false)));
}

TEST(AnalogLoopTiming, AWriteATickLateMakesTheSameCheckFail) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  EXPECT_FALSE(settled(hold_against_master(true)));
}
