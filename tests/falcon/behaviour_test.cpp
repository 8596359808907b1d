// The driver (master/devices/falcon) against the independent simulated Falcon (tests/falcon_sim) behaving as the
// hardware is documented to (issue 33, "What it must show"): homing that drops when the bit is cleared, each
// form of the boot loader's sync reply, an upload that fails once, byte 14 varying, and a short real-time
// trial with the 1 ms latency timer. What is asserted is counted, never timed: the 60 s figure is
// scripts/falcon-trial's (docs/DEVICES.md, "Rate").
#include <cstdio>

#include "falcon/usb_fixture.hpp"
#include "master/devices/falcon/falcon_firmware.hpp"
#include "support/error_of.hpp"

using forcelink::falcon_sim::Byte14;
using forcelink::falcon_sim::UploadFailure;
using TwinSync = forcelink::falcon_sim::SyncReply;  // the twin's: the driver has a SyncReply of its own

namespace {

/// What a stretch of homed real-time operation counted, on both sides of the wire.
struct HomingHold {
  double device_s = 0;           ///< [s] of the twin's mechanism time while held
  std::uint64_t packets = 0;     ///< commands the twin read, from plug-in on
  std::uint64_t without_bit = 0;  ///< of them with the homing bit clear
  std::uint64_t drops = 0;        ///< the twin's homed legs lost
  std::uint64_t losses = 0;       ///< the driver's homing losses
  std::uint64_t ticks = 0, not_ready_ticks = 0;
};

/// Empty when homing held: every packet had the bit, the twin never dropped it, the driver never saw it
/// lost and was ready on every tick. Otherwise what went wrong.
std::string homing_failures(const HomingHold& h) {
  std::string s;
  const auto add = [&](std::uint64_t n, const char* what) {
    if (n > 0) s += (s.empty() ? "" : "; ") + std::to_string(n) + " " + what;
  };
  add(h.without_bit, "packets without the homing bit");
  add(h.drops, "drops of homing by the Falcon");
  add(h.losses, "homing losses seen by the driver");
  add(h.not_ready_ticks, "ticks not ready");
  return s;
}

class FalconTwin : public FalconPipeline {
 protected:
  /// A wall-clock twin that drops homing when the bit is cleared (its default), homed through the
  /// pipelined driver, then held for `device_s` of the twin's mechanism time with the hand still. With
  /// `driver_clears_bit` the twin clears the bit of every command once homed, as the driver before issue 33
  /// did (`homing = !all_homed()`): the same run must then fail.
  HomingHold hold_homed(double device_s, bool driver_clears_bit) {
    SimulatedFalconConfig c = twin();
    c.wall_clock = true;
    EXPECT_TRUE(c.homing_drops_when_bit_cleared && c.homed_reported_only_in_homing_mode);
    const auto i = plug(c);
    auto d = homed_pipeline(100);  // the status-age bound plays no part in homing
    if (!d->read().ready) return {};
    const double t0 = sim(i, [&](SimulatedFalcon& f) {
      f.clear_homing_bit_once_homed(driver_clears_bit);
      return f.mechanism_time_s();
    });
    HomingHold h;
    // A tick is at least 1 ms of wall time; the cap ends a run whose twin stopped advancing.
    const auto cap = static_cast<std::uint64_t>(device_s * 3000);
    while (h.device_s < device_s && h.ticks < cap) {
      tick(*d, Vec3::Zero());
      ++h.ticks;
      h.not_ready_ticks += d->read().ready ? 0 : 1;
      h.device_s = sim(i, [](SimulatedFalcon& f) { return f.mechanism_time_s(); }) - t0;
    }
    d->stop_pipeline();
    h.losses = d->counters().homing_losses;
    sim(i, [&](SimulatedFalcon& f) {
      h.packets = f.commands();
      h.without_bit = f.packets_without_homing();
      h.drops = f.homing_drops();
    });
    return h;
  }
};

}  // namespace

TEST_F(FalconTwin, HomingIsHeldForTenSecondsOfDeviceTimeWithTheBitInEveryPacket) {
  const HomingHold h = hold_homed(10.0, /*driver_clears_bit=*/false);
  EXPECT_GE(h.device_s, 10.0) << "the twin advanced only " << h.device_s << " s in " << h.ticks << " ticks";
  EXPECT_GT(h.packets, 1000u);  // the exchange thread kept exchanging all along
  EXPECT_EQ(homing_failures(h), "") << "over " << h.packets << " packets";
}

TEST_F(FalconTwin, TheHomingTestFailsAgainstADriverThatClearsTheBitOnceHomed) {
  // The proof that the test above can fail: the same run, the bit cleared on the wire once the twin is
  // homed. The twin drops homing at the first such packet and reports no homed legs outside homing mode.
  const HomingHold h = hold_homed(1.0, /*driver_clears_bit=*/true);
  const std::string failures = homing_failures(h);
  EXPECT_NE(failures, "");
  EXPECT_GT(h.without_bit, 0u) << failures;
  EXPECT_GT(h.drops, 0u) << failures;
  EXPECT_GT(h.losses, 0u) << failures;
  EXPECT_GT(h.not_ready_ticks, 0u) << failures;
}

