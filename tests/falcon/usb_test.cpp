// The Falcon's driver — the code that runs on a real Falcon — against simulated Falcons below libusb
// (tests/falcon_sim). This program re-runs itself under umockdev's preload library.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "falcon/usb_fixture.hpp"
#include "master/devices/falcon/falcon_firmware.hpp"
#include "support/error_of.hpp"
#include "tests/support/umockdev.hpp"

using forcelink::testing::error_of;

TEST_F(FalconUsb, ListsEachFalconWithItsNodeAndSerial) {
  plug(true, "FSIM-A");
  plug(true, "FSIM-B");
  const auto found = list_falcons();
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].serial, "FSIM-A");
  EXPECT_EQ(found[1].serial, "FSIM-B");
  EXPECT_EQ(found[0].node, "/dev/bus/usb/001/002");
  EXPECT_EQ(found[0].path, "1-1");
  EXPECT_TRUE(found[0].problem.empty()) << found[0].problem;
}

TEST_F(FalconUsb, SaysWhyAFalconCannotBeOpened) {
  EXPECT_NE(error_of([] { FtdiLink(0, ""); }).find("no Novint Falcon (USB 0403:cb48) found"),
            std::string::npos);
  const auto i = plug();
  bed.set_claimed_elsewhere(i, true);
  EXPECT_NE(list_falcons().at(0).problem.find("claimed by another process"), std::string::npos);
  EXPECT_NE(error_of([] { FtdiLink(0, ""); }).find("claimed by another process"), std::string::npos);
  bed.set_claimed_elsewhere(i, false);
  EXPECT_NE(error_of([] { FtdiLink(3, ""); }).find("device_index 3: only 1 Falcon(s) found"),
            std::string::npos);
  EXPECT_NE(error_of([] { FtdiLink(0, "NOPE"); }).find("no Falcon with serial number 'NOPE'"),
            std::string::npos);
}

TEST_F(FalconUsb, ChoosesByIndexOrBySerial) {
  plug(true, "FSIM-A");
  plug(true, "FSIM-B");
  EXPECT_NE(FtdiLink(1, "").description().find("serial FSIM-B"), std::string::npos);
  EXPECT_NE(FtdiLink(0, "FSIM-B").description().find("serial FSIM-B"), std::string::npos);
}

TEST_F(FalconUsb, LoadsTheFirmwareOnceAndNotWhenItRuns) {
  const auto i = plug(false);
  {
    FalconDevice d(settings(), limits);
    EXPECT_TRUE(sim(i, [](SimulatedFalcon& f) { return f.firmware_running(); }));
  }
  FalconDevice again(settings(), limits);  // its firmware answers: no second upload
  EXPECT_EQ(sim(i, [](SimulatedFalcon& f) { return f.uploads(); }), 1u);
}

TEST_F(FalconUsb, RefusesBadFirmwareFilesBeforeTouchingTheDevice) {
  const auto i = plug(false);
  auto image = falcon_sim::synthetic_firmware();
  auto wrong = image;
  wrong[0] = 0x7f;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {forcelink::testing::temp_file("falcon_missing.bin"), "cannot be read"},
      {write_file("empty.bin", {}), "is empty"},
      {write_file("short.bin", std::vector<std::uint8_t>(image.begin(), image.begin() + 1000)), "truncated"},
      {write_file("wrong.bin", wrong), "not a Falcon firmware image (it begins 7f 08"},
      {"", "firmware_file: not set"}};
  for (const auto& [path, says] : cases) {
    FalconSettings s = settings();
    s.firmware_file = path;
    EXPECT_NE(error_of([&] { FalconDevice(s, limits); }).find(says), std::string::npos) << path;
  }
  EXPECT_EQ(sim(i, [](SimulatedFalcon& f) { return f.uploads(); }), 0u);
}

TEST_F(FalconUsb, AnImageTheFalconDoesNotRunIsReportedAfterTheUpload) {
  plug(false);
  auto other = falcon_sim::synthetic_firmware(6000);  // well-formed, but not this Falcon's firmware
  FalconSettings s = settings();
  s.firmware_file = write_file("other.bin", other);
  s.firmware_attempts = 2;  // each attempt closes and reopens the device, then uploads again
  const std::string e = error_of([&] { FalconDevice(s, limits); });
  EXPECT_NE(e.find("the firmware did not answer after the upload"), std::string::npos) << e;
  EXPECT_NE(e.find("[firmware load failed 2 time(s): 2 file wrong]"), std::string::npos) << e;
  EXPECT_EQ(sim(0, [](SimulatedFalcon& f) { return f.upload_attempts(); }), 2u);
}

