#include "view/peer_limits.hpp"

#include <spdlog/spdlog.h>

namespace forcelink::view {

std::uint64_t monotonic_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count());
}

std::string peer_address(const boost::asio::ip::tcp::socket& socket) {
  boost::system::error_code ec;
  const auto remote = socket.remote_endpoint(ec);
  return ec ? std::string("?") : remote.address().to_string();
}

void PeerLog::warn(std::string_view peer, std::string_view kind, const std::string& line) {
  write(true, peer, kind, line);
}

void PeerLog::info(std::string_view peer, std::string_view kind, const std::string& line) {
  write(false, peer, kind, line);
}

void PeerLog::write(bool warning, std::string_view peer, std::string_view kind, const std::string& line) {
  const LogThrottle::Verdict v = throttle_.allow(peer, kind, monotonic_ns());
  if (v.summary) spdlog::warn("{}: {}", prefix_, LogThrottle::text(*v.summary));
  if (!v.write) return;
  if (warning)
    spdlog::warn("{}: {}: {}", prefix_, peer, line);
  else
    spdlog::info("{}: {}: {}", prefix_, peer, line);
}

void PeerLog::flush() {
  for (const LogThrottle::Summary& s : throttle_.take_due(monotonic_ns()))
    spdlog::warn("{}: {}", prefix_, LogThrottle::text(s));
}

}  // namespace forcelink::view
