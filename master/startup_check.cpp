#include "master/startup_check.hpp"

#include <fmt/format.h>

#include "common/app/startup_check.hpp"
#include "common/config/loader.hpp"
#include "common/config/printer.hpp"
#include "common/error.hpp"
#include "common/net/endpoint.hpp"
#include "master/devices/falcon/falcon_device.hpp"
#include "master/devices/falcon/ftdi_link.hpp"
#include "master/trial/master_config.hpp"
#include "master/trial/trial.hpp"

namespace forcelink::master {
namespace {

/// The Falcon the settings choose (serial, else device_index), as --list-devices finds it: on the bus, and
/// one that libusb lets this user open (the udev rule's group). Opened only for its serial, as the list does.
std::string falcon_found(const falcon::FalconSettings& settings) {
  const auto falcons = falcon::list_falcons();
  for (const auto& f : falcons) {
    const bool chosen =
        settings.serial.empty() ? f.index == settings.device_index : f.serial == settings.serial;
    if (!chosen) continue;
    if (!f.problem.empty())
      throw DeviceError("Falcon " + std::to_string(f.index) + " at " + f.node + ": " + f.problem);
    return "device: Falcon " + std::to_string(f.index) + " at " + f.node + " can be opened";
  }
  throw DeviceError(
      (settings.serial.empty() ? "device_index " + std::to_string(settings.device_index)
                               : "serial '" + settings.serial + "'") +
      ": no such Falcon among the " + std::to_string(falcons.size()) +
      " on the bus (USB 0403:cb48): is it plugged in and powered? (forcelink-master --list-devices)");
}

std::string would_run(const MasterConfig& config) {
  return fmt::format("forcelink-master with {} against the slave at {} at {} Hz, {}",
                     config.device.kind.name(), config.slave, config.rate_hz,
                     config.tls.enabled() ? "over TLS" : "in the clear");
}

}  // namespace

int check_start(const std::string& config_path, const std::string& slave) {
  app::CheckReport report;
  MasterConfig config;
  report.check("config", [&] {
    config = config::load_or_default<MasterConfig>(config_path);
    if (!slave.empty()) config.slave = slave;
    load_task(config);
    return "config: " + (config_path.empty() ? std::string("the built-in default") : config_path) +
           " and its task load";
  });
  if (report.failed()) return report.print("forcelink-master");
  report.check("slave", [&] {
    const std::string source = address_source("--slave", slave, config_path, "slave");
    const auto endpoint = resolve(parse_host_port(config.slave, source), source);
    return "slave: " + config.slave + " resolves to " + endpoint_text(endpoint) + " (not contacted)";
  });
  app::check_tls(report, config.tls, TlsSide::kClient);
  if (const auto* falcon = config.device.kind.params_if<falcon::FalconSettings>())
    report.check("device", [falcon] { return falcon_found(*falcon); });
  app::check_device_nodes(report, config::to_yaml(config));
  app::check_realtime_priority(report, config.realtime_priority, "realtime_priority");
  report.would_run(would_run(config));
  return report.print("forcelink-master");
}

}  // namespace forcelink::master
