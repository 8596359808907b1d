// forcelink-slave: integrates the remote side's dynamics and serves them to masters over TCP.
#include <csignal>
#include <cstdio>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "common/app/cli.hpp"
#include "common/app/parse_command_line.hpp"
#include "common/app/service_notify.hpp"
#include "common/config/loader.hpp"
#include "common/config/printer.hpp"
#include "common/version_info.hpp"
#include "protocol/self_check.hpp"
#include "slave/analog/analog_arm_kind.hpp"
#include "slave/server.hpp"
#include "slave/startup.hpp"

using namespace forcelink;

namespace {
const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGHUP:
      return "SIGHUP";
    case SIGQUIT:
      return "SIGQUIT";
    default:
      return "SIGTERM";
  }
}

/// Every signal of the set ends the slave cleanly but SIGTSTP, which makes the hardware safe (0 V, the
/// amplifier disabled), stops the process, and on SIGCONT enables it again and waits for the next signal.
void serve_signals(boost::asio::signal_set& signals, slave::Server& server) {
  signals.async_wait([&signals, &server](const boost::system::error_code& ec, int sig) {
    if (ec) return;
    if (sig != SIGTSTP) {
      app::notify_stopping();
      return server.stop(signal_name(sig));
    }
    server.suspend();
    spdlog::warn("SIGTSTP: the outputs at 0 V and the amplifier disabled; stopping until SIGCONT");
    ::raise(SIGSTOP);
    spdlog::info("SIGCONT: the amplifier enabled again, at 0 V until a fresh demand");
    server.resume();
    serve_signals(signals, server);
  });
}
}  // namespace

int main(int argc, char** argv) {
  // The hardware this program drives: the kind's code is linked in (docs/ARCHITECTURE.md, "Rooms").
  forcelink::slave::provide_analog_arm_kind();
  CLI::App app{
      "forcelink-slave: the remote side of a bilateral teleoperation link. It integrates the slave's\n"
      "dynamics (a scalpel against skin, or a 1-DOF arm against a wall) and serves them over TCP to one\n"
      "controller (real time or lockstep) and any number of observers."};
  slave::StartOptions start;
  std::string log_level = "info";
  bool print_config = false, self_check = false, check = false;
  app.add_option("-c,--config", start.config_path,
                 "YAML configuration (default: the built-in scalpel/skin slave)");
  app.add_option("-l,--listen", start.listen,
                 "HOST:PORT to listen on (default 127.0.0.1:7700, or the config's 'listen')");
  app.add_flag("--allow-remote", start.allow_remote,
               "allow a non-loopback --listen address (needs the config's tls: section, or --insecure)");
  app.add_flag("--insecure", start.insecure,
               "with --allow-remote: serve other machines in the clear, unauthenticated (a trusted network "
               "only; docs/SECURITY.md)");
  app.add_flag("--check", check,
               "check the config, its certificates, the board's device nodes and the real-time limits as the "
               "slave would start with them, print what would run, and exit (0: it would start; 2: not)");
  app.add_flag("--print-config", print_config, "print the effective configuration as YAML and exit");
  app.add_flag("--self-check", self_check, "run the protocol self-check and exit");
  app.add_option("--log-level", log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
  app.set_version_flag("--version", std::string("forcelink-slave ") + kVersionString);
  app.footer("Environments (the config's environment.model):\n" + slave::EnvironmentKinds::registry().help());
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;

  return run_main("forcelink-slave", [&] {
    if (self_check) {
      bool ok = true;
      for (const auto& line : protocol::self_check()) {
        std::printf("%s %s\n", line.passed ? "ok  " : "FAIL", line.what.c_str());
        ok = ok && line.passed;
      }
      return ok ? 0 : 1;
    }
    if (check) return slave::check_start(start);
    auto config = config::load_or_default<slave::SlaveConfig>(start.config_path);
    if (!start.listen.empty()) config.listen = start.listen;
    if (print_config) {
      std::fputs(config::to_yaml(config).c_str(), stdout);
      return 0;
    }
    setup_logging("slave", log_level);
    const auto endpoint = slave::listen_endpoint(config, start);
    if (!endpoint.address().is_loopback() && !config.tls.settings.enabled())
      spdlog::warn(
          "--insecure: listening on {} IN THE CLEAR: anyone who reaches this port can move the slave; "
          "nothing is authenticated or encrypted",
          config.listen);
    boost::asio::io_context io;
    // Before the server opens its port: whoever sees the port accept and sends a signal must get the clean
    // shutdown (zero demand, 0 V on a board, the amplifier disabled), not the default action that would leave
    // the last torque on the converter: SIGHUP (an ssh session dropped) and SIGQUIT (Ctrl-\) as SIGINT and
    // SIGTERM. SIGTSTP (Ctrl-Z) makes the board safe, stops, and resumes at 0 V on SIGCONT.
    boost::asio::signal_set signals(io, SIGINT, SIGTERM, SIGHUP);
    for (int sig : {SIGQUIT, SIGTSTP}) signals.add(sig);
    slave::Server server(io, config, endpoint);
    serve_signals(signals, server);
    server.start();
    const std::string serving = fmt::format("serving {} on {}:{} at {} Hz", config.environment.model.name(),
                                            endpoint.address().to_string(), server.port(), config.rate_hz);
    spdlog::info("{} (watchdog {} ms, sessions {})", serving, config.watchdog_ms,
                 config::name_of(config.sessions, slave::kSessionsNames));
    app::notify_ready(serving);  // a unit of Type=notify: `systemctl start` returns now, the port open
    io.run();
    spdlog::info("stopped");
    return 0;
  });
}
