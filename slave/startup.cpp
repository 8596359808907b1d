#include "slave/startup.hpp"

#include <unistd.h>

#include <pwd.h>

#include <boost/asio.hpp>
#include <fmt/format.h>

#include "common/app/startup_check.hpp"
#include "common/config/loader.hpp"
#include "common/config/printer.hpp"
#include "common/error.hpp"
#include "common/net/endpoint.hpp"

namespace forcelink::slave {

boost::asio::ip::tcp::endpoint listen_endpoint(const SlaveConfig& config, const StartOptions& start) {
  const std::string source = address_source("--listen", start.listen, start.config_path, "listen");
  const auto endpoint = resolve(parse_host_port(config.listen, source), source);
  if (endpoint.address().is_loopback()) return endpoint;
  if (!start.allow_remote)
    throw ConfigError(
        source + ": " + config.listen +
        " is not a loopback address; pass --allow-remote to accept masters from other machines");
  if (!config.tls.settings.enabled() && !start.insecure)
    throw ConfigError(source + ": " + config.listen +
                      ": other machines are served over TLS only: set tls.ca_file, tls.cert_file, "
                      "tls.key_file and tls.roles in the config (./scripts/certs makes them; "
                      "docs/SECURITY.md), or pass --insecure for a trusted network");
  return endpoint;
}

namespace {

/// Binds the port and lets it go again: taken by another process (a slave already running) or refused.
std::string bind_problem(const boost::asio::ip::tcp::endpoint& endpoint) {
  boost::asio::io_context io;
  boost::asio::ip::tcp::acceptor acceptor(io);
  boost::system::error_code ec;
  acceptor.open(endpoint.protocol(), ec);
  if (!ec) acceptor.set_option(boost::asio::ip::tcp::acceptor::reuse_address(true), ec);
  if (!ec) acceptor.bind(endpoint, ec);
  if (ec == boost::asio::error::address_in_use) return "the port is taken (is a slave already serving it?)";
  return ec ? ec.message() : "";
}

std::string user_name() {
  const passwd* pw = ::getpwuid(::geteuid());
  return pw ? pw->pw_name : "uid " + std::to_string(::geteuid());
}

void check_listening(app::CheckReport& report, const SlaveConfig& config, const StartOptions& start) {
  report.check("listen", [&] {
    const auto endpoint = listen_endpoint(config, start);
    if (const std::string problem = bind_problem(endpoint); !problem.empty())
      throw NetworkError(endpoint_text(endpoint) + ": " + problem);
    return "listen: " + endpoint_text(endpoint) + " resolves and its port is free" +
           (endpoint.address().is_loopback() ? " (this machine only)" : " (other machines)");
  });
}

std::string would_run(const SlaveConfig& config) {
  const std::string tls = config.tls.settings.enabled()
                              ? fmt::format("TLS with {} roles", config.tls.roles.size())
                              : std::string("in the clear");
  return fmt::format("forcelink-slave serving {} on {} at {} Hz, {}, sessions {}, as {}",
                     config.environment.model.name(), config.listen, config.rate_hz, tls,
                     config::name_of(config.sessions, kSessionsNames), user_name());
}

}  // namespace

int check_start(const StartOptions& start) {
  app::CheckReport report;
  SlaveConfig config;
  report.check("config", [&] {
    config = config::load_or_default<SlaveConfig>(start.config_path);
    if (!start.listen.empty()) config.listen = start.listen;
    return "config: " +
           (start.config_path.empty() ? std::string("the built-in default") : start.config_path) + " loads";
  });
  if (report.failed()) return report.print("forcelink-slave");
  check_listening(report, config, start);
  app::check_tls(report, config.tls.settings, TlsSide::kServer);
  app::check_device_nodes(report, config::to_yaml(config));
  app::check_realtime_priority(report, config.realtime_priority, "realtime_priority");
  report.would_run(would_run(config));
  return report.print("forcelink-slave");
}

}  // namespace forcelink::slave
