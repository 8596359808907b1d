// The simulated Falcon on its own, driven as a host drives the device (tests/falcon/usb_test.cpp runs the
// driver against it): its codec, linkage and FTDI timing against figures derived from the public sources,
// and the behaviours docs/DEVICES.md ("The simulated Falcon") lists.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <thread>

#include "tests/falcon/spring_hand.hpp"
#include "tests/falcon_sim/usb_testbed.hpp"

using namespace forcelink;
using namespace forcelink::falcon_sim;
using namespace std::chrono_literals;

namespace {
constexpr std::uint16_t kSyncDivisor = 0x4138, kUploadDivisor = 0x15, kFirmwareDivisor = 0x2;
constexpr std::uint16_t kDtrLow = 0x0100, kDtrHigh = 0x0101;

/// A host on the Falcon's USB side: vendor requests, bulk OUT, and bulk IN as the chip answers it.
struct Host {
  SimulatedFalcon& falcon;

  void write(const std::vector<std::uint8_t>& bytes) { falcon.from_host(bytes); }
  /// The data bytes (status bytes stripped) that come within `patience`, until `want` have come.
  std::vector<std::uint8_t> read(std::size_t want, std::chrono::milliseconds patience = 200ms) {
    std::vector<std::uint8_t> data;
    const auto until = Clock::now() + patience;
    while (data.size() < want && Clock::now() < until) {
      if (const auto p = falcon.in_packet(64)) data.insert(data.end(), p->begin() + 2, p->end());
      else std::this_thread::sleep_for(200us);
    }
    return data;
  }
  void reset_into_loader() {
    falcon.control(9, 16);
    falcon.control(3, kSyncDivisor);
    falcon.control(1, kDtrLow);
    falcon.control(1, kDtrHigh);
  }
  std::vector<std::uint8_t> sync() {
    write({0x0a, 0x43, 0x0d});
    return read(5, 100ms);
  }
  /// The upload after a sync: 'A' at the upload rate, then 62-byte blocks; returns the echo.
  std::vector<std::uint8_t> upload(const std::vector<std::uint8_t>& image) {
    falcon.control(1, kDtrLow);
    falcon.control(3, kUploadDivisor);
    write({'A'});
    if (read(1) != std::vector<std::uint8_t>{'A'}) return {};
    std::vector<std::uint8_t> echo;
    for (std::size_t at = 0; at < image.size(); at += 62) {
      const std::vector<std::uint8_t> block(image.begin() + at, image.begin() + std::min(at + 62, image.size()));
      write(block);
      const auto back = read(block.size());
      echo.insert(echo.end(), back.begin(), back.end());
      if (back.size() < block.size()) break;
    }
    return echo;
  }
  /// n command packets (homing bit as given, no torque), in one write; the last status packet's bytes.
  std::vector<std::uint8_t> command(bool homing, int n = 1) {
    std::vector<std::uint8_t> out;
    for (int k = 0; k < n; ++k) {
      out.insert(out.end(), {'<', 'A', 'A', 'A', 'A', 'A', 'A', 'A', 'A', 'A', 'A', 'A', 'A'});
      out.insert(out.end(), {static_cast<std::uint8_t>('A' + (homing ? 1 : 0)), 'A', '>'});
    }
    write(out);
    const auto in = read(16 * static_cast<std::size_t>(n), 2000ms);
    return in.size() < 16 ? in : std::vector<std::uint8_t>(in.end() - 16, in.end());
  }
  void normal_mode() {
    falcon.control(9, 1);
    falcon.control(3, kFirmwareDivisor);
  }
};

SimulatedFalconConfig twin(bool firmware_running = true) {
  SimulatedFalconConfig c;
  c.firmware = synthetic_firmware(620);  // ten blocks
  c.firmware_running = firmware_running;
  return c;
}

std::uint8_t homed_bits(const std::vector<std::uint8_t>& status) {
  return static_cast<std::uint8_t>(((status.at(13) - 0x41) >> 4) & 0x7);
}
}  // namespace

TEST(TwinPacket, EncodesLibnifalconsWorkedExample) {
  // FalconFirmwareNovintSDK.h: nibbles 9, 5, A, F least significant first → 0xFA59 = −1447 as an int16.
  FalconReport r;
  r.encoder = {-1447, 0, 0};
  const Packet p = encode_report(r);
  EXPECT_EQ(p[0], '<');
  EXPECT_EQ(std::string(p.begin() + 1, p.begin() + 5), "JFKP");
  EXPECT_EQ(p[15], '>');
}

