#include "common/net/endpoint.hpp"

#include <algorithm>

#include <boost/asio/io_context.hpp>

#include "common/error.hpp"

namespace forcelink {

std::string endpoint_text(const boost::asio::ip::tcp::endpoint& endpoint) {
  return endpoint.address().to_string() + ":" + std::to_string(endpoint.port());
}

std::string source_block(const boost::asio::ip::address& address) {
  if (address.is_v4()) return address.to_string();
  const boost::asio::ip::address_v6 v6 = address.to_v6();
  if (v6.is_v4_mapped()) return boost::asio::ip::make_address_v4(boost::asio::ip::v4_mapped, v6).to_string();
  if (v6.is_loopback() || v6.is_link_local()) return v6.to_string();  // one host; every LAN host's fe80::/64
  boost::asio::ip::address_v6::bytes_type b = v6.to_bytes();
  std::fill(b.begin() + 8, b.end(), 0);  // the interface half
  return boost::asio::ip::address_v6(b).to_string() + "/64";
}

std::string source_block(const boost::asio::ip::tcp::socket& socket) {
  boost::system::error_code ec;
  const auto remote = socket.remote_endpoint(ec);
  return ec ? std::string("?") : source_block(remote.address());
}

boost::asio::ip::tcp::endpoint resolve(const HostPort& hp, const std::string& what) {
  boost::system::error_code ec;
  const auto addr = boost::asio::ip::make_address(hp.host, ec);
  if (!ec) return {addr, hp.port};
  boost::asio::io_context io;
  boost::asio::ip::tcp::resolver resolver(io);
  const auto results = resolver.resolve(hp.host, std::to_string(hp.port), ec);
  if (ec || results.empty())
    throw ConfigError(what + ": cannot resolve host '" + hp.host + "': " + ec.message());
  return results.begin()->endpoint();
}

}  // namespace forcelink
