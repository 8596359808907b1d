// forcelink-slave on a simulated board (forcelink-comedi-sim), pressing the slave arm into its wall for a
// controller of the test's own, then sent a signal that would by default leave the last torque on the
// converter and the amplifier enabled: SIGHUP (an ssh session dropped) and SIGQUIT end it cleanly, SIGTSTP
// (Ctrl-Z) stops it with the board made safe, and SIGCONT resumes it at 0 V until fresh demands.
#include <gtest/gtest.h>

#include <atomic>
#include <regex>
#include <thread>

#include "common/app/child_process.hpp"
#include "common/net/frame_socket.hpp"
#include "common/net/handshake.hpp"
#include "support/process_helpers.hpp"
#include "tests/daq/shipped_slave_config.hpp"

using namespace forcelink;
using namespace std::chrono_literals;

namespace {
/// The shipped slave config with the amplifier's enable on line 0, held high or as a heartbeat.
std::string slave_config(bool heartbeat) {
  return heartbeat ? forcelink::testing::slave_config_with_enable(
                         "{subdevice: -1, channel: 0, heartbeat: true}", "signals_slave_heartbeat.yaml")
                   : forcelink::testing::slave_config_with_enable("{subdevice: -1, channel: 0}",
                                                                  "signals_slave.yaml");
}

/// A realtime controller, its master arm held at 0.5 rad, beyond the slave's wall at 0.3 rad: the coupling
/// at the slave presses the arm into the wall, K_f·(0.5 − θ) with θ ≈ 0.32 rad, about 0.6 V out.
class Presser {
 public:
  explicit Presser(std::uint16_t port)
      : socket_(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port), 2000ms) {
    socket_.send(make_hello(protocol::Role::kController, protocol::Mode::kRealtime, 1000, "presser"));
    const auto reply = socket_.receive(2000ms);
    if (!reply) throw std::runtime_error("no Welcome");
    accept_welcome(reply->message);
    thread_ = std::thread([this] {
      protocol::ForceDemand d;
      d.master_position_m = {0.5, 0, 0};
      d.force_n = {0.07, 0, 0};  // engaged: not zero
      try {
        while (!stop_.load()) {
          socket_.send(d);
          std::this_thread::sleep_for(1ms);
        }
      } catch (const std::exception&) {  // the slave went away: nothing more to press
      }
    });
  }
  ~Presser() {
    stop_.store(true);
    thread_.join();
  }

 private:
  FrameSocket socket_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// [V] the last "output 0 <when> X V" the simulation logged, or 99.
double logged_v(const std::string& log, const std::string& when) {
  const std::regex line("output 0 " + when + " (-?[0-9.]+) V");
  double v = 99;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), line); it != std::sregex_iterator(); ++it)
    v = std::stod((*it)[1]);
  return v;
}

/// Asks the simulation what the board holds until `ok` says yes (or 10 s pass); its last answer's line.
template <class Ok>
std::string board_now(const ChildProcess& sim, Ok ok) {
  std::string last;
  for (int i = 0; i < 100; ++i) {
    const std::size_t before = sim.log().size();
    sim.signal(SIGUSR1);
    std::this_thread::sleep_for(100ms);
    const std::string log = sim.log();
    const std::size_t at = log.find("output 0 now at", before);
    if (at == std::string::npos) continue;
    last = log.substr(at, log.find('\n', at) - at);
    if (ok(logged_v(last, "now at"), last)) break;
  }
  return last;
}

struct PressedSlave {
  std::unique_ptr<ChildProcess> sim;
  std::unique_ptr<Presser> presser;
};

/// The slave under the simulation, pressed into its wall until the board puts out more than 0.3 V.
PressedSlave pressed_slave(const std::string& name, bool heartbeat) {
  const std::uint16_t port = free_port();
  const std::string config = slave_config(heartbeat);
  PressedSlave r;
  r.sim = std::make_unique<ChildProcess>(
      std::vector<std::string>{forcelink::testing::binary("tests/forcelink-comedi-sim"), "--arm", "slave",
                               "--config", config, "--board-clock", "--",
                               forcelink::testing::binary("slave/forcelink-slave"), "--config", config,
                               "--listen", "127.0.0.1:" + std::to_string(port)},
      forcelink::testing::temp_file("signals_" + name + ".log"));
  if (!wait_for_port(port, 10s)) throw std::runtime_error("the slave did not listen: " + r.sim->log());
  r.presser = std::make_unique<Presser>(port);
  const std::string pressing = board_now(*r.sim, [](double v, const std::string&) { return v > 0.3; });
  if (logged_v(pressing, "now at") <= 0.3) throw std::runtime_error("never pressed: " + r.sim->log());
  if (pressing.find("amplifier enabled") == std::string::npos)
    throw std::runtime_error("the amplifier was not enabled: " + pressing);
  return r;
}

void expect_a_clean_end_on(int sig, const std::string& name) {
  PressedSlave r = pressed_slave(name, false);
  r.sim->signal(sig);  // passed on to forcelink-slave
  EXPECT_EQ(r.sim->wait(20s), 0) << r.sim->log();
  const std::string log = r.sim->log();
  EXPECT_NE(log.find("shutting down: " + name), std::string::npos) << log;
  EXPECT_NEAR(logged_v(log, "left at"), 0.0, 1e-3) << log;
  EXPECT_NE(log.find("amplifier disabled, enable line low"), std::string::npos) << log;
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
  EXPECT_NEAR(logged_v(r.sim->log(), "left at"), 0.0, 1e-3) << r.sim->log();
  EXPECT_NE(r.sim->log().find("amplifier disabled, enable line low"), std::string::npos) << r.sim->log();
}