class FalconTwinSync : public FalconUsb, public ::testing::WithParamInterface<TwinSync> {};

TEST_P(FalconTwinSync, LoadsTheFirmwareWhicheverFormTheSyncReplyTakes) {
  SimulatedFalconConfig c = twin(/*firmware_running=*/false);
  c.sync_reply = GetParam();
  const auto i = plug(c);
  FalconDevice d(settings(), limits);
  sim(i, [](SimulatedFalcon& f) {
    EXPECT_TRUE(f.firmware_running());
    EXPECT_EQ(f.upload_attempts(), 1u);  // the first sync answered in this form was taken
    EXPECT_EQ(f.uploads(), 1u);
    EXPECT_EQ(f.resets(), 1u);
  });
  EXPECT_GT(d.counters().exchanges, 0u);  // and the firmware it loaded answered the first exchange
}

INSTANTIATE_TEST_SUITE_P(Forms, FalconTwinSync, ::testing::Values(TwinSync::kPlain, TwinSync::kLeadingZero),
                         [](const auto& p) { return p.param == TwinSync::kPlain ? "Plain" : "LeadingZero"; });

class FalconTwinFlaky : public FalconUsb,
                        public ::testing::WithParamInterface<std::tuple<UploadFailure, TwinSync>> {};

TEST_P(FalconTwinFlaky, AnUploadThatFailsOnceSucceedsOnTheRetryAfterAReopen) {
  SimulatedFalconConfig c = twin(/*firmware_running=*/false);
  c.flaky_upload_fraction = 1.0;  // this unit's first upload fails (half way through the image)
  c.upload_failure = std::get<0>(GetParam());
  c.sync_reply = std::get<1>(GetParam());
  const auto i = plug(c);
  FalconDevice d(settings(), limits);
  sim(i, [](SimulatedFalcon& f) {
    EXPECT_TRUE(f.firmware_running());
    EXPECT_EQ(f.upload_attempts(), 2u);
    EXPECT_EQ(f.uploads(), 1u);
    EXPECT_GE(f.releases(), 1u);  // the driver closed the hung unit before its second try
    EXPECT_EQ(f.resets(), 2u);
  });
  EXPECT_GT(d.counters().exchanges, 0u);
}

TEST_F(FalconUsb, AFlakyUnitGivenOneAttemptFailsWithAnEchoMismatchAtItsBlock) {
  // The same unit, the driver allowed one upload: the failure the retry above recovered from, by kind.
  SimulatedFalconConfig c = twin(/*firmware_running=*/false);
  c.flaky_upload_fraction = 1.0;
  c.upload_failure = UploadFailure::kWrongEcho;
  plug(c);
  FalconSettings s = settings();
  s.firmware_attempts = 1;
  const std::string e = forcelink::testing::error_of([&] { FalconDevice(s, limits); });
  // The twin fails at byte 4096 of the 8192-byte image: block 4096 / 62 = 66.
  EXPECT_NE(e.find("the echo of block 66 (bytes 4092–4153 of 8192) differs"), std::string::npos) << e;
  EXPECT_NE(e.find("[firmware load failed 1 time(s): 1 echo mismatch]"), std::string::npos) << e;
}

INSTANTIATE_TEST_SUITE_P(
    Failures, FalconTwinFlaky,
    ::testing::Combine(::testing::Values(UploadFailure::kSilence, UploadFailure::kWrongEcho),
                       ::testing::Values(TwinSync::kPlain, TwinSync::kLeadingZero)),
    [](const auto& p) {
      return std::string(std::get<0>(p.param) == UploadFailure::kSilence ? "Silence" : "WrongEcho") +
             (std::get<1>(p.param) == TwinSync::kPlain ? "Plain" : "LeadingZero");
    });

class FalconTwinByte14 : public FalconUsb, public ::testing::WithParamInterface<Byte14> {};

