#pragma once
#include <string>

#include <boost/asio/ip/tcp.hpp>

#include "common/config/host_port.hpp"

namespace forcelink {

/// "ADDRESS:PORT", as logs and errors name a peer or a listening socket.
std::string endpoint_text(const boost::asio::ip::tcp::endpoint& endpoint);

/// The source a server's per-address budgets (admission, request rates, cool-downs) and its peer log lines
/// group a peer under: an IPv4 address as it is (an IPv4-mapped IPv6 one as its IPv4), an IPv6 address as
/// its /64 ("2001:db8:1:2::/64"), since one subscriber or host holds a whole /64 and a per-address budget
/// would give it 2^64 budgets (loopback and link-local ones stay whole: every host of a LAN is in fe80::/64);
/// "?" when the socket has no peer (already closed).
std::string source_block(const boost::asio::ip::address& address);
std::string source_block(const boost::asio::ip::tcp::socket& socket);

/// Resolves to one TCP endpoint (numeric addresses or names such as "localhost").
boost::asio::ip::tcp::endpoint resolve(const HostPort& hp, const std::string& what);

}  // namespace forcelink
