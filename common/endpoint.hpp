#pragma once
#include <cstdint>
#include <string>

#include <boost/asio/ip/tcp.hpp>

namespace forcelink {

struct HostPort {
  std::string host;
  std::uint16_t port = 0;
};

/// "HOST:PORT" or "[v6]:PORT" → parts. Throws ConfigError naming `what` (e.g. "--listen") on a bad value.
HostPort parse_host_port(const std::string& text, const std::string& what);

/// Resolves to one TCP endpoint (numeric addresses or names such as "localhost").
boost::asio::ip::tcp::endpoint resolve(const HostPort& hp, const std::string& what);

}  // namespace forcelink
