// forcelink-link: the network between a master and a slave, emulated in wall-clock time (docs/DELAY.md).
#include <csignal>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <boost/asio.hpp>

#include "common/app/cli.hpp"
#include "common/app/parse_command_line.hpp"
#include "common/config/loader.hpp"
#include "common/error.hpp"
#include "common/net/endpoint.hpp"
#include "common/version_info.hpp"
#include "link/link_proxy.hpp"

using namespace forcelink;

int main(int argc, char** argv) {
  CLI::App app{
      "forcelink-link: a TCP proxy that puts a real network's delay, jitter, bandwidth, stalls and outages\n"
      "between forcelink-master and forcelink-slave, in wall-clock time (lockstep trials use the config's\n"
      "delay: instead). Point the master at --listen; the proxy connects each master to --upstream.\n"
      "  forcelink-link --upstream 127.0.0.1:7700 --listen 127.0.0.1:7701 --delay-ms 50 --jitter-ms 5\n"
      "A timeline (YAML, --timeline) holds bytes, resets connections or changes the delay at given times:\n"
      "  events: [{at_s: 5, kind: hold, for_s: 2}, {at_s: 12, kind: reset}, {at_s: 20, kind: delay, "
      "delay_ms: 100}]"};
  std::string listen = "127.0.0.1:7701", upstream = "127.0.0.1:7700", timeline, log_level = "info";
  double delay_ms = -1, forward_ms = -1, backward_ms = -1, jitter_ms = -1, kbps = -1;
  int seed = -1;
  bool allow_remote = false;
  app.add_option("-l,--listen", listen, "HOST:PORT the masters connect to")->capture_default_str();
  app.add_option("-u,--upstream", upstream, "HOST:PORT of the slave")->capture_default_str();
  app.add_option("--delay-ms", delay_ms, "one-way delay, both ways [ms]")->check(CLI::Range(0.0, 1e6));
  app.add_option("--forward-delay-ms", forward_ms, "master to slave delay [ms]")->check(CLI::Range(0.0, 1e6));
  app.add_option("--backward-delay-ms", backward_ms, "slave to master delay [ms]")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--jitter-ms", jitter_ms, "up to this much more for each chunk, each way [ms]")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--bandwidth-kbps", kbps, "cap each way [kbit/s] (0: none)")->check(CLI::Range(0.0, 1e9));
  app.add_option("--seed", seed, "seed of the jitter")->check(CLI::Range(0, 2147483647));
  app.add_option("-t,--timeline", timeline, "YAML: the link's settings and its events (flags override them)");
  app.add_flag("--allow-remote", allow_remote, "listen on an address other machines reach");
  app.add_option("--log-level", log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
  app.set_version_flag("--version", std::string("forcelink-link ") + kVersionString);
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;

  return run_main("forcelink-link", [&] {
    setup_logging("link", log_level);
    auto config = config::load_or_default<link::LinkConfig>(timeline);
    if (delay_ms >= 0) config.forward_delay_ms = config.backward_delay_ms = delay_ms;
    if (forward_ms >= 0) config.forward_delay_ms = forward_ms;
    if (backward_ms >= 0) config.backward_delay_ms = backward_ms;
    if (jitter_ms >= 0) config.jitter_ms = jitter_ms;
    if (kbps >= 0) config.bandwidth_kbps = kbps;
    if (seed >= 0) config.seed = seed;
    const auto listen_at = resolve(parse_host_port(listen, "--listen"), "--listen");
    if (!listen_at.address().is_loopback() && !allow_remote)
      throw ConfigError("--listen " + listen + " is not a loopback address; pass --allow-remote");
    const auto upstream_at = resolve(parse_host_port(upstream, "--upstream"), "--upstream");
    boost::asio::io_context io;
    std::unique_ptr<link::LinkProxy> proxy;
    boost::asio::signal_set signals(io, SIGINT, SIGTERM);  // before the port opens, as in forcelink-slave
    try {
      proxy = std::make_unique<link::LinkProxy>(io, listen_at, upstream_at, config);
    } catch (const boost::system::system_error& e) {
      throw NetworkError("cannot listen on " + listen + ": " + e.code().message());
    }
    signals.async_wait([&](const boost::system::error_code& ec, int) {
      if (!ec) proxy->stop();
      io.stop();
    });
    proxy->start();
    spdlog::info(
        "link: {} -> {}, delay {} ms forward and {} ms backward, jitter {} ms, bandwidth {}, {} events",
        listen, upstream, config.forward_delay_ms, config.backward_delay_ms, config.jitter_ms,
        config.bandwidth_kbps > 0 ? std::to_string(config.bandwidth_kbps) + " kbit/s" : "uncapped",
        config.events.size());
    io.run();
    spdlog::info("link: stopped after {} bytes forward, {} backward", proxy->bytes[0], proxy->bytes[1]);
    return 0;
  });
}
