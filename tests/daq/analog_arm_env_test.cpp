// The slave's analog_arm environment through the DAQ layer and a simulated board: the disturbance observer
// against the known wall torque, the torque sensor, faults, and the server around it (0 V on a silent
// controller and on exit, a lockstep controller borrowing the arm).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "slave/analog/analog_arm.hpp"
#include "slave/slave_core.hpp"
#include "support/protocol_doc.hpp"
#include "support/slave_fixture.hpp"
#include "tests/comedi_sim/arm_plant.hpp"
#include "tests/comedi_sim/simulated_board.hpp"
#include "support/loop_tick.hpp"

using namespace forcelink;

namespace {
using forcelink::testing::kDt;

/// Seed 001's slave arm (Table 1, its wall at 0.3 rad) on a simulated board, stepped once a list. The plant
/// runs on umockdev's worker thread: the test reaches it through the board (and it outlives the board).
struct SlaveArmOnABoard {
  slave::AnalogArmParams params;
  std::unique_ptr<comedi_sim::ArmPlant> plant;
  comedi_sim::ComediTestbed bed;
  explicit SlaveArmOnABoard(comedi_sim::SimulatedBoardConfig board = {}, bool wall_clock = false) {
    params.joint.nm_per_volt = 0.1;  // 1 N·m at 10 V
    params.joint.amplifier_enable.channel = board.amplifier_enable;
    plant = std::make_unique<comedi_sim::ArmPlant>(RotaryArmParams{}, params.joint);
    board.cycle_s = wall_clock ? 0.0 : kDt;
    params.joint.board = bed.add(board, [this](auto held, double dt, auto in) { (*plant)(held, dt, in); });
  }
  /// The arm as the last list left it.
  [[nodiscard]] RotaryArm arm() const {
    return bed.with(0, [&] { return plant->arm(); });
  }
  void set_wire_broken(bool broken) {
    bed.with(0, [&] { plant->wire_broken = broken; });
  }
};
}  // namespace

TEST(AnalogArmEnvironment, TheObserverGivesTheWallTorqueThroughItsThreeLags) {
  SlaveArmOnABoard rig;
  slave::AnalogArm env(rig.params);
  const double w = 2 * std::numbers::pi * rig.params.observer.pole_hz;
  double lag[3] = {0, 0, 0};  // the closed form: the true wall torque through p³/(s + p)³, per tick
  double worst = 0, peak = 0;
  for (int k = 0; k < 2000; ++k) {
    const double demand = 0.5 + 0.4 * std::sin(2 * std::numbers::pi * 2.0 * k * kDt);  // [N·m] into the wall
    env.sense(kDt);
    const slave::EnvState& s = env.step(Vec3(demand, 0, 0), kDt);
    const RotaryArm arm = rig.arm();
    double in = arm.wall_torque(arm.angle(), arm.rate());
    for (double& y : lag) in = y += (in - y) * (1 - std::exp(-w * kDt));
    if (k > 200) worst = std::max(worst, std::abs(s.env_force.x() - lag[2]));  // past the first contact
    peak = std::max(peak, lag[2]);
    EXPECT_NEAR(s.position.x(), arm.angle(), 1e-4);  // within an input step (92 µrad)
  }
  std::printf("observer on the board: worst |tau_hat - lagged tau_wall| %.2e N*m of a peak %.3f\n", worst,
              peak);
  EXPECT_GT(peak, 0.5);
  EXPECT_LT(worst, 0.03 * peak);
  EXPECT_TRUE(env.state().in_contact);
}

TEST(AnalogArmEnvironment, InputNoiseOfAMillivoltCostsTheEstimateLittle) {
  // 1 mV of noise on the angle input (3 input steps, 0.3 mrad): the estimate's noise is the observer's
  // J·p²·δθ (docs/MODELS.md) — about 3·10⁻⁵ N·m here, against a wall torque of 0.5 N·m.
  SlaveArmOnABoard rig({.noise_v = 1e-3, .seed = 7});
  slave::AnalogArm env(rig.params);
  double worst = 0;
  for (int k = 0; k < 1500; ++k) {
    env.sense(kDt);
    env.step(Vec3(0.5, 0, 0), kDt);
    const RotaryArm arm = rig.arm();
    if (k > 1000)
      worst = std::max(worst, std::abs(env.state().env_force.x() - arm.wall_torque(arm.angle(), arm.rate())));
  }
  std::printf("with 1 mV of input noise, at rest on the wall: worst |tau_hat - tau_wall| %.2e N*m\n", worst);
  EXPECT_LT(worst, 1e-4);  // three times the estimate above
}

