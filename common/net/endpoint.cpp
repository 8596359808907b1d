#include "common/net/endpoint.hpp"

#include <boost/asio/io_context.hpp>

#include "common/error.hpp"

namespace forcelink {

namespace {

struct Parsed {
  HostPort parts;
  std::string problem;
};

Parsed parse(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    return {{}, "expected HOST:PORT, got '" + text + "'"};
  std::string host = text.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  const std::string port_text = text.substr(colon + 1);
  std::size_t used = 0;
  long port = -1;
  try {
    port = std::stol(port_text, &used);
  } catch (const std::exception&) {
  }
  if (used != port_text.size() || port < 0 || port > 65535)
    return {{}, "port must be a number from 0 to 65535, got '" + port_text + "'"};
  return {{host, static_cast<std::uint16_t>(port)}, ""};
}

}  // namespace

std::string host_port_problem(const std::string& text) {
  return parse(text).problem;
}

HostPort parse_host_port(const std::string& text, const std::string& what) {
  Parsed p = parse(text);
  if (!p.problem.empty()) throw ConfigError(what + ": " + p.problem);
  return p.parts;
}

std::string address_source(const std::string& flag, const std::string& flag_value,
                           const std::string& config_path, const std::string& key) {
  if (!flag_value.empty()) return flag;
  if (!config_path.empty()) return config_path + ": key '" + key + "'";
  return key + " (default)";
}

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
