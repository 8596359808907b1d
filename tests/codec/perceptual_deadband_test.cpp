// The perceptual deadband's send rule, its floor, its keep-alives and the receiver's hold
// (common/codec/perceptual_deadband.hpp, common/codec/deadband_messages.hpp).
#include <gtest/gtest.h>

#include "common/codec/deadband_messages.hpp"

namespace forcelink {
namespace {

using Send = PerceptualDeadband::Send;

DeadbandConfig ten_percent(double floor = 0.02) {
  DeadbandConfig c;
  c.k = 0.10;
  c.floor = floor;
  return c;
}

TEST(PerceptualDeadband, SendsASampleJustOutsideTheThresholdAndNoneJustInside) {
  PerceptualDeadband codec(ten_percent(), 1000);
  ASSERT_EQ(codec.offer(Vec3(2.0, 0, 0)), Send::kSample);  // the first is always sent
  // 10 % of |2 N| is 0.2 N: a change of 0.2 N less a hair stays in, 0.2 N and a hair leaves.
  EXPECT_EQ(codec.offer(Vec3(2.2 - 1e-9, 0, 0)), Send::kNothing);
  EXPECT_EQ(codec.offer(Vec3(1.8 + 1e-9, 0, 0)), Send::kNothing);
  EXPECT_EQ(codec.offer(Vec3(2.0, 0.2 - 1e-9, 0)), Send::kNothing);  // a ball: any direction the same
  EXPECT_EQ(codec.offer(Vec3(2.2 + 1e-9, 0, 0)), Send::kSample);
  // The deadband is around the new sample now: 10 % of 2.2 N.
  EXPECT_EQ(codec.offer(Vec3(2.2 + 0.22 - 1e-9, 0, 0)), Send::kNothing);
  EXPECT_EQ(codec.offer(Vec3(2.2 - 0.22 - 1e-9, 0, 0)), Send::kSample);
  EXPECT_EQ(codec.samples(), 3u);
}

TEST(PerceptualDeadband, TheFloorKeepsNoiseAroundZeroOffTheWire) {
  PerceptualDeadband codec(ten_percent(0.05), 1000);
  ASSERT_EQ(codec.offer(Vec3::Zero()), Send::kSample);
  // Around 0 N, 10 % of the last sample is nothing: the floor alone decides.
  for (double noise : {0.01, -0.03, 0.048, -0.048, 0.0})
    EXPECT_EQ(codec.offer(Vec3(noise, noise * 0.2, 0)), Send::kNothing) << noise;
  EXPECT_EQ(codec.offer(Vec3(0.051, 0, 0)), Send::kSample);
  // At 0.051 N the relative width (0.005 N) is below the floor: the floor still holds.
  EXPECT_EQ(codec.offer(Vec3(0.051 + 0.049, 0, 0)), Send::kNothing);
}

TEST(PerceptualDeadband, ANonFiniteSampleAndAChangedFlagAreSentAtOnce) {
  PerceptualDeadband codec(ten_percent(), 1000);
  codec.offer(Vec3(1, 0, 0));
  EXPECT_EQ(codec.offer(Vec3(1, 0, 0), true), Send::kSample);
  EXPECT_EQ(codec.offer(Vec3(std::nan(""), 0, 0)), Send::kSample);
}

TEST(PerceptualDeadband, KeepAlivesComeEveryIntervalWhileTheSignalHolds) {
  PerceptualDeadband codec(ten_percent(), 10);
  ASSERT_EQ(codec.offer(Vec3(1, 0, 0)), Send::kSample);
  for (int interval = 0; interval < 5; ++interval) {
    for (int i = 0; i < 9; ++i) ASSERT_EQ(codec.offer(Vec3(1, 0, 0)), Send::kNothing);
    ASSERT_EQ(codec.offer(Vec3(1, 0, 0)), Send::kKeepAlive);
  }
  EXPECT_EQ(codec.keepalives(), 5u);
  EXPECT_EQ(codec.held_ticks(), 50u);  // the held sample is 50 ticks old, keep-alives or not
  // A sample restarts the silence: the next keep-alive is an interval after it.
  ASSERT_EQ(codec.offer(Vec3(2, 0, 0)), Send::kSample);
  EXPECT_EQ(codec.held_ticks(), 0u);
  for (int i = 0; i < 9; ++i) ASSERT_EQ(codec.offer(Vec3(2, 0, 0)), Send::kNothing);
  EXPECT_EQ(codec.offer(Vec3(2, 0, 0)), Send::kKeepAlive);
  EXPECT_EQ(codec.frames(), 2u + 6u);
}

TEST(PerceptualDeadband, OffEveryTickIsASample) {
  PerceptualDeadband codec(DeadbandConfig{}, 10);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(codec.offer(Vec3(1, 0, 0)), Send::kSample);
  EXPECT_EQ(codec.keepalives(), 0u);
}

TEST(PerceptualDeadband, TheKeepAliveIntervalIsWholeTicksOfTheLoop) {
  DeadbandConfig c = ten_percent();
  c.keepalive_ms = 10;
  EXPECT_EQ(c.keepalive_ticks(1000), 10u);
  EXPECT_EQ(c.keepalive_ticks(500), 5u);
  EXPECT_EQ(c.keepalive_ticks(50), 1u);  // never less than a tick
}

TEST(DeadbandHold, TheReceiverHoldsTheSampledForceAndTakesTheRestFromTheKeepAlive) {
  protocol::EnvFeedback sample;
  sample.env_force_n = {0.5, 0, 2};
  sample.in_contact = true;
  sample.slave_tick = 7;
  protocol::EnvFeedback now = sample;
  now.env_force_n = {0.51, 0, 2.01};  // inside the deadband: not sent
  now.slave_position_m = {0.1, 0.2, -0.003};
  now.slave_velocity_mps = {0.01, 0, 0};
  now.energy_in_j = 1.5;
  now.energy_out_j = 0.25;
  now.slave_tick = 17;
  now.echo_sequence = 40;
  now.echo_timestamp_ns = 123456;
  protocol::EnvFeedback held = sample;
  hold_with(held, keep_alive_of(now, 10));
  EXPECT_EQ(held.env_force_n, sample.env_force_n);  // the zero-order hold
  EXPECT_TRUE(held.in_contact);
  EXPECT_EQ(held.slave_position_m, now.slave_position_m);
  EXPECT_EQ(held.slave_velocity_mps, now.slave_velocity_mps);
  EXPECT_EQ(held.energy_in_j, 1.5);
  EXPECT_EQ(held.energy_out_j, 0.25);
  EXPECT_EQ(held.slave_tick, 17u);
  EXPECT_EQ(held.echo_sequence, 40u);
  EXPECT_EQ(held.echo_timestamp_ns, 123456u);
  EXPECT_EQ(keep_alive_of(now, 10).held_ticks, 10u);
}

TEST(DeadbandSender, AFlagThatChangesSendsTheFeedbackThoughItsForceHolds) {
  DeadbandSender<protocol::EnvFeedback> sender(ten_percent(), 1000);
  protocol::EnvFeedback fb;
  fb.env_force_n = {1, 0, 0};
  ASSERT_EQ(sender.offer(fb), Send::kSample);
  ASSERT_EQ(sender.offer(fb), Send::kNothing);
  fb.demand_zeroed = true;  // the slave's watchdog: the master must learn at once
  EXPECT_EQ(sender.offer(fb), Send::kSample);
  EXPECT_EQ(sender.offer(fb), Send::kNothing);
  DeadbandSender<protocol::ForceDemand> demands(ten_percent(), 1000);
  protocol::ForceDemand d;
  d.engaged = false;
  ASSERT_EQ(demands.offer(d), Send::kSample);
  d.engaged = true;
  EXPECT_EQ(demands.offer(d), Send::kSample);
}

}  // namespace
}  // namespace forcelink