TEST(TwinPacket, ReadsACommandAfterGarbageWithTheHomingBitAndLeds) {
  CommandReader reader;
  std::optional<HostCommand> got;
  // Garbage, a truncated frame, then −1 on motor 0 ('P' × 4), LEDs red (0x8) | homing (0x1) = 'J'.
  for (const char b : std::string("xx<AB<PPPPAAAAAAAAJA>")) got = reader.push(static_cast<std::uint8_t>(b));
  ASSERT_TRUE(got);
  EXPECT_EQ(got->motor[0], -1);
  EXPECT_EQ(got->leds, 0x8);
  EXPECT_TRUE(got->homing);
}

TEST(TwinLinkage, EveryArmIsAt16DegreesAtTheCentre) {
  // libnifalcon's IK (tan-half-angle root, FalconKinematicStamper.cpp) evaluated by hand at (0, 0, 0.11 m):
  // θ1 = 16.188° for each leg, the legs being symmetric about the axis.
  const auto theta = DeltaLinkage{}.arm_angles(Vec3(0, 0, 0.11));
  ASSERT_TRUE(theta);
  for (const double t : *theta) EXPECT_NEAR(t * 180 / std::numbers::pi, 16.188, 1e-3);
  EXPECT_FALSE(DeltaLinkage{}.arm_angles(Vec3(0, 0, 0.30)));  // beyond the arms' reach
}

TEST(TwinLinkage, TheForceOnTheHandleDoesTheMotorsVirtualWork) {
  const DeltaLinkage linkage;
  const Vec3 p(0.01, -0.02, 0.12), dp(2e-6, -1e-6, 3e-6);
  const JointTorques tau{0.2, -0.1, 0.05};
  const auto f = linkage.handle_force(p, tau);
  const auto a = linkage.arm_angles(p), b = linkage.arm_angles(p + dp);
  ASSERT_TRUE(f && a && b);
  double motor_work = 0;
  for (int i = 0; i < 3; ++i) motor_work += tau[i] * ((*b)[i] - (*a)[i]);
  EXPECT_NEAR(f->dot(dp), motor_work, 1e-3 * std::abs(motor_work));  // to first order in |δp|
}

TEST(TwinFtdi, AShortReplyWaitsForTheLatencyTimerAndAFullPacketDoesNot) {
  FtdiChip chip;
  const auto t0 = Clock::now();
  ASSERT_EQ(chip.in_packet(64, t0)->size(), 2u);  // the timer ran out long ago: status bytes alone
  chip.control(3, 0);                             // 3 Mbaud: 3.3 µs a byte
  chip.device_sends({1, 2, 3, 4}, t0);
  EXPECT_FALSE(chip.in_packet(64, t0 + 15ms));  // held: 16 ms at power-up
  EXPECT_EQ(chip.in_packet(64, t0 + 16ms)->size(), 6u);
  chip.control(9, 1);
  chip.device_sends({5}, t0 + 16ms);
  EXPECT_FALSE(chip.in_packet(64, t0 + 16ms + 900us));
  EXPECT_EQ(chip.in_packet(64, t0 + 17ms)->size(), 3u);
  chip.device_sends(std::vector<std::uint8_t>(62, 7), t0 + 17ms);
  EXPECT_EQ(chip.in_packet(64, t0 + 17ms + 300us)->size(), 64u);  // 62 bytes (206 µs at 3 Mbaud) go at once
}

TEST(TwinBootLoader, AnswersItsSyncInEitherForm) {
  for (const auto form : {SyncReply::kPlain, SyncReply::kLeadingZero}) {
    SimulatedFalconConfig c = twin(false);
    c.sync_reply = form;
    SimulatedFalcon f(c, std::make_shared<forcelink::testing::SpringHand>());
    Host host{f};
    host.reset_into_loader();
    const std::vector<std::uint8_t> plain{0x0a, 0x44, 0x2c, 0x0d}, zero{0x00, 0x0a, 0x44, 0x2c, 0x0d};
    EXPECT_EQ(host.sync(), form == SyncReply::kPlain ? plain : zero);
  }
}

