// forcelink-master: reads a haptic device, sends force demands to forcelink-slave, renders its forces.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "common/app/cli.hpp"
#include "common/app/parse_command_line.hpp"
#include "common/app/source_dir.hpp"
#include "common/config/loader.hpp"
#include "common/config/printer.hpp"
#include "common/net/endpoint.hpp"
#include "common/net/handshake.hpp"
#include "common/rt/clock.hpp"
#include "common/version_info.hpp"
#include "daq/comedi_board.hpp"
#include "master/devices/analog/analog_arm_kind.hpp"
#include "master/devices/falcon/falcon_kind.hpp"
#include "master/devices/falcon/ftdi_link.hpp"
#include "master/link/realtime_client.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "master/startup_check.hpp"
#include "master/stop_signals.hpp"
#include "master/trial/master_config.hpp"
#include "master/trial/realtime_trial.hpp"
#include "master/trial/recorder.hpp"
#include "view/view_thread.hpp"

using namespace forcelink;
using namespace forcelink::master;

namespace {

/// The operator's screen (--view): the master's own ticks, served from when the slave's Welcome is known
/// until the trial is over.
struct Screen {
  std::optional<view::ViewOptions> options;  // none: no --view
  LiveRows* rows = nullptr;
  std::unique_ptr<view::MasterSource> source;
  std::unique_ptr<view::ViewThread> thread;

