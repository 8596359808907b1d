#include "common/net/endpoint.hpp"

#include <boost/asio/io_context.hpp>

#include "common/error.hpp"

namespace forcelink {

std::string endpoint_text(const boost::asio::ip::tcp::endpoint& endpoint) {
  return endpoint.address().to_string() + ":" + std::to_string(endpoint.port());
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