TEST(TwinBootLoader, LoadsAnImageItIsGivenAndNotAtTheWrongRate) {
  SimulatedFalcon f(twin(false), std::make_shared<forcelink::testing::SpringHand>());
  Host host{f};
  host.falcon.control(3, 0x4000 | 312 / 2);  // 19 200 baud: the loader hears garbage
  host.falcon.control(1, kDtrLow);
  host.falcon.control(1, kDtrHigh);
  EXPECT_TRUE(host.sync().empty());
  host.reset_into_loader();
  ASSERT_EQ(host.sync().size(), 4u);
  EXPECT_EQ(host.upload(synthetic_firmware(620)), synthetic_firmware(620));
  host.normal_mode();
  EXPECT_TRUE(f.firmware_running());
  EXPECT_EQ(host.command(true).size(), 16u);
}

TEST(TwinBootLoader, AFlakyUnitFailsItsFirstUploadAndLoadsOnceReopened) {
  SimulatedFalconConfig c = twin(false);
  c.flaky_upload_fraction = 1.0;  // every unit
  SimulatedFalcon f(c, std::make_shared<forcelink::testing::SpringHand>());
  Host host{f};
  host.reset_into_loader();
  ASSERT_EQ(host.sync().size(), 4u);
  EXPECT_EQ(host.upload(c.firmware).size(), 310u);  // the echo stops half way (five blocks of 62)
  host.reset_into_loader();
  EXPECT_TRUE(host.sync().empty());  // a reset alone does not bring it back
  f.host_released();                 // closed and reopened
  host.reset_into_loader();
  ASSERT_EQ(host.sync().size(), 4u);
  EXPECT_EQ(host.upload(c.firmware), c.firmware);
  EXPECT_EQ(f.uploads(), 1u);
  EXPECT_EQ(f.upload_attempts(), 2u);
}

TEST(TwinHoming, HomesInHomingModeReportsItOnlyThereAndForgetsItWhenTheBitIsCleared) {
  SimulatedFalcon f(twin(), std::make_shared<forcelink::testing::SpringHand>());
  Host host{f};
  host.normal_mode();
  // 3000 cycles of 1 ms with the bit set: the hand's gesture passes every index mark.
  EXPECT_EQ(homed_bits(host.command(true, 3000)), 0x7);
  EXPECT_EQ(homed_bits(host.command(false)), 0);  // not reported outside homing mode — and forgotten:
  EXPECT_EQ(homed_bits(host.command(true)), 0);
  EXPECT_EQ(homed_bits(host.command(true, 3000)), 0x7);  // homed again by a second gesture
}

TEST(TwinHoming, AForgivingUnitStaysHomedAndReportsItAlways) {
  SimulatedFalconConfig c = twin();
  c.homing_drops_when_bit_cleared = false;
  c.homed_reported_only_in_homing_mode = false;
  SimulatedFalcon f(c, std::make_shared<forcelink::testing::SpringHand>());
  Host host{f};
  host.normal_mode();
  EXPECT_EQ(homed_bits(host.command(true, 3000)), 0x7);
  EXPECT_EQ(homed_bits(host.command(false)), 0x7);
  EXPECT_EQ(homed_bits(host.command(true)), 0x7);
}

TEST(TwinStatus, Byte14CountsOrVariesAsConfigured) {
  for (const auto mode : {Byte14::kConstantA, Byte14::kCounting, Byte14::kRandom}) {
    SimulatedFalconConfig c = twin();
    c.byte14 = mode;
    SimulatedFalcon f(c, std::make_shared<forcelink::testing::SpringHand>());
    Host host{f};
    host.normal_mode();
    std::set<std::uint8_t> seen;
    std::uint8_t expected = 'A';
    for (int k = 0; k < 20; ++k) {
      const auto s = host.command(false);
      ASSERT_EQ(s.size(), 16u);
      seen.insert(s[14]);
      if (mode == Byte14::kCounting) {
        EXPECT_EQ(s[14], expected);
      }
      EXPECT_GE(s[14], 'A');
      EXPECT_LE(s[14], 'P');
      expected = static_cast<std::uint8_t>(expected == 'P' ? 'A' : expected + 1);
    }
    EXPECT_EQ(seen.size() == 1, mode == Byte14::kConstantA);
  }
}

TEST(TwinMotors, AskedTorqueIsLibnifalconsScaleAndTheMotorsLimitHoldsIt) {
  const MotorsEncoders m;
  HostCommand c;
  c.motor = {-1000, 20000, 0};  // −10 000 a N·m: 0.1 N·m; 2 N·m asked, limited to 0.8 N·m
  const JointTorques tau = m.torques(c);
  EXPECT_DOUBLE_EQ(tau[0], 0.1);
  EXPECT_DOUBLE_EQ(tau[1], -0.8);
  EXPECT_DOUBLE_EQ(m.asked_torque(20000), -2.0);
}
