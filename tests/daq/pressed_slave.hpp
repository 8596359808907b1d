#pragma once
// forcelink-slave under forcelink-comedi-sim, its arm pressed into the wall by a controller of the test's
// own (about 0.6 V out, the amplifier enabled): what the signal and crash tests start from, and how they ask
// the simulation what the board holds.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <regex>
#include <string>
#include <thread>

#include "common/app/child_process.hpp"
#include "common/net/frame_socket.hpp"
#include "common/net/handshake.hpp"
#include "support/process_helpers.hpp"
#include "tests/daq/shipped_slave_config.hpp"

namespace forcelink::testing {

using namespace std::chrono_literals;

/// The shipped slave config with the amplifier's enable on line 0, held high or as a heartbeat.
inline std::string slave_config(bool heartbeat) {
  return heartbeat ? slave_config_with_enable("{subdevice: -1, channel: 0, heartbeat: true}",
                                              "signals_slave_heartbeat.yaml")
                   : slave_config_with_enable("{subdevice: -1, channel: 0}", "signals_slave.yaml");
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
inline double logged_v(const std::string& log, const std::string& when) {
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
inline PressedSlave pressed_slave(const std::string& name, bool heartbeat) {
  const std::uint16_t port = free_port();
  const std::string config = slave_config(heartbeat);
  PressedSlave r;
  r.sim = std::make_unique<ChildProcess>(
      std::vector<std::string>{binary("tests/forcelink-comedi-sim"), "--arm", "slave", "--config", config,
                               "--board-clock", "--", binary("slave/forcelink-slave"), "--config", config,
                               "--listen", "127.0.0.1:" + std::to_string(port)},
      temp_file("signals_" + name + ".log"));
  if (!wait_for_port(port, 10s)) throw std::runtime_error("the slave did not listen: " + r.sim->log());
  r.presser = std::make_unique<Presser>(port);
  const std::string pressing = board_now(*r.sim, [](double v, const std::string&) { return v > 0.3; });
  if (logged_v(pressing, "now at") <= 0.3) throw std::runtime_error("never pressed: " + r.sim->log());
  if (pressing.find("amplifier enabled") == std::string::npos)
    throw std::runtime_error("the amplifier was not enabled: " + pressing);
  return r;
}

/// What the simulation's log says the board was left with is the safe state: 0 V, the amplifier disabled
/// and its enable line low.
inline void expect_left_safe(const std::string& log) {
  EXPECT_NEAR(logged_v(log, "left at"), 0.0, 1e-3) << log;
  EXPECT_NE(log.find("amplifier disabled, enable line low"), std::string::npos) << log;
}

}  // namespace forcelink::testing
