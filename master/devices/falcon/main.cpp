// forcelink-falcon: a Novint Falcon on the bench, before any trial (docs/DEVICES.md, "The first hour"), as
// libnifalcon's falcon_test_cli is: list the Falcons, load the firmware, home it, watch its encoders,
// position and buttons live, cycle its LEDs, and feel a gentle spring or wall. Forces stay small
// (--max-force, 2 N by default) and are zero until the Falcon is homed and held still.
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "common/app/cli.hpp"
#include "common/app/parse_command_line.hpp"
#include "common/error.hpp"
#include "master/devices/falcon/falcon_device.hpp"
#include "master/devices/falcon/falcon_firmware.hpp"

using namespace forcelink;
using namespace forcelink::master::falcon;

namespace {
volatile std::sig_atomic_t g_stop = 0;

struct Options {
  FalconSettings falcon;
  double seconds = 30;          ///< [s] how long show, spring and wall run
  double stiffness_npm = 100;   ///< [N/m] the spring's and the wall's
  double max_force_n = 2;       ///< [N] the largest force they render
  bool force_firmware = false;  ///< load even when the firmware runs
};

/// Ticks of 1 ms for opts.seconds (or until Ctrl-C): force_of(handle) rendered, a line printed 5 times a
/// second.
template <class Force>
int run_device(const Options& opts, Force&& force_of) {
  FalconDevice d(opts.falcon, master::DeviceLimits{opts.max_force_n, 0.05});
  const auto ticks = static_cast<long>(opts.seconds * 1000);
  for (long k = 0; k < ticks && !g_stop && !d.fault(); ++k) {
    const master::HandleState h = d.read();
    Vec3 f = h.ready ? force_of(h.position) : Vec3::Zero();
    if (f.norm() > opts.max_force_n) f *= opts.max_force_n / f.norm();
    d.render(f, 0.001);
    if (k % 200 == 0) {
      const Status& s = d.status();
      std::printf("%s enc %6d %6d %6d  p [%+7.1f %+7.1f %+7.1f] mm  F [%+5.2f %+5.2f %+5.2f] N  buttons %x\n",
                  !s.all_homed() ? "NOT HOMED" : (h.ready ? "ready    " : "homed    "), s.encoder[0],
                  s.encoder[1], s.encoder[2], h.position.x() * 1e3, h.position.y() * 1e3,
                  h.position.z() * 1e3, f.x(), f.y(), f.z(), h.buttons);
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (d.fault()) std::printf("%s\n", d.fault().text);
  return d.fault() ? 1 : 0;  // the device's report is logged as it closes
}

int list() {
  const auto falcons = list_falcons();
  if (falcons.empty()) std::printf("no Novint Falcon (USB 0403:cb48) found: is it plugged in and powered?\n");
  for (const auto& f : falcons)
    std::printf("%d  usb %s  %s  serial %s  %s\n", f.index, f.path.c_str(), f.node.c_str(),
                f.serial.empty() ? "?" : f.serial.c_str(), f.problem.empty() ? "ok" : f.problem.c_str());
  return 0;
}

int load(const Options& opts) {
  const auto image = read_firmware_file(opts.falcon.firmware_file);
  FtdiLink link(opts.falcon.device_index, opts.falcon.serial);
  enter_firmware_mode(link);
  if (!opts.force_firmware && firmware_answers(link)) {
    std::printf("%s: firmware already running (--force to load again)\n", link.description().c_str());
    return 0;
  }
  FirmwareLoading how;
  how.attempts = opts.falcon.firmware_attempts;
  const int attempt = load_firmware(link, image, how);
  std::printf("%s: firmware loaded (attempt %d of up to %d)\n", link.description().c_str(), attempt,
              how.attempts);
  return 0;
}

/// Red, green, blue, each for a second, through raw command packets (zero torque, homing on).
int leds(const Options& opts) {
  FtdiLink link(opts.falcon.device_index, opts.falcon.serial);
  enter_firmware_mode(link);
  if (!firmware_answers(link)) throw DeviceError(link.description() + ": no firmware running: load it first");
  const std::pair<Led, const char*> colours[] = {{kLedRed, "red"}, {kLedGreen, "green"}, {kLedBlue, "blue"}};
  for (const auto& [led, name] : colours) {
    std::printf("LED %s\n", name);
    std::fflush(stdout);
    for (int k = 0; k < 100 && !g_stop; ++k) {
      link.write(encode(Command{{}, led, true}), 100);
      std::uint8_t buf[64];
      link.read(buf, 10);
    }
  }
  link.write(encode(Command{{}, 0, true}), 100);
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"forcelink-falcon: a Novint Falcon on the bench (docs/DEVICES.md, \"The first hour\")"};
  Options o;
  app.add_option("--device-index", o.falcon.device_index, "which Falcon, in bus order")
      ->capture_default_str();
  app.add_option("--serial", o.falcon.serial, "the Falcon with this serial number");
  app.add_option("--firmware", o.falcon.firmware_file, "the firmware image, loaded when none runs");
  app.add_option("--reply-timeout-ms", o.falcon.reply_timeout_ms, "wait for each answer [ms]")
      ->capture_default_str();
  app.add_option("--lost-after-ms", o.falcon.lost_after_ms, "silence that means the Falcon is lost [ms]")
      ->capture_default_str();
  app.add_option("--seconds", o.seconds, "how long show, spring and wall run [s]")->capture_default_str();
  app.add_option("--stiffness", o.stiffness_npm, "spring and wall stiffness [N/m]")->capture_default_str();
  app.add_option("--max-force", o.max_force_n, "the largest force rendered [N]")->check(CLI::Range(0.0, 5.0));
  app.require_subcommand(1);
  app.fallthrough();  // the options above may follow the subcommand too
  app.add_subcommand("list", "the Falcons on the bus, and why one cannot be opened");
  app.add_subcommand("firmware", "load the firmware (--firmware FILE)")
      ->add_flag("--force", o.force_firmware, "load even when the firmware runs");
  app.add_subcommand("home", "home it (pull out, push in, hold still), then show it for --seconds");
  app.add_subcommand("show", "encoders, position and buttons five times a second, no force");
  app.add_subcommand("leds", "red, green, blue, a second each");
  app.add_subcommand("spring", "a spring to the workspace centre: F = -k p");
  app.add_subcommand("wall", "a wall at z = 0: pushing the handle in (z < 0) meets F_z = -k z");
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  // Every signal a terminal or a supervisor sends ends the test with zero torque, never the default action
  // with a spring's force left on the handle.
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGTSTP}) std::signal(sig, [](int) { g_stop = 1; });
  return run_main("forcelink-falcon", [&] {
    setup_logging("falcon", "info");
    const std::string cmd = app.get_subcommands().front()->get_name();
    if (cmd == "list") return list();
    if (cmd == "firmware") return load(o);
    if (cmd == "leds") return leds(o);
    const double k = o.stiffness_npm;
    if (cmd == "spring") return run_device(o, [k](const Vec3& p) { return Vec3(-k * p); });
    if (cmd == "wall")
      return run_device(o, [k](const Vec3& p) { return Vec3(0, 0, p.z() < 0 ? -k * p.z() : 0); });
    return run_device(o, [](const Vec3&) { return Vec3::Zero(); });  // home, show
  });
}
