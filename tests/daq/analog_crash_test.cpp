// forcelink-slave on a simulated board, its arm pressed into the wall, then ended by what no clean shutdown
// survives: a fatal signal (SIGSEGV, SIGABRT: no destructor runs, but the last-resort zero goes out before
// the process dies) and SIGKILL (nothing runs: only the heartbeat's external watchdog disables the amplifier;
// a line held high stays latched high).
#include <gtest/gtest.h>
#include <sys/resource.h>

#include "tests/daq/pressed_slave.hpp"

using namespace forcelink;
using namespace std::chrono_literals;

namespace {
using forcelink::testing::logged_v;
using forcelink::testing::pressed_slave;
using forcelink::testing::PressedSlave;

/// The slave's pid, as the simulation logged it (0 when it did not).
pid_t slave_pid(const ChildProcess& sim) {
  std::smatch m;
  const std::string log = sim.log();
  return std::regex_search(log, m, std::regex("the command runs as pid ([0-9]+)")) ? std::stoi(m[1]) : 0;
}

/// Sends `sig` to the slave itself (not through the simulation, which passes on only what ends it cleanly)
/// and waits for the simulation to report what the board was left with; the simulation's log.
std::string kill_slave(PressedSlave& r, int sig) {
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);  // the slave may dump core: not in the build tree
  const pid_t pid = slave_pid(*r.sim);
  EXPECT_GT(pid, 0) << r.sim->log();
  if (pid > 0) ::kill(pid, sig);
  const int status = r.sim->wait(20s);
  EXPECT_NE(status, 0) << r.sim->log();  // died of the signal, not a clean end
  const std::string log = r.sim->log();
  EXPECT_NE(log.find("output 0 left at"), std::string::npos)  // the simulation outlived it
      << "the simulation's status " << status << "\n"
      << log;
  return log;
}

void expect_the_last_resort_zero_on(int sig, const char* name) {
  PressedSlave r = pressed_slave(name, false);  // the enable line held high: it would stay latched
  const std::string log = kill_slave(r, sig);
  EXPECT_EQ(log.find("shutting down"), std::string::npos) << log;  // no clean end did this
  forcelink::testing::expect_left_safe(log);
}
}  // namespace

TEST(AnalogCrash, SigsegvMidTrialLeavesZeroVoltsAndTheLineLowThroughThePrecomputedZero) {
  expect_the_last_resort_zero_on(SIGSEGV, "SIGSEGV");
}

TEST(AnalogCrash, SigabrtMidTrialLeavesZeroVoltsAndTheLineLowThroughThePrecomputedZero) {
  expect_the_last_resort_zero_on(SIGABRT, "SIGABRT");
}

TEST(AnalogCrash, SigkillWithAHeartbeatLetsTheWatchdogDropTheAmplifier) {
  PressedSlave r = pressed_slave("SIGKILL_heartbeat", true);
  const std::string log = kill_slave(r, SIGKILL);
  // Nothing ran: the converter still holds the press …
  EXPECT_GT(logged_v(log, "left at"), 0.3) << log;
  // … but no edge came after the kill, the monostable ran out, and the amplifier passes nothing.
  EXPECT_NE(log.find("amplifier disabled"), std::string::npos) << log;
}

TEST(AnalogCrash, SigkillWithTheLineHeldHighLeavesTheAmplifierEnabledWhichIsWhyTheHeartbeatExists) {
  PressedSlave r = pressed_slave("SIGKILL_latched", false);
  const std::string log = kill_slave(r, SIGKILL);
  EXPECT_GT(logged_v(log, "left at"), 0.3) << log;
  EXPECT_NE(log.find("amplifier enabled, enable line high"), std::string::npos) << log;
}