TEST_F(FalconUsb, ABootLoaderThatNeverAnswersEndsAfterOneAttemptWithAClearError) {
  SimulatedFalconConfig c = twin(/*firmware_running=*/false);
  c.boot_loader_answers = false;  // no power supply
  const auto i = plug(c);
  FalconSettings s = settings();
  ASSERT_EQ(s.firmware_attempts, 10);  // libnifalcon's: but not one byte came, so one attempt (100 syncs)
  const std::string e = error_of([&] { FalconDevice(s, limits); });
  EXPECT_NE(e.find("the boot loader did not answer 100 syncs: is the Falcon's power supply plugged in?"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("[gave up after the first of 10 attempts"), std::string::npos) << e;
  EXPECT_EQ(sim(i, [](SimulatedFalcon& f) { return f.resets(); }), 1u);  // one DTR pulse: one attempt
}

TEST_F(FalconUsb, StaysNotReadyAndRendersNothingUntilHomed) {
  const auto i = plug();
  FalconDevice d(settings(), limits);
  EXPECT_FALSE(d.read().ready);
  d.render(Vec3(0, 0, 5), kDt);  // asked for force while not homed
  const falcon_sim::HostCommand c = sim(i, [](SimulatedFalcon& f) { return f.last_command(); });
  EXPECT_EQ(c.motor, (std::array<std::int16_t, 3>{0, 0, 0}));
  EXPECT_TRUE(c.homing);
  EXPECT_EQ(c.leds, kLedRed);
  home(d);
  EXPECT_LT(d.read().position.norm(), 1e-3);  // the hand holds it at the centre
  d.render(Vec3::Zero(), kDt);
  EXPECT_EQ(sim(i, [](SimulatedFalcon& f) { return f.last_command().leds; }), kLedGreen);
  // Homing mode stays on once homed: a real Falcon reports its legs homed only in it (libnifalcon).
  EXPECT_TRUE(sim(i, [](SimulatedFalcon& f) { return f.last_command().homing; }));
}

TEST_F(FalconUsb, TheHomingBitIsSetInEveryPacketBeforeAndAfterHoming) {
  // A real Falcon reports its homed legs only in homing mode, and keeps them homed only while the bit is
  // set: a driver that cleared it once homed would see "not homed" on the next status.
  const auto i = plug();
  FalconDevice d(settings(), limits);
  int without_homing = 0, ticks = 0;
  for (; ticks < 4000 && !d.read().ready; ++ticks) {
    d.render(Vec3::Zero(), kDt);
    without_homing += sim(i, [](SimulatedFalcon& f) { return f.last_command().homing ? 0 : 1; });
  }
  ASSERT_TRUE(d.read().ready);
  for (int k = 0; k < 500; ++k, ++ticks) {
    d.render(Vec3(0, 0, 1), kDt);
    without_homing += sim(i, [](SimulatedFalcon& f) { return f.last_command().homing ? 0 : 1; });
  }
  EXPECT_EQ(without_homing, 0) << "of " << ticks << " packets";
  EXPECT_EQ(d.counters().homing_losses, 0u);
  EXPECT_TRUE(d.read().ready);
}

TEST_F(FalconUsb, AnEnableButtonMustBeHeldToBeReady) {
  plug();  // the hand holds button 0 once homed
  FalconSettings s = settings();
  s.enable_button = 1;
  FalconDevice d(s, limits);
  for (int k = 0; k < 4000; ++k) d.render(Vec3::Zero(), kDt);
  EXPECT_TRUE(d.status().all_homed());
  EXPECT_FALSE(d.read().ready);
  EXPECT_EQ(d.read().buttons, 0x1);
}

TEST_F(FalconUsb, ARenderedForceMovesTheHeldHandleByForceOverStiffness) {
  // Statics through the whole path: J^T, commands, the firmware, the motors, the linkage, the encoders
  // and the forward kinematics. The hand's spring k balances F at x = F/k.
  plug();
  FalconDevice d(settings(), limits);
  home(d);
  const Vec3 force(1.0, -1.5, 2.0);
  const Vec3 expected = force / hands[0]->stiffness_npm;
  // Held for 200 exchanges in a row (a --stress run once read 0.27 mm off after a fixed 3000, a late answer's
  // torque-free exchange near the end).
  EXPECT_EQ(hold_balance(d, expected, 2e-4, [&] { d.render(force, kDt); }), 200)
      << d.read().position.transpose() << ", not " << expected.transpose();
}

TEST_F(FalconUsb, TheForceCalibrationScalesTheRenderedForce) {
  // motors.force_scale 1.5: the simulated motors render 1.5·F, which the hand's spring balances at 1.5·F/k.
  plug();
  FalconSettings s = settings();
  s.motors.force_scale = 1.5;
  FalconDevice d(s, limits);
  home(d);
  const Vec3 force(0.5, 1.0, -1.0);
  const Vec3 expected = 1.5 * force / hands[0]->stiffness_npm;
  EXPECT_EQ(hold_balance(d, expected, 2e-4, [&] { d.render(force, kDt); }), 200)
      << d.read().position.transpose() << ", not " << expected.transpose();
}

TEST_F(FalconUsb, TorquesAboveTheMotorsLimitNeverReachTheWire) {
  const auto i = plug();
  FalconDevice d(settings(), limits);
  home(d);
  for (int k = 0; k < 200; ++k) d.render(Vec3(0, 80, -60), kDt);
  EXPECT_GT(d.saturations(), 0u);
  const double seen = sim(i, [](SimulatedFalcon& f) { return f.max_joint_torque_seen(); });
  EXPECT_LE(seen, FalconMotors{}.max_joint_torque_nm + 1e-4);
}

TEST_F(FalconUsb, OutOfRangeBytesAreCountedReportedAndNotUsed) {
  // The simulated Falcon puts 0x20 in byte 5 of the next 3 statuses (encoder 2's lowest nibble): masked as
  // libnifalcon masks it, encoder 2 would be off by up to 15 counts. Each is counted as irregular and the
  // report says so, but none moves the handle: those ticks go unanswered (no torque).
  const auto i = plug();
  FalconDevice d(settings(), limits);
  home(d);
  sim(i, [](SimulatedFalcon& f) { f.garble_next(3); });
  for (int k = 0; k < 20; ++k) d.render(Vec3::Zero(), kDt);
  const FalconCounters c = d.counters();
  EXPECT_EQ(c.irregular_packets, 3u);
  EXPECT_EQ(c.irregular_nibbles, 3u);
  EXPECT_EQ(c.corrupt_packets, 0u);
  EXPECT_NE(d.report().find("3 irregular (3 nibbles"), std::string::npos) << d.report();
  EXPECT_LT(d.read().position.norm(), 1e-3);  // regular statuses again: the handle where the hand holds it
  EXPECT_FALSE(d.fault());
}

TEST_F(FalconUsb, AHandleHeldPastTheReachKeepsAnswering) {
  const std::size_t i = plug();
  FalconDevice d(settings(), limits);
  home(d);
  sim(i, [&](SimulatedFalcon&) {                  // the hand renders on the USB handler's thread
    hands[0]->target = Vec3(-0.06, -0.01, 0.08);  // the hand pulls the handle beyond what the linkage allows
  });
  for (int k = 0; k < 2000; ++k) d.render(Vec3(0, 0, 1), kDt);
  EXPECT_FALSE(d.fault()) << d.fault().text;
  EXPECT_TRUE(d.read().ready);
}

TEST_F(FalconUsb, AFirmwareThatFallsSilentIsLostAfterLostAfterMs) {
  const auto i = plug();
  FalconSettings s = settings();
  // Not the default 100 ms: a sanitizer build on a loaded 2-core host can stall one exchange of the homing
  // that long. 500 ms is still ten unanswered exchanges of reply_timeout_ms.
  s.lost_after_ms = 500;
  FalconDevice d(s, limits);
  home(d);
  sim(i, [](SimulatedFalcon& f) { f.hang(); });
  int ticks = 0;
  while (!d.fault() && ticks < 2000) {
    d.render(Vec3(0, 0, 3), kDt);
    ++ticks;
  }
  ASSERT_TRUE(d.fault());
  EXPECT_NE(std::string(d.fault().text).find("has not answered for 500 ms"), std::string::npos) << d.fault().text;
  EXPECT_EQ(d.fault().kind, FaultKind::kLost);
  EXPECT_GT(ticks, 1);  // one missed answer is not a lost device
  EXPECT_FALSE(d.read().ready);
}

TEST_F(FalconUsb, ZeroTorqueOnExit) {
  const auto i = plug();
  {
    FalconDevice d(settings(), limits);
    home(d);
    // Torque goes out on a fresh answer; on a loaded machine an answer can come late, so a few ticks.
    std::int16_t rendered = 0;
    for (int k = 0; k < 200 && rendered == 0; ++k) {
      d.render(Vec3(0, 0, 3), kDt);
      rendered = sim(i, [](SimulatedFalcon& f) { return f.last_command().motor[0]; });
    }
    EXPECT_NE(rendered, 0);
  }
  const falcon_sim::HostCommand last = sim(i, [](SimulatedFalcon& f) { return f.last_command(); });
  EXPECT_EQ(last.motor, (std::array<std::int16_t, 3>{0, 0, 0}));
  EXPECT_EQ(last.leds, 0);
}

TEST_F(FalconUsb, AnUnplugIsDetectedWithinAFewTicksAndNothingMoreIsRendered) {
  const auto i = plug();
  FalconDevice d(settings(), limits);
  home(d);
  bed.unplug(i);
  int ticks = 0;
  while (!d.fault() && ticks < 100) {
    d.render(Vec3(0, 0, 3), kDt);
    ++ticks;
  }
  ASSERT_TRUE(d.fault());
  EXPECT_LE(ticks, 5);
  EXPECT_NE(std::string(d.fault().text).find("device lost"), std::string::npos) << d.fault().text;
  EXPECT_EQ(d.fault().kind, FaultKind::kLost);
  EXPECT_FALSE(d.read().ready);
  const auto commands = sim(i, [](SimulatedFalcon& f) { return f.commands(); });
  d.render(Vec3(0, 0, 3), kDt);  // a faulted device sends nothing
  EXPECT_EQ(sim(i, [](SimulatedFalcon& f) { return f.commands(); }), commands);
  EXPECT_TRUE(list_falcons().empty());
}

int main(int argc, char** argv) {
  // Below libusb the simulated Falcons exist only for a process that umockdev's preload library wraps.
  forcelink::testing::rerun_under_umockdev(argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
