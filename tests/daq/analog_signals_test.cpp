// forcelink-slave on a simulated board (forcelink-comedi-sim), pressing the slave arm into its wall for a
// controller of the test's own, then sent a signal that would by default leave the last torque on the
// converter and the amplifier enabled: SIGHUP (an ssh session dropped) and SIGQUIT end it cleanly, SIGTSTP
// (Ctrl-Z) stops it with the board made safe, and SIGCONT resumes it at 0 V until fresh demands.
#include <gtest/gtest.h>

#include "tests/daq/pressed_slave.hpp"

using namespace forcelink;
using namespace std::chrono_literals;

namespace {
using forcelink::testing::board_now;
using forcelink::testing::logged_v;
using forcelink::testing::pressed_slave;
using forcelink::testing::PressedSlave;

void expect_a_clean_end_on(int sig, const std::string& name) {
  PressedSlave r = pressed_slave(name, false);
  r.sim->signal(sig);  // passed on to forcelink-slave
  EXPECT_EQ(r.sim->wait(20s), 0) << r.sim->log();
  const std::string log = r.sim->log();
  EXPECT_NE(log.find("shutting down: " + name), std::string::npos) << log;
  forcelink::testing::expect_left_safe(log);
}
}  // namespace

TEST(AnalogSignals, SighupMidTrialEndsTheSlaveAtZeroVoltsWithItsAmplifierDisabled) {
  expect_a_clean_end_on(SIGHUP, "SIGHUP");
}

TEST(AnalogSignals, SigquitMidTrialEndsTheSlaveAtZeroVoltsWithItsAmplifierDisabled) {
  expect_a_clean_end_on(SIGQUIT, "SIGQUIT");
}

TEST(AnalogSignals, SigtstpStopsTheSlaveAtZeroVoltsWithItsLineLowAndSigcontResumesIt) {
  PressedSlave r = pressed_slave("SIGTSTP", true);
  r.sim->signal(SIGTSTP);
  ASSERT_TRUE(forcelink::testing::wait_for_log(*r.sim, "SIGTSTP: the outputs at 0 V", 10s)) << r.sim->log();
  std::this_thread::sleep_for(200ms);  // stopped: nothing toggles the heartbeat line meanwhile
  const std::string stopped = board_now(*r.sim, [](double, const std::string&) { return true; });
  EXPECT_NEAR(logged_v(stopped, "now at"), 0.0, 1e-3) << stopped;
  EXPECT_NE(stopped.find("enable line low"), std::string::npos) << stopped;
  r.sim->signal(SIGCONT);
  ASSERT_TRUE(forcelink::testing::wait_for_log(*r.sim, "SIGCONT: the amplifier enabled again", 10s))
      << r.sim->log();
  // Fresh demands press again, through an amplifier the heartbeat enables.
  const std::string resumed = board_now(*r.sim, [](double v, const std::string& line) {
    return v > 0.3 && line.find("amplifier enabled") != std::string::npos;
  });
  EXPECT_GT(logged_v(resumed, "now at"), 0.3) << r.sim->log();
  r.sim->signal(SIGTERM);
  EXPECT_EQ(r.sim->wait(20s), 0) << r.sim->log();
  forcelink::testing::expect_left_safe(r.sim->log());
}
