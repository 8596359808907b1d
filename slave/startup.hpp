#pragma once
// How forcelink-slave starts from its command line: where it listens and whether it may (the same rules for
// the daemon and for --check, which a unit's ExecStartPre runs), and the check itself.
#include <string>

#include <boost/asio/ip/tcp.hpp>

#include "slave/slave_config.hpp"

namespace forcelink::slave {

/// What the command line says about the start, beside the config.
struct StartOptions {
  std::string config_path;  ///< empty: the built-in scalpel/skin slave
  std::string listen;       ///< --listen; empty: the config's
  bool allow_remote = false;
  bool insecure = false;
};

/// The endpoint `config.listen` resolves to, or a ConfigError naming where the address came from: a
/// non-loopback address without --allow-remote, or other machines served in the clear without --insecure.
boost::asio::ip::tcp::endpoint listen_endpoint(const SlaveConfig& config, const StartOptions& start);

/// --check: loads the config and checks it as the daemon would start it (the listening address and that its
/// port is free, TLS, the board's device nodes, SCHED_FIFO), prints each finding and what would run.
/// Returns 0 when it would start, 2 when not.
int check_start(const StartOptions& start);

}  // namespace forcelink::slave