  void open(const protocol::Welcome& welcome) {
    if (!options) return;
    source = std::make_unique<view::MasterSource>(*rows, welcome);
    thread = std::make_unique<view::ViewThread>(*options, *source);
    const std::string at = options->listen.address().to_string() + ":" + std::to_string(thread->port());
    spdlog::info("the operator's view: open http://{}/ (Foxglove: ws://{}/)", at, at);
  }
};

void log_trial(const char* mode, const TrialParts& parts, const MasterConfig& config,
               const protocol::Welcome& welcome) {
  spdlog::info("{} trial: {} with {} against {} at {} Hz", mode, parts.rig.device->name(),
               config::name_of(config.mapping.kind, kMappingNames), welcome.environment_name, config.rate_hz);
}

/// The lockstep link, once the slave takes it: a refusal for now (server full, controller busy) is tried
/// again with backoff until busy_retry_s has passed, then thrown.
std::unique_ptr<TcpLockstepLink> connect_lockstep(const boost::asio::ip::tcp::endpoint& endpoint,
                                                  const MasterConfig& config, const TlsClient* tls,
                                                  const std::atomic<bool>& stop) {
  const std::uint64_t start_ns = monotonic_ns();
  double backoff_s = 0.05;
  for (;;) {
    try {
      return std::make_unique<TcpLockstepLink>(endpoint, config.rate_hz, config.name,
                                               std::chrono::milliseconds(2000), tls);
    } catch (const BusyError& e) {
      const double waited_s = static_cast<double>(monotonic_ns() - start_ns) * 1e-9;
      if (waited_s >= config.busy_retry_s || stop.load())
        throw BusyError(config.busy_retry_s > 0 ? fmt::format("{} (still, after {:g} s of retries: busy_retry_s)",
                                                              e.what(), config.busy_retry_s)
                                                : std::string(e.what()));
      spdlog::warn("{}; trying again (for up to {:g} s in all: busy_retry_s)", e.what(), config.busy_retry_s);
      sleep_until_ns(monotonic_ns() + saturating_u64(backoff_s * 1e9));
      backoff_s = std::min(backoff_s * 2.0, config.reconnect_max_s);
    }
  }
}

TrialSummary lockstep_trial(const boost::asio::ip::tcp::endpoint& endpoint, const MasterConfig& config,
                            ConfiguredDevicePtr device, const TlsClient* tls, const TrialOptions& options,
                            Screen& screen) {
  const auto connected = connect_lockstep(endpoint, config, tls, *options.stop);
  TcpLockstepLink& link = *connected;
  screen.open(link.welcome());
  TrialParts parts = make_trial_parts(config, std::move(device), link.welcome(), options.dt);
  log_trial("lockstep", parts, config, link.welcome());
  TrialSummary summary = run_lockstep(link, parts, options);
  link.close(summary.ended_by);
  return summary;
}

/// Empty when a signal came before the slave answered (no trial, not even one tick of control).
std::optional<TrialSummary> realtime_trial(const boost::asio::ip::tcp::endpoint& endpoint,
                                           const MasterConfig& config, ConfiguredDevicePtr device,
                                           std::shared_ptr<const TlsClient> tls, const TrialOptions& options,
                                           Screen& screen) {
  const std::atomic<bool>& stop = *options.stop;
  RealtimeClient client(endpoint, config.name, config.rate_hz, config.reconnect_max_s, std::move(tls),
                        config.deadband);
  client.set_busy_retry(config.busy_retry_s);
  client.start();
  // Wait for the Welcome in short slices, so that a signal meanwhile ends the master at once; a busy slave is
  // retried for busy_retry_s on top.
  const bool connected = client.wait_connected(
      std::chrono::milliseconds(5000 + static_cast<std::int64_t>(config.busy_retry_s * 1e3)), &stop);
  if (stop.load()) {
    client.stop("signal before the trial started");
    return std::nullopt;
  }
  if (!connected) throw NetworkError(client.error());
  screen.open(client.welcome());
  TrialParts parts =
      make_trial_parts(config, std::move(device), client.welcome(), options.dt, /*realtime=*/true);
  log_trial("real-time", parts, config, client.welcome());
  TrialSummary summary =
      run_realtime(client, parts, options,
                   {config.rate_hz, config.watchdog_ms, config.realtime_priority, config.loop_phase});
  if (config.realtime_priority > 0 && !summary.priority_applied)
    spdlog::warn(
        "realtime_priority {}: SCHED_FIFO was refused (needs root or CAP_SYS_NICE); ran at normal "
        "priority",
        config.realtime_priority);
  client.stop(summary.ended_by);
  if (summary.missed_ticks * 100 > summary.ticks + summary.missed_ticks)
    spdlog::warn("rate_hz {} could not be kept: {} of {} deadlines missed (the loop was late)",
                 config.rate_hz, summary.missed_ticks, summary.ticks + summary.missed_ticks);
  return summary;
}

/// What --list-devices prints: each Falcon on the bus and each DAQ board, and why one cannot be opened.
int list_devices() {
  const auto falcons = falcon::list_falcons();
  if (falcons.empty()) {
    std::printf("no Novint Falcon (USB 0403:cb48) found: is it plugged in and powered?\n");
  } else {
    std::printf("Novint Falcons (device.kind: falcon; choose one with device_index or serial):\n");
    for (const auto& f : falcons)
      std::printf("  %d  usb %s  %s  serial %s  %s\n", f.index, f.path.c_str(), f.node.c_str(),
                  f.serial.empty() ? "?" : f.serial.c_str(), f.problem.empty() ? "ok" : f.problem.c_str());
  }
  std::printf("DAQ boards (device.kind: analog_arm; forcelink-daq reads and calibrates them):\n");
  for (const auto& line : daq::ComediBoard::describe_all()) std::printf("  %s\n", line.c_str());
  return 0;
}

/// What the command line says, as CLI11 fills it in.
struct CommandLine {
  std::string config_path, slave, record, view_at, log_level = "info";
  double duration_s = 0.0;  ///< --duration [s]; 0: the task's own limit
  std::optional<double> busy_retry_s;  ///< --busy-retry [s]: overrides the config's busy_retry_s
  bool lockstep = false, print_config = false, list = false, view_remote = false, check = false;
};

/// A number of seconds from 0 to `max` (`max_text` as the message says it): NaN and infinities refused.
CLI::Validator seconds_up_to(double max, const std::string& max_text) {
  return CLI::Validator(
      [max, max_text](const std::string& s) {
        const double v = std::strtod(s.c_str(), nullptr);
        return std::isfinite(v) && v >= 0 && v <= max ? std::string()
                                                      : "must be a number of seconds, 0 to " + max_text;
      },
      "SECONDS");
}

void add_options(CLI::App& app, CommandLine& cli) {
  app.add_option("-c,--config", cli.config_path,
                 "YAML configuration (default: scripted operator, scalpel task, velocity-force)");
  app.add_option("-s,--slave", cli.slave,
                 "HOST:PORT of forcelink-slave (default 127.0.0.1:7700, or the config's 'slave')");
  app.add_flag("--lockstep", cli.lockstep,
               "one demand, one answer, as fast as the link allows (replays, studies)");
  app.add_option("-r,--record", cli.record, "write one CSV row per tick to this file");
  app.add_option("-d,--duration", cli.duration_s,
                 "stop after this many seconds of wall time (0: the task's own limit; at most 1e6)")
      ->check(seconds_up_to(1e6, "1e6"));
  app.add_option("--busy-retry", cli.busy_retry_s,
                 "a slave that refuses with 'server full' or 'controller busy' is tried again, with backoff, "
                 "for this many seconds before the master gives up and exits 1 (default: the config's "
                 "busy_retry_s, 5; 0: at once)")
      ->check(seconds_up_to(3600, "3600"));
  app.add_option("--view", cli.view_at,
                 "HOST:PORT: serve the operator's live view of the trial there (a browser, or Foxglove)");
  app.add_flag("--view-allow-remote", cli.view_remote, "let other machines open --view (not only loopback)");
  app.add_flag("--check", cli.check,
               "check the config, its task, its certificates and the device (without taking it) as a trial "
               "would start with them, print what would run, and exit (0: it would start; 2: not)");
  app.add_flag("--print-config", cli.print_config, "print the effective configuration as YAML and exit");
  app.add_flag("--list-devices", cli.list,
               "list the devices plugged in (Falcons over USB, DAQ boards at /dev/comedi*) and exit");
  app.add_option("--log-level", cli.log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
  app.set_version_flag("--version", std::string("forcelink-master ") + kVersionString);
  app.footer("Devices (the config's device.kind):\n" + DeviceKinds::registry().help());
}

/// Where the slave is and how it is reached (TLS, or none).
struct SlaveAddress {
  boost::asio::ip::tcp::endpoint endpoint;
  std::shared_ptr<const TlsClient> tls;  // null: in the clear
};

SlaveAddress slave_address(const MasterConfig& config, const CommandLine& cli) {
  const std::string source = address_source("--slave", cli.slave, cli.config_path, "slave");
  const auto host_port = parse_host_port(config.slave, source);
  SlaveAddress slave{resolve(host_port, source), make_tls_client(config.tls, host_port.host)};
  if (!slave.tls && !slave.endpoint.address().is_loopback())
    spdlog::warn("the slave at {} is reached IN THE CLEAR: set tls: in this config (docs/SECURITY.md)",
                 config.slave);
  return slave;
}

/// The config's task; a task file that does not load is named by the config's line and key too (the loader
/// has checked that it is a readable file), before any connection.
TaskConfig task_of(const MasterConfig& config, const std::string& config_path) {
  try {
    return load_task(config);
  } catch (const ConfigError& e) {
    if (config_path.empty()) throw;
    throw ConfigError(config::key_location(config_path, "task_file") + ": the task it names does not load: " +
                      e.what());
  }
}

/// The trial's options but its sink, which the recorder and the screen decide.
TrialOptions trial_options(const MasterConfig& config, const CommandLine& cli, const TaskConfig& task,
                           const StopSignals& signals) {
  if (config.delay.any() && !cli.lockstep)
    throw ConfigError(
        "delay: emulates the link in lockstep only (--lockstep); in real time, delay the network itself");
  TrialOptions options;
  options.delay = config.delay;
  options.deadband = config.deadband;
  options.dt = static_cast<double>(period_ns_of(config.rate_hz)) * 1e-9;
  options.max_duration_s = cli.duration_s > 0 ? cli.duration_s : task.max_duration_s;
  options.stop = &signals.stop();
  return options;
}

/// Prints the trial's line and says how the master exits: 1 when the recording or the device failed.
int finish(const std::optional<TrialSummary>& summary, Recorder* recorder) {
  if (!summary) {
    std::printf("trial: signal before the trial started\n");
    return 0;
  }
  if (recorder) recorder->close(summary->ended_by);
  std::printf("%s\n", summary->line().c_str());
  if (recorder && recorder->failed()) return static_cast<int>(ExitCode::kFailure);
  const ExitCode code = exit_code(summary->end_reason);
  if (code != ExitCode::kSuccess)
    std::fprintf(stderr, "forcelink-master: error: %s\n", summary->ended_by.c_str());
  return static_cast<int>(code);
}

int run(const CommandLine& cli) {
  // First: a signal while the config loads (slow on a loaded host) must end the master cleanly, not by the
  // default action; the flag it sets is seen before any trial starts.
  const StopSignals signals;
  if (cli.list) return list_devices();
  if (cli.check) return check_start(cli.config_path, cli.slave);
  auto config = config::load_or_default<MasterConfig>(cli.config_path);
  if (!cli.slave.empty()) config.slave = cli.slave;
  if (cli.busy_retry_s) config.busy_retry_s = *cli.busy_retry_s;
  if (cli.print_config) {
    std::fputs(config::to_yaml(config).c_str(), stdout);
    return 0;
  }
  setup_logging("master", cli.log_level);
  // The device is configured before any network step (even the slave's name resolved), so that a missing
  // file or device is what the user is told, not a refused connection; it is activated after the Welcome.
  ConfiguredDevicePtr device = configure_device(config);
  const SlaveAddress slave = slave_address(config, cli);
  const TaskConfig task = task_of(config, cli.config_path);

  TrialOptions options = trial_options(config, cli, task, signals);
  std::unique_ptr<Recorder> recorder;
  if (!cli.record.empty()) recorder = std::make_unique<Recorder>(cli.record, !cli.lockstep);
  options.sink = recorder.get();
  Screen screen;
  LiveRows live(recorder.get());  // with --view, the rows go to the screen and on to the recorder
  if (!cli.view_at.empty()) {
    screen.options = view::serve_options(cli.view_at, "--view", cli.view_remote, "--view-allow-remote",
                                         app::shared_path("view/web", "web"));
    screen.options->task = task;
    screen.rows = &live;
    options.sink = &live;
  }

  std::optional<TrialSummary> summary;
  if (cli.lockstep)
    summary = lockstep_trial(slave.endpoint, config, std::move(device), slave.tls.get(), options, screen);
  else
    summary = realtime_trial(slave.endpoint, config, std::move(device), slave.tls, options, screen);
  return finish(summary, recorder.get());
}

}  // namespace

int main(int argc, char** argv) {
  // The hardware this program drives: the kinds' code is linked in (docs/ARCHITECTURE.md, "Rooms").
  forcelink::master::provide_falcon_kind();
  forcelink::master::provide_analog_arm_kind();
  CLI::App app{
      "forcelink-master: the operator's side of a bilateral teleoperation link. It reads a haptic\n"
      "device (by default a scripted operator on the scalpel task), turns the handle's motion into a\n"
      "force demand (velocity-force by default), sends it to forcelink-slave and renders the returned\n"
      "forces. A trial ends when the device's script is over, after --duration, or on SIGINT/SIGTERM."};
  CommandLine cli;
  add_options(app, cli);
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  return run_main("forcelink-master", [&] { return run(cli); });
}
