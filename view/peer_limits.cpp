#include "view/peer_limits.hpp"

#include <spdlog/spdlog.h>

namespace forcelink::view {

std::uint64_t monotonic_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count());
}

void CoolDown::offend(const std::string& source, std::uint64_t now_ns) {
  if (records_.size() >= kMaxSources && !records_.count(source)) forget_quiet(now_ns);
  if (records_.size() >= kMaxSources && !records_.count(source)) records_.clear();  // a flood of addresses
  Record& r = records_[source];
  if (r.strikes > 0 && now_ns > r.until_ns + kLongestNs) r.strikes = 0;  // quiet for a minute: afresh
  const int doublings = std::min(r.strikes, 6);                            // 2^6 s > kLongestNs
  r.until_ns = now_ns + std::min(kLongestNs, kFirstNs << doublings);
  ++r.strikes;
}

std::uint64_t CoolDown::left_ns(std::string_view source, std::uint64_t now_ns) const {
  const auto it = records_.find(source);
  return it == records_.end() || it->second.until_ns <= now_ns ? 0 : it->second.until_ns - now_ns;
}

void CoolDown::forget_quiet(std::uint64_t now_ns) {
  std::erase_if(records_, [now_ns](const auto& kv) { return now_ns > kv.second.until_ns + kLongestNs; });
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
