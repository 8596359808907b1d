#include "common/config/host_port.hpp"

#include <exception>

#include "common/config/loader.hpp"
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
  if (!config_path.empty()) return config::key_location(config_path, key);
  return key + " (default)";
}

}  // namespace forcelink
