#pragma once
// The Falcon driver's tests against simulated Falcons below libusb (tests/falcon_sim): the test bed, spring
// hands, and the settings the tests share (usb_test.cpp, pipeline_test.cpp).
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "falcon/spring_hand.hpp"
#include "master/devices/falcon/falcon_device.hpp"
#include "support/loop_tick.hpp"
#include "support/temp_files.hpp"
#include "tests/falcon_sim/usb_testbed.hpp"

using namespace forcelink;
using namespace forcelink::master::falcon;
using forcelink::falcon_sim::FalconTestbed;
using forcelink::falcon_sim::SimulatedFalcon;
using forcelink::falcon_sim::SimulatedFalconConfig;

using forcelink::testing::kDt;

inline std::string write_file(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  const std::string path = forcelink::testing::temp_file("falcon_" + name);
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return path;
}

class FalconUsb : public ::testing::Test {
 protected:
  /// The tests' simulated Falcon: the synthetic firmware, the hand holding button 0 once homed, in wall time
  /// or not as twin_wall_clock says.
  [[nodiscard]] SimulatedFalconConfig twin(bool firmware_running = true) const {
    SimulatedFalconConfig c;
    c.firmware = falcon_sim::synthetic_firmware();
    c.firmware_running = firmware_running;
    c.buttons = 0x1;
    c.wall_clock = twin_wall_clock;
    return c;
  }
  /// A Falcon held by a spring hand, with or without its firmware running.
  std::size_t plug(bool firmware_running = true, const std::string& serial = "FSIM0001") {
    return plug(twin(firmware_running), serial);
  }
  std::size_t plug(const SimulatedFalconConfig& c, const std::string& serial = "FSIM0001") {
    auto hand = std::make_shared<forcelink::testing::SpringHand>();
    hands.push_back(hand);
    return bed.add(c, hand, serial);
  }
  FalconSettings settings() {
    FalconSettings s;
    s.firmware_file = write_file("good.bin", falcon_sim::synthetic_firmware());
    // A shared CI host can stall the simulated bus far longer than a USB bus stalls: generous timeouts, so
    // that a late answer (after which the device renders no torque for a tick) stays rare in every test.
    s.reply_timeout_ms = 50;
    s.lost_after_ms = 2000;
    return s;
  }
  /// Exchanges until homed and the homing gesture is over: the simulated hand makes the gesture the
  /// firmware's homing mode asks for, then holds the handle and button 0. `dt`: the twin's cycle_s.
  static void home(FalconDevice& d, double dt = kDt) {
    const int most = static_cast<int>(5.0 / dt);
    for (int k = 0; k < most && !(d.read().ready && d.read().buttons); ++k) d.render(Vec3::Zero(), dt);
    ASSERT_TRUE(d.read().ready) << "not homed after 5 s of exchanges";
  }
  template <class F>
  auto sim(std::size_t i, F&& f) {
    return bed.with(i, std::forward<F>(f));
  }

  /// The mechanism in wall time, as a real one lives (real-time tests, whose driver times the handle's
  /// stillness in wall time), or one firmware cycle an exchange (lockstep tests: a loaded host cannot stretch it).
  bool twin_wall_clock = false;
  FalconTestbed bed;
  std::vector<std::shared_ptr<forcelink::testing::SpringHand>> hands;
  master::DeviceLimits limits{9.0, 0.04};
};

/// The Falcon in real time: exchanges on the device's own thread (master/devices/falcon/falcon_pipeline.cpp), the
/// loop played here tick by tick (sense, read, render), paced by a 1 ms sleep as a loop would be.
class FalconPipeline : public FalconUsb {
 protected:
  // The driver times the handle's stillness in wall time here: a twin on the packet clock would make its
  // homing gesture ten times slower on a host that exchanges at 100 Hz, and its turnaround would look still.
  FalconPipeline() { twin_wall_clock = true; }
  /// One loop tick: the newest status, then the force.
  static void tick(FalconDevice& d, const Vec3& force) {
    d.sense();
    d.render(force, kDt);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  static void home(FalconDevice& d) {
    for (int k = 0; k < 10000 && !(d.read().ready && d.read().buttons); ++k) tick(d, Vec3::Zero());
    ASSERT_TRUE(d.read().ready) << "not homed after 10000 ticks";
  }
  /// A device with its exchange thread running, homed; max_status_age_ms as given (the default is 3 ms).
  std::unique_ptr<FalconDevice> homed_pipeline(
      double max_status_age_ms = FalconSettings{}.max_status_age_ms) {
    FalconSettings s = settings();
    s.max_status_age_ms = max_status_age_ms;
    auto d = std::make_unique<FalconDevice>(s, limits);
    d->start_pipeline();
    home(*d);
    return d;
  }
};
