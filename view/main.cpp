// forcelink-view: a live 3-D view of a slave in the browser (docs/VIEW.md). It watches the slave as an
// observer — the loop neither waits for it nor hears from it — and serves the page and its data on one
// port, loopback by default.
#include <string>
#include <utility>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <boost/asio.hpp>

#include "common/app/cli.hpp"
#include "common/app/parse_command_line.hpp"
#include "common/app/service_notify.hpp"
#include "common/app/source_dir.hpp"
#include "common/config/loader.hpp"
#include "common/error.hpp"
#include "common/net/endpoint.hpp"
#include "common/net/slave_watcher.hpp"
#include "common/version_info.hpp"
#include "slave/slave_config.hpp"
#include "view/view_server.hpp"

using namespace forcelink;

namespace {

/// What the command line says, as CLI11 fills it in.
struct CommandLine {
  std::string slave = "127.0.0.1:7700", listen = "127.0.0.1:8080", task_path,
              web = app::shared_path("view/web", "web"), three, log_level = "info", slave_config, igtl;
  double rate_hz = 60.0;  ///< --rate: updates a second to each view [Hz]
  bool allow_remote = false;
  TlsSettings tls;  ///< to the slave
};

void add_options(CLI::App& app, CommandLine& cli) {
  app.add_option("-s,--slave", cli.slave, "HOST:PORT of the slave to watch")->capture_default_str();
  app.add_option("-l,--listen", cli.listen, "HOST:PORT the page is served on")->capture_default_str();
  app.add_flag("--allow-remote", cli.allow_remote, "serve the page to other machines (not only loopback)");
  app.add_option("-t,--task", cli.task_path,
                 "the task to draw (YAML, configs/tasks/): the path, or the targets");
  app.add_option("--slave-config", cli.slave_config,
                 "the slave's config, to draw the 3-DOF arm's obstacles (the operator does not see them)");
  app.add_option("--rate", cli.rate_hz, "updates a second to each view [Hz]")
      ->check(CLI::Range(1.0, 250.0))
      ->capture_default_str();
  app.add_option("--igtl", cli.igtl,
                 "HOST:PORT: also serve OpenIGTLink there (3D Slicer's OpenIGTLinkIF connects; 18944 is its "
                 "usual port): the tip as TRANSFORM, the forces as STRING");
  app.add_option("--tls-ca", cli.tls.ca_file, "TLS to the slave: the lab's CA (PEM; docs/SECURITY.md)");
  app.add_option("--tls-cert", cli.tls.cert_file, "TLS: this observer's certificate (PEM)");
  app.add_option("--tls-key", cli.tls.key_file, "TLS: its private key (PEM, mode 0600)");
  app.add_option("--tls-server-name", cli.tls.server_name,
                 "TLS: the name the slave's certificate must carry (default: the --slave host)");
  app.add_option("--web", cli.web,
                 "the page's folder (default: PREFIX/share/forcelink/web when installed, else the checkout's "
                 "view/web)");
  app.add_option("--three", cli.three,
                 "three.js's build folder (default: WEB/three when there, as installed; else "
                 "WEB/node_modules/three/build)");
  app.add_option("--log-level", cli.log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
  app.set_version_flag("--version", std::string("forcelink-view ") + kVersionString);
}

/// What the page is served with: where, at what rate, the task, the OpenIGTLink port, the obstacles.
view::ViewOptions view_options(const CommandLine& cli) {
  view::ViewOptions options =
      view::serve_options(cli.listen, "--listen", cli.allow_remote, "--allow-remote", cli.web, cli.three);
  options.rate_hz = cli.rate_hz;
  options.task = config::load_or_default<TaskConfig>(cli.task_path);
  if (!cli.igtl.empty()) {
    options.igtl_listen = resolve(parse_host_port(cli.igtl, "--igtl"), "--igtl");
    if (!options.igtl_listen->address().is_loopback() && !cli.allow_remote)
      throw ConfigError("--igtl " + cli.igtl +
                        " is not a loopback address; pass --allow-remote to serve other machines");
  }
  if (!cli.slave_config.empty())
    options.obstacles = config::load_file<slave::SlaveConfig>(cli.slave_config).environment.model.obstacles();
  return options;
}

int run(const CommandLine& cli) {
  setup_logging("view", cli.log_level);
  const view::ViewOptions options = view_options(cli);
  const auto slave_host_port = parse_host_port(cli.slave, "--slave");
  const auto slave_endpoint = resolve(slave_host_port, "--slave");
  auto slave_tls = make_tls_client(cli.tls, slave_host_port.host);
  // Twice the view's rate from the slave, so each send has a fresh state even when the slave's loop runs
  // late (on a loaded machine the slave's 1 kHz becomes a few per cent less, and a 1:1 decimation would
  // leave some sends with nothing new).
  SlaveWatcher watcher(slave_endpoint, 2 * cli.rate_hz, "forcelink-view", std::chrono::seconds(5),
                       std::move(slave_tls));
  view::WatcherSource source(watcher);
  boost::asio::io_context io;
  // Before the server opens its ports, as in forcelink-slave: a SIGTERM from whoever saw a port accept must
  // get the clean shutdown, not the default action (until async_wait, Asio queues it).
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  view::ViewServer server(io, options, source);
  signals.async_wait([&](const boost::system::error_code& ec, int) {
    if (ec) return io.stop();
    app::notify_stopping();
    server.stop();
    io.stop();
  });
  server.start();
  const std::string at = options.listen.address().to_string() + ":" + std::to_string(server.port());
  spdlog::info("watching {} ({}) at {} Hz: open http://{}/ (Foxglove: ws://{}/)", cli.slave,
               watcher.welcome().environment_name, cli.rate_hz, at, at);
  app::notify_ready("serving http://" + at + "/ of " + cli.slave);  // Type=notify: the page is up
  if (server.igtl_port())
    spdlog::info("OpenIGTLink: connect to {}:{} (TRANSFORM forcelink_tip, STRING forcelink_forces)",
                 options.igtl_listen->address().to_string(), server.igtl_port());
  io.run();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "forcelink-view: a live 3-D view of a forcelink slave in the browser — the scalpel and skin with the "
      "cut,\n"
      "the 1-DOF arm and its wall, or the 3-DOF arm and where it touches — with the live measures and a "
      "strip\n"
      "of forces. It is an observer: it never slows or steers the loop. Open the address it prints.\n"
      "  forcelink-view --slave 127.0.0.1:7700 --task configs/tasks/scalpel-rectangle.yaml"};
  CommandLine cli;
  add_options(app, cli);
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  return run_main("forcelink-view", [&] { return run(cli); });
}