TEST(AnalogArmEnvironment, AZeroDemandFromADisengagedMasterIsZeroVoltsWithTheCouplingAtTheSlave) {
  SlaveArmOnABoard rig;
  slave::SlaveCoupling coupling;
  coupling.at_slave = true;
  slave::SlaveCore core(std::make_unique<slave::AnalogArm>(rig.params), slave::DemandRules(1.0, coupling));
  protocol::ForceDemand d;
  d.master_position_m = {0.2, 0, 0};  // the master 0.2 rad away, engaged: the slave pulls toward it
  d.force_n = {0.2, 0, 0};
  core.step(d, false, 1, 0, kDt);
  EXPECT_NEAR(rig.bed.output_v(0, 0), 2.0, 1e-3);  // K_f·0.2 rad = 0.2 N·m = 2 V
  d.force_n = {0, 0, 0};                           // not engaged (aligning, disabled): the arm is left free
  core.step(d, false, 2, 0, kDt);
  EXPECT_NEAR(rig.bed.output_v(0, 0), 0.0, 1e-3);
}

TEST(AnalogArmEnvironment, AWiredTorqueSensorIsReportedAsIs) {
  SlaveArmOnABoard rig;
  rig.params.joint.torque_sensor.wired = true;
  rig.params.joint.torque_sensor.nm_per_volt = 0.5;  // ±5 N·m: the first impact overshoots
  rig.bed.with(
      0, [&] { rig.plant = std::make_unique<comedi_sim::ArmPlant>(RotaryArmParams{}, rig.params.joint); });
  slave::AnalogArm env(rig.params);
  for (int k = 0; k < 500; ++k) {
    env.sense(kDt);
    env.step(Vec3(0.5, 0, 0), kDt);
  }
  const RotaryArm arm = rig.arm();
  ASSERT_FALSE(env.fault()) << env.fault().text;
  EXPECT_NEAR(env.state().env_force.x(), arm.wall_torque(arm.angle(), arm.rate()), 2e-4);  // a 16-bit step
  EXPECT_NEAR(env.state().env_force.x(), 0.5, 0.01);  // at rest on the wall: all the push goes into it
}

TEST(AnalogArmEnvironment, ItsWelcomeParametersAreTheDocumentedOnes) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  SlaveArmOnABoard rig;
  EXPECT_EQ(forcelink::testing::welcome_parameter_names(slave::AnalogArm(rig.params)),
            forcelink::testing::documented_parameters("analog_arm"));
}

TEST(AnalogArmEnvironment, ABrokenWireIsALastingFaultAtZeroVolts) {
  SlaveArmOnABoard rig({.amplifier_enable = 2});
  slave::SlaveCore core(std::make_unique<slave::AnalogArm>(rig.params), 1.0);
  protocol::ForceDemand d;
  d.force_n = {0.3, 0, 0};
  EXPECT_FALSE(core.step(d, false, 1, 0, kDt).model_fault);
  EXPECT_NEAR(rig.bed.output_v(0, 0), 3.0, 1e-3);
  EXPECT_TRUE(rig.bed.line_high(0, 2));
  rig.set_wire_broken(true);
  EXPECT_TRUE(core.step(d, false, 2, 0, kDt).model_fault);
  EXPECT_NEAR(rig.bed.output_v(0, 0), 0.0, 1e-3);
  EXPECT_FALSE(rig.bed.line_high(0, 2));
  rig.set_wire_broken(false);  // a fault lasts: a wire that touches again is not trusted
  EXPECT_TRUE(core.step(d, false, 3, 0, kDt).model_fault);
  EXPECT_NEAR(rig.bed.output_v(0, 0), 0.0, 1e-3);
  EXPECT_NE(std::string(core.hardware()->fault().text).find("environment.analog_arm.angle_input reads the end"),
            std::string::npos);
}