TEST_P(FalconTwinByte14, StatusesAreUsedWhateverByte14CarriesAndEachOtherValueIsCounted) {
  SimulatedFalconConfig c = twin();
  c.byte14 = GetParam();
  c.cycle_s = 0.005;  // 5 ms of mechanism a packet: the homing gesture in about 460 exchanges
  const auto i = plug(c);
  FalconDevice d(settings(), limits);
  home(d, c.cycle_s);  // the statuses are used: homing and readiness come from them
  const Vec3 force(1.0, -1.5, 2.0);
  for (int k = 0; k < 1000; ++k) d.render(force, c.cycle_s);
  EXPECT_LT((d.read().position - force / hands[0]->stiffness_npm).norm(), 2e-4)
      << d.read().position.transpose();  // the statics of FalconUsb.ARenderedForce…, from these statuses
  const FalconCounters n = d.counters();
  EXPECT_EQ(n.irregular_nibbles + n.irregular_info + n.corrupt_packets, 0u);
  EXPECT_EQ(n.irregular_packets, n.byte14_not_a);  // byte 14 was the only irregularity
  EXPECT_NE(d.report().find(std::to_string(n.byte14_not_a) + " byte 14 not 'A'"), std::string::npos)
      << d.report();
  EXPECT_GE(n.last_byte14, 'A');
  EXPECT_LE(n.last_byte14, 'P');
  const std::uint64_t statuses = sim(i, [](SimulatedFalcon& f) { return f.commands(); });
  ASSERT_GT(n.exchanges, 1000u);
  if (GetParam() == Byte14::kConstantA) {
    EXPECT_EQ(n.byte14_not_a, 0u);
  } else {
    // Counting: 15 of every 16 are not 'A'; random: 15/16 expected, well above half for so many. The twin
    // also answered the driver's firmware probe (statuses the device never counted), hence the bounds.
    EXPECT_GT(n.byte14_not_a, n.exchanges / 2);
    EXPECT_LE(n.byte14_not_a, statuses);
  }
  if (GetParam() == Byte14::kCounting) {
    // Of the statuses read, not of the exchanges: an exchange that read a late answer as well as its own
    // counts both (beside two busy loops: 1356 of 1407 exchanges, 0.964).
    EXPECT_GE(n.statuses, n.exchanges);
    const double share = static_cast<double>(n.byte14_not_a) / static_cast<double>(n.statuses);
    EXPECT_NEAR(share, 15.0 / 16.0, 0.01) << n.byte14_not_a << " of " << n.statuses << " statuses";
  }
}

INSTANTIATE_TEST_SUITE_P(Variants, FalconTwinByte14,
                         ::testing::Values(Byte14::kConstantA, Byte14::kCounting, Byte14::kRandom),
                         [](const auto& p) {
                           return p.param == Byte14::kConstantA  ? "ConstantA"
                                  : p.param == Byte14::kCounting ? "Counting"
                                                                 : "Random";
                         });

TEST_F(FalconTwin, AShortTrialAt1kHzKnowsEachTicksStatusAgeAndRendersNoForceFromAStaleOne) {
  // The suite's version of the 60 s trial: 2 s of 1 kHz ticks against a wall-clock twin with the 1 ms
  // latency timer the driver sets, the default 3 ms bound. A loaded 2-core host guarantees no share of
  // fresh ticks (scripts/falcon-trial measures it), so what is asserted is what the driver must do on every
  // tick however late the status: know its age, and render zero torque when it is older than the bound.
  SimulatedFalconConfig c = twin();
  c.wall_clock = true;
  const auto i = plug(c);
  auto d = homed_pipeline();
  EXPECT_EQ(sim(i, [](SimulatedFalcon& f) { return f.latency_ms(); }), 1);
  const std::uint64_t stale_before = d->counters().stale_ticks, ages_before = d->status_age().count();
  const double bound_s = FalconSettings{}.max_status_age_ms * 1e-3;
  std::uint64_t ticks = 0, stale = 0, stale_with_torque = 0, fresh_with_torque = 0, within_2ms = 0;
  for (; ticks < 2000; ++ticks) {
    d->sense();
    const double age_s = d->read().age_s;
    const bool ready = d->read().ready;
    d->render(Vec3(0, 0, 1), kDt);
    const bool torque = d->last_command().motor != std::array<std::int16_t, 3>{0, 0, 0};
    within_2ms += age_s <= 0.002 ? 1 : 0;
    if (age_s > bound_s) {
      stale += ready ? 1 : 0;
      stale_with_torque += torque ? 1 : 0;
    } else {
      fresh_with_torque += torque ? 1 : 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  d->stop_pipeline();
  EXPECT_EQ(stale_with_torque, 0u);
  EXPECT_GT(fresh_with_torque, 0u);  // the bound is not so tight that nothing is ever rendered
  EXPECT_EQ(d->counters().stale_ticks - stale_before, stale);
  EXPECT_EQ(d->status_age().count() - ages_before, ticks);
  EXPECT_GT(d->counters().exchange_rate_hz, 0.0);
  std::printf("[ figures  ] %llu ticks: %llu (%.1f %%) from a status <= 2 ms old, %llu stale (> 3 ms); %s\n",
              static_cast<unsigned long long>(ticks), static_cast<unsigned long long>(within_2ms),
              100.0 * static_cast<double>(within_2ms) / static_cast<double>(ticks),
              static_cast<unsigned long long>(stale), d->report().c_str());
}
