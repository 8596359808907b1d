// forcelink-view: a live 3-D view of a slave in the browser (docs/VIEW.md). It watches the slave as an
// observer — the loop neither waits for it nor hears from it — and serves the page and its data on one
// port, loopback by default.
#include <utility>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <boost/asio.hpp>

#include "common/app/cli.hpp"
#include "common/config/loader.hpp"
#include "common/error.hpp"
#include "common/net/endpoint.hpp"
#include "common/net/slave_watcher.hpp"
#include "common/version_info.hpp"
#include "slave/manipulator3.hpp"
#include "slave/slave_config.hpp"
#include "view/view_server.hpp"

using namespace forcelink;

int main(int argc, char** argv) {
  CLI::App app{
      "forcelink-view: a live 3-D view of a forcelink slave in the browser — the scalpel and skin with the "
      "cut,\n"
      "the 1-DOF arm and its wall, or the 3-DOF arm and where it touches — with the live measures and a "
      "strip\n"
      "of forces. It is an observer: it never slows or steers the loop. Open the address it prints.\n"
      "  forcelink-view --slave 127.0.0.1:7700 --task configs/tasks/scalpel-rectangle.yaml"};
  std::string slave = "127.0.0.1:7700", listen = "127.0.0.1:8080", task_path, web = FORCELINK_VIEW_WEB_DIR,
              three, log_level = "info";
  double rate_hz = 60.0;
  bool allow_remote = false;
  app.add_option("-s,--slave", slave, "HOST:PORT of the slave to watch")->capture_default_str();
  app.add_option("-l,--listen", listen, "HOST:PORT the page is served on")->capture_default_str();
  app.add_flag("--allow-remote", allow_remote, "serve the page to other machines (not only loopback)");
  app.add_option("-t,--task", task_path, "the task to draw (YAML, configs/tasks/): the path, or the targets");
  std::string slave_config;
  app.add_option("--slave-config", slave_config,
                 "the slave's config, to draw the 3-DOF arm's obstacles (the operator does not see them)");
  app.add_option("--rate", rate_hz, "updates a second to each view [Hz]")
      ->check(CLI::Range(1.0, 250.0))
      ->capture_default_str();
  std::string igtl;
  app.add_option("--igtl", igtl,
                 "HOST:PORT: also serve OpenIGTLink there (3D Slicer's OpenIGTLinkIF connects; 18944 is its "
                 "usual port): the tip as TRANSFORM, the forces as STRING");
  TlsSettings tls;
  app.add_option("--tls-ca", tls.ca_file, "TLS to the slave: the lab's CA (PEM; docs/SECURITY.md)");
  app.add_option("--tls-cert", tls.cert_file, "TLS: this observer's certificate (PEM)");
  app.add_option("--tls-key", tls.key_file, "TLS: its private key (PEM, mode 0600)");
  app.add_option("--tls-server-name", tls.server_name,
                 "TLS: the name the slave's certificate must carry (default: the --slave host)");
  app.add_option("--web", web, "the page's folder")->capture_default_str();
  app.add_option("--three", three, "three.js's build folder (default: WEB/node_modules/three/build)");
  app.add_option("--log-level", log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
  app.set_version_flag("--version", std::string("forcelink-view ") + kVersionString);
  CLI11_PARSE(app, argc, argv);

  return run_main("forcelink-view", [&] {
    setup_logging("view", log_level);
    view::ViewOptions options =
        view::serve_options(listen, "--listen", allow_remote, "--allow-remote", web, three);
    options.rate_hz = rate_hz;
    options.task = config::load_or_default<TaskConfig>(task_path);
    if (!igtl.empty()) {
      options.igtl_listen = resolve(parse_host_port(igtl, "--igtl"), "--igtl");
      if (!options.igtl_listen->address().is_loopback() && !allow_remote)
        throw ConfigError("--igtl " + igtl +
                          " is not a loopback address; pass --allow-remote to serve other machines");
    }
    if (!slave_config.empty()) {
      const auto s = config::load_file<slave::SlaveConfig>(slave_config);
      if (s.environment.model.name() == "manipulator3")
        options.obstacles = s.environment.model.params<slave::Manipulator3EnvParams>().obstacles;
    }
    const auto slave_host_port = parse_host_port(slave, "--slave");
    const auto slave_endpoint = resolve(slave_host_port, "--slave");
    auto slave_tls = make_tls_client(tls, slave_host_port.host);
    // Twice the view's rate from the slave, so each send has a fresh state even when the slave's loop runs
    // late (on a loaded machine the slave's 1 kHz becomes a few per cent less, and a 1:1 decimation would
    // leave some sends with nothing new).
    SlaveWatcher watcher(slave_endpoint, 2 * rate_hz, "forcelink-view", std::chrono::seconds(5),
                         std::move(slave_tls));
    view::WatcherSource source(watcher);
    boost::asio::io_context io;
    view::ViewServer server(io, options, source);
    boost::asio::signal_set signals(io, SIGINT, SIGTERM);
    signals.async_wait([&](const boost::system::error_code& ec, int) {
      if (!ec) server.stop();
      io.stop();
    });
    server.start();
    const std::string at = options.listen.address().to_string() + ":" + std::to_string(server.port());
    spdlog::info("watching {} ({}) at {} Hz: open http://{}/ (Foxglove: ws://{}/)", slave,
                 watcher.welcome().environment_name, rate_hz, at, at);
    if (server.igtl_port())
      spdlog::info("OpenIGTLink: connect to {}:{} (TRANSFORM forcelink_tip, STRING forcelink_forces)",
                   options.igtl_listen->address().to_string(), server.igtl_port());
    io.run();
    return 0;
  });
}
