// The Falcon in real time: exchanges on the device's own thread, the loop trading latest values with it
// (master/devices/falcon/falcon_pipeline.cpp), against the simulated Falcon below libusb (the fixture, FalconPipeline,
// in usb_fixture.hpp); what is asserted is counted, not timed.
#include "falcon/usb_fixture.hpp"

TEST_F(FalconPipeline, HomesAndRendersWithTheExchangesOnTheDevicesThread) {
  const auto i = plug();
  // The simulated bus on a loaded 2-core host stalls past the default 3 ms (a stale tick renders zero, which
  // would pull the balance short of F/k); the bound is tested on its own below.
  auto device = homed_pipeline(100);
  FalconDevice& d = *device;
  ASSERT_TRUE(d.pipelined());
  const Vec3 force(1.0, -1.5, 2.0);
  // Statics, as in FalconUsb.ARenderedForceMovesTheHeldHandleByForceOverStiffness: x = F/k, reached and held
  // for 200 ticks in a row. The hand lives in wall time, so a host stall (stale ticks render zero) lets it sag
  // and come back: the balance is waited for, within 20000 ticks.
  const Vec3 expected = force / hands[0]->stiffness_npm;
  std::uint64_t ticks = 0;
  EXPECT_EQ(hold_balance(d, expected, 3e-4, [&] { tick(d, force), ++ticks; }), 200)
      << d.read().position.transpose() << " after " << ticks << " ticks, not " << expected.transpose();
  const FalconCounters c = d.counters();
  EXPECT_GT(c.exchanges, 100u);
  EXPECT_GT(c.exchange_rate_hz, 0.0);
  EXPECT_GE(d.status_age().count(), ticks);  // every tick knows its status' age
  EXPECT_GE(d.read().age_s, 0.0);
  EXPECT_EQ(c.homing_losses, 0u);
  EXPECT_TRUE(sim(i, [](SimulatedFalcon& f) { return f.last_command().homing; }));
  d.stop_pipeline();  // the round trips' histogram is the thread's until then
  EXPECT_NE(d.report().find("status age p50"), std::string::npos) << d.report();
}

TEST_F(FalconPipeline, AStatusOlderThanTheBoundRendersNoTorque) {
  const auto i = plug();
  auto d = homed_pipeline(0.1);  // far below any USB round trip: no status is ever fresh enough
  for (int k = 0; k < 200; ++k) tick(*d, Vec3(0, 0, 3));
  EXPECT_EQ(sim(i, [](SimulatedFalcon& f) { return f.last_command().motor; }),
            (std::array<std::int16_t, 3>{0, 0, 0}));
  EXPECT_GE(d->counters().stale_ticks, 150u);  // nearly every tick: a tick may sample a status just in
}

TEST_F(FalconPipeline, AFreshStatusRendersTorque) {
  const auto i = plug();
  auto d = homed_pipeline(100);  // a loaded host's simulated bus, not the default 3 ms
  std::int16_t rendered = 0;
  for (int k = 0; k < 500 && rendered == 0; ++k) {
    tick(*d, Vec3(0, 0, 3));
    rendered = sim(i, [](SimulatedFalcon& f) { return f.last_command().motor[0]; });
  }
  EXPECT_NE(rendered, 0);
}

TEST_F(FalconPipeline, AnUnplugSeenByTheDevicesThreadFaultsTheNextSample) {
  const auto i = plug();
  auto d = homed_pipeline();
  bed.unplug(i);
  int ticks = 0;
  while (!d->fault() && ticks < 2000) {
    tick(*d, Vec3(0, 0, 3));
    ++ticks;
  }
  ASSERT_TRUE(d->fault());
  EXPECT_NE(std::string(d->fault().text).find("device lost"), std::string::npos) << d->fault().text;
  EXPECT_FALSE(d->read().ready);
}

TEST_F(FalconPipeline, ZeroTorqueOnExitAfterTheThreadStops) {
  const auto i = plug();
  {
    auto d = homed_pipeline(100);
    for (int k = 0; k < 100; ++k) tick(*d, Vec3(0, 0, 3));
    const auto on_wire = sim(i, [](SimulatedFalcon& f) { return f.last_command().motor; });
    EXPECT_NE(on_wire, (std::array<std::int16_t, 3>{0, 0, 0})) << "no torque reached the wire to be zeroed";
  }
  const falcon_sim::HostCommand last = sim(i, [](SimulatedFalcon& f) { return f.last_command(); });
  EXPECT_EQ(last.motor, (std::array<std::int16_t, 3>{0, 0, 0}));
  EXPECT_EQ(last.leds, 0);
}
