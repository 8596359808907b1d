// forcelink-falcon-sim: plugs a simulated Novint Falcon into a simulated USB bus and runs a command — in
// practice forcelink-master with device.kind: falcon — that sees it below libusb, as it would see a real
// one. The scripted operator's hand holds the handle: it homes the Falcon, watches the slave as an observer
// (the screen of seed 000's setup), does the task, and presses the finish button when it is done.

#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <thread>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "common/app/cli.hpp"
#include "common/app/parse_command_line.hpp"
#include "common/config/loader.hpp"
#include "common/error.hpp"
#include "common/net/endpoint.hpp"
#include "common/net/frame_socket.hpp"
#include "common/net/handshake.hpp"
#include "common/net/slave_watcher.hpp"
#include "master/devices/falcon/falcon_device.hpp"
#include "master/operators/reach_operator.hpp"
#include "master/operators/scripted_operator.hpp"
#include "master/trial/master_config.hpp"
#include "master/trial/trial.hpp"
#include "tests/falcon_sim/usb_testbed.hpp"
#include "tests/support/umockdev.hpp"

using namespace forcelink;

namespace {
/// The scripted operator's hand on the Falcon's handle: it looks at the slave before each cycle and, once
/// the task is done, presses the finish button. The operator is the one for the slave's task: the scalpel's
/// (master/operators/scripted_operator.hpp) or the 3-DOF arm's reach (master/operators/reach_operator.hpp).
class OperatorHand final : public master::Device {
 public:
  OperatorHand(master::Rig op, const SlaveWatcher& watcher, int finish_button)
      : op_(std::move(op)), watcher_(watcher), finish_button_(finish_button) {}
  [[nodiscard]] std::string name() const override { return op_.device->name(); }
  [[nodiscard]] master::DeviceLimits limits() const override { return op_.device->limits(); }
  [[nodiscard]] master::HandleState read() const override {
    master::HandleState h = op_.device->read();
    if (op_.scenario->finished() && finish_button_ >= 0)
      h.buttons = static_cast<std::uint8_t>(1 << finish_button_);
    return h;
  }
  void render(const Vec3& force, double dt) override {
    op_.scenario->observe(watcher_.latest(), t_);
    op_.device->render(force, dt);
    t_ += dt;
  }

 private:
  master::Rig op_;
  const SlaveWatcher& watcher_;
  int finish_button_;
  double t_ = 0.0;
};

void write_file(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw DataError("cannot write " + path);
}

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError("cannot read --firmware " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The twin's own settings from the command line (the rest comes from the master's config).
struct TwinOptions {
  std::string firmware_path;
  bool firmware_running = false, packet_clock = false, sync_zero = false, never_finish = false;
  double flaky_uploads = 0.0;

  void add_to(CLI::App& app) {
    app.add_option("--firmware", firmware_path, "the image the simulated boot loader takes as its firmware");
    app.add_flag("--firmware-running", firmware_running, "the Falcon starts with its firmware loaded");
    app.add_flag("--packet-clock", packet_clock,
                 "each packet is one cycle of the mechanism (for a --lockstep master; default: wall time)");
    app.add_flag("--sync-leading-zero", sync_zero, "the boot loader answers its sync with a leading 00");
    app.add_flag("--never-finish", never_finish,
                 "the hand never presses the finish button (a trial as long as the master's --duration)");
    app.add_option("--flaky-uploads", flaky_uploads,
                   "share of units (0-1) whose first firmware upload fails until the host reopens them");
  }