TEST(AnalogArmEnvironment, AHeartbeatEnableLineTogglesEveryTickAndItsWatchdogHoldsTheAmplifierOnMeanwhile) {
  // The line through a retriggerable monostable that holds the enable 3 ticks after each edge.
  SlaveArmOnABoard rig({.amplifier_enable = 2, .heartbeat_hold_s = 3 * kDt});
  rig.params.joint.amplifier_enable.heartbeat = true;
  slave::SlaveCore core(std::make_unique<slave::AnalogArm>(rig.params), 1.0);
  protocol::ForceDemand d;
  d.force_n = {0.1, 0, 0};
  const std::uint64_t before = rig.bed.line_edges(0, 2);
  int enabled = 0;
  for (std::uint32_t k = 0; k < 100; ++k) {
    ASSERT_FALSE(core.step(d, false, k, 0, kDt).model_fault);
    enabled += rig.bed.amplifier_enabled(0) ? 1 : 0;
  }
  EXPECT_EQ(rig.bed.line_edges(0, 2) - before, 100u);  // one edge a tick: a square wave at half the rate
  EXPECT_EQ(enabled, 100);
  EXPECT_GT(rig.arm().angle(), 0.01);  // the torque reached the arm through the amplifier
  // A loop that stops writing stops the edges, and the watchdog's hold runs out.
  EXPECT_FALSE(rig.bed.amplifier_enabled(0, 3 * kDt + 1e-6));
}

namespace {
slave::SlaveConfig slave_on(const slave::AnalogArmParams& params, double watchdog_ms) {
  slave::SlaveConfig c;
  c.environment.model.select("analog_arm");
  c.environment.model.params<slave::AnalogArmParams>() = params;
  c.max_demand = 1.0;
  c.watchdog_ms = watchdog_ms;
  return c;
}

std::uint32_t send_demand(FrameSocket& s, double torque) {
  protocol::ForceDemand d;
  d.force_n = {torque, 0, 0};
  return s.send(d);
}
}  // namespace

TEST(AnalogArmEnvironment, TheRealtimeSlaveGoesToZeroVoltsWhenItsControllerFallsSilentAndOnExit) {
  SlaveArmOnABoard rig({.amplifier_enable = 0}, true);
  {
    forcelink::testing::SlaveFixture slave(slave_on(rig.params, 25));
    EXPECT_TRUE(rig.bed.line_high(0, 0));
    auto c = slave.join(protocol::Role::kController, protocol::Mode::kRealtime, "test");
    // Demands every millisecond until the board puts out 2 V: a loaded host may stall this thread past the
    // watchdog now and then (0 V meanwhile, rightly), so the test waits for the condition, not a count.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    int sent = 0;
    while ((sent < 50 || std::abs(rig.bed.output_v(0, 0) - 2.0) > 1e-3) &&
           std::chrono::steady_clock::now() < until) {
      send_demand(*c, 0.2);
      ++sent;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    EXPECT_NEAR(rig.bed.output_v(0, 0), 2.0, 1e-3);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // silent past the watchdog
    EXPECT_NEAR(rig.bed.output_v(0, 0), 0.0, 1e-3);
    send_demand(*c, 0.2);
  }
  EXPECT_NEAR(rig.bed.output_v(0, 0), 0.0, 1e-3);
  EXPECT_FALSE(rig.bed.line_high(0, 0));
}

TEST(AnalogArmEnvironment, ALockstepControllerBorrowsTheArmFromTheLoop) {
  SlaveArmOnABoard rig;
  forcelink::testing::SlaveFixture slave(slave_on(rig.params, 2000));
  protocol::Welcome w;
  auto c = slave.join(protocol::Role::kController, protocol::Mode::kLockstep, "test", &w);
  EXPECT_EQ(w.environment_name, "analog_arm");
  const std::uint64_t before = rig.bed.instruction_lists(0);
  for (int k = 0; k < 100; ++k) {
    const std::uint32_t sequence = send_demand(*c, 0.2);
    const auto fb = forcelink::testing::expect_message<protocol::EnvFeedback>(*c);
    ASSERT_EQ(fb.echo_sequence, sequence);
    ASSERT_FALSE(fb.model_fault);
  }
  // Two lists per demand (its reads, then its writes), none from the loop meanwhile: the arm moved in
  // lockstep time.
  EXPECT_EQ(rig.bed.instruction_lists(0) - before, 200u);
  EXPECT_NEAR(rig.bed.output_v(0, 0), 2.0, 1e-3);
  c.reset();  // the controller leaves: the loop takes the arm back at zero demand
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (std::abs(rig.bed.output_v(0, 0)) > 1e-3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_NEAR(rig.bed.output_v(0, 0), 0.0, 1e-3);
}

TEST(AnalogArmEnvironment, OneArmCannotBeCopiedForIndependentSessions) {
  SlaveArmOnABoard rig;
  slave::SlaveConfig c = slave_on(rig.params, 25);
  c.sessions = slave::Sessions::kIndependent;
  std::string error = "(no error)";
  try {
    forcelink::testing::SlaveFixture slave(c);
  } catch (const ConfigError& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("analog_arm is one physical arm: use sessions: shared"), std::string::npos) << error;
}
