#pragma once
#include <string>

#include <boost/asio/ip/tcp.hpp>

#include "common/config/host_port.hpp"

namespace forcelink {

/// "ADDRESS:PORT", as logs and errors name a peer or a listening socket.
std::string endpoint_text(const boost::asio::ip::tcp::endpoint& endpoint);

/// Resolves to one TCP endpoint (numeric addresses or names such as "localhost").
boost::asio::ip::tcp::endpoint resolve(const HostPort& hp, const std::string& what);

}  // namespace forcelink