  [[nodiscard]] falcon_sim::SimulatedFalconConfig config(double dt, int enable_button) const {
    falcon_sim::SimulatedFalconConfig sim;
    sim.cycle_s = dt;
    sim.wall_clock = !packet_clock;
    sim.firmware_running = firmware_running;
    sim.sync_reply = sync_zero ? falcon_sim::SyncReply::kLeadingZero : falcon_sim::SyncReply::kPlain;
    sim.flaky_upload_fraction = flaky_uploads;
    sim.firmware = firmware_path.empty() ? falcon_sim::synthetic_firmware() : read_file(firmware_path);
    if (enable_button >= 0) sim.buttons = static_cast<std::uint8_t>(1 << enable_button);
    return sim;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "forcelink-falcon-sim: a simulated Novint Falcon on a simulated USB bus (umockdev), for a command\n"
      "that drives it as a real one: scripted operator -> hand -> Falcon -> USB -> forcelink-master.\n"
      "  forcelink-falcon-sim --config configs/master-falcon-sim.yaml -- forcelink-master --config "
      "configs/master-falcon-sim.yaml"};
  std::string config_path, operator_file, make_firmware, serial = "FSIM0001", slave;
  TwinOptions twin;
  std::vector<std::string> command;
  app.add_option("-c,--config", config_path,
                 "the master's config: its slave, rate, mapping, task and device");
  app.add_option("-s,--slave", slave, "HOST:PORT of the slave the operator watches (default: the config's)");
  app.add_option(
      "--operator", operator_file,
      "the scalpel operator's parameters (default: the built-in operator; against the 3-DOF arm the "
      "reach operator's defaults)");
  app.add_option("--make-firmware", make_firmware,
                 "write the simulation's synthetic firmware image and exit");
  app.add_option("--serial", serial, "the simulated Falcon's serial number");
  twin.add_to(app);
  app.add_option("command", command, "the command to run against it (after --)");
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;

  return run_main("forcelink-falcon-sim", [&] {
    if (!make_firmware.empty()) {
      write_file(make_firmware, falcon_sim::synthetic_firmware());
      return 0;
    }
    if (command.empty()) throw ConfigError("no command to run (give it after --)");
    if (config_path.empty())
      throw ConfigError("--config: the master's config is needed to simulate its Falcon");
    setup_logging("falcon-sim", "info");
    auto config = config::load_or_default<master::MasterConfig>(config_path);
    if (!slave.empty()) config.slave = slave;
    if (config.device.kind.name() != "falcon")
      throw ConfigError(config_path + ": device.kind is " + config.device.kind.name() +
                        "; the simulated Falcon needs falcon");
    const auto* falcon = &config.device.kind.params<master::falcon::FalconSettings>();
    const std::string source = address_source("--slave", slave, config_path, "slave");
    const auto endpoint = resolve(parse_host_port(config.slave, source), source);
    const double dt = 1.0 / config.rate_hz;

    SlaveWatcher watcher(endpoint, config.rate_hz, "falcon-sim hand");
    const TaskConfig task = master::load_task(config);
    const protocol::Welcome welcome = watcher.welcome();
    const master::DeviceContext context{config.device.limits(), welcome, dt, task, config.mapping};
    master::Rig op =
        welcome.environment_name == "manipulator3"
            ? master::ReachOperator::rig(master::ReachOperatorSettings{}, context)
            : master::ScriptedOperator::rig(master::ScriptedOperatorSettings{operator_file}, context);
    auto hand = std::make_shared<OperatorHand>(std::move(op), watcher, twin.never_finish ? -1 : falcon->finish_button);

    falcon_sim::FalconTestbed bed;
    bed.add(twin.config(dt, falcon->enable_button), hand, serial);
    spdlog::info("falcon-sim: a simulated Falcon (serial {}) is plugged in; running {}", serial, command[0]);

    const int status = forcelink::testing::run_under_testbed(command, bed.root(), "forcelink-falcon-sim");
    // What the Falcon was left with: a master that exits cleanly leaves it at zero torque, LEDs off.
    bed.with(0, [](falcon_sim::SimulatedFalcon& f) {
      const auto& c = f.last_command();
      spdlog::info("falcon-sim: {} commands; the last: motors {} {} {}, LEDs {:#x}; IN packets: {} with data, {} "
                   "empty (the latency timer ran out before the reply was ready)",
                   f.commands(), c.motor[0], c.motor[1], c.motor[2], c.leds, f.chip().data_packets(),
                   f.chip().empty_packets());
    });
    return status;
  });
}
