#pragma once
// What bounds one peer of the view's servers (the page's WebSocket, Foxglove, OpenIGTLink, HTTP), and the
// log lines about peers. Each peer has a byte cap on what waits to be written to it: past it the peer is
// closed, as nginx closes a client that does not read within send_timeout, since a peer that does not read
// gets nothing from a longer queue and the server's memory is not its to take. Each peer's requests are
// rate-limited (a token bucket): past the burst the peer is closed. Log lines about peers go through
// LogThrottle (common/log/log_throttle.hpp), so a flood writes a summary line a second, not a line a message.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include <boost/asio/ip/tcp.hpp>

#include "common/log/log_throttle.hpp"
#include "common/net/endpoint.hpp"  // source_block: what a peer is budgeted and named by

namespace forcelink::view {

/// [bytes] What may wait to be written to one WebSocket peer (greetings, statuses, the tick's states). The
/// Foxglove greeting (serverInfo, advertise with the schemas) is about 10 kB and a tick's states a few kB:
/// a reading client never comes near it.
inline constexpr std::size_t kMaxQueuedBytesPerPeer = 1 << 20;
/// Requests a second one WebSocket peer may send on average, and in a burst (Foxglove sends a handful when
/// it subscribes; the page one).
inline constexpr double kRequestsPerSecond = 20.0;
inline constexpr double kRequestBurst = 60.0;
/// Complete HTTP requests a second one address may make on average, and in a burst (a page load is six; a
/// reload a second is twelve).
inline constexpr double kHttpRequestsPerSecond = 50.0;
inline constexpr double kHttpRequestBurst = 100.0;
/// [s] How long one write to an OpenIGTLink client may take before the client is closed (nginx's
/// send_timeout, shorter: a message is a few hundred bytes at the view's rate).
inline constexpr std::chrono::seconds kIgtlWriteTimeout{2};
/// [bytes] The kernel's send buffer of an OpenIGTLink client's socket: with one message in flight at a time,
/// what a client that does not read can hold of the bridge's memory.
inline constexpr int kIgtlSendBufferBytes = 64 * 1024;

/// A token bucket: `rate` tokens a second up to `burst`; each request takes one. No clock of its own.
class RequestBucket {
 public:
  RequestBucket(double rate_per_s, double burst) : rate_(rate_per_s), burst_(burst), tokens_(burst) {}
  /// False when the peer is over its rate at `now_ns` [ns, monotonic].
  bool take(std::uint64_t now_ns) {
    if (last_ns_ != 0) tokens_ = std::min(burst_, tokens_ + rate_ * 1e-9 * static_cast<double>(now_ns - last_ns_));
    last_ns_ = now_ns;
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
  }

 private:
  double rate_, burst_, tokens_;
  std::uint64_t last_ns_ = 0;
};

/// Addresses lately dropped for flooding or for not reading, refused at accept for a while: fail2ban's
/// bantime, doubled at each repeat (its bantime.increment) up to a minute. A client that reconnects in a
/// loop then costs an accept and a close, not a WebSocket handshake and a greeting each time (issue 35: a
/// Foxglove flood reconnected 34 times a second and cost the master's trial deadlines). Only drops count,
/// never a slow or a pending connection: a slowloris is the admission's to evict, and a page on the same
/// address (loopback) is refused only while its own address is cooling down. No clock of its own.
class CoolDown {
 public:
  static constexpr std::uint64_t kFirstNs = 1'000'000'000;    ///< [ns] the first refusal's length
  static constexpr std::uint64_t kLongestNs = 60'000'000'000;  ///< [ns] the longest, and how long a
                                                                ///< quiet address keeps its count
  static constexpr std::size_t kMaxSources = 4096;             ///< addresses remembered at once
  /// `source` was dropped at `now_ns`: refused for kFirstNs, doubled for each drop since it was last quiet.
  void offend(const std::string& source, std::uint64_t now_ns);
  /// [ns] How much longer `source` is refused (0: it is not).
  [[nodiscard]] std::uint64_t left_ns(std::string_view source, std::uint64_t now_ns) const;
  [[nodiscard]] std::size_t remembered() const { return records_.size(); }

 private:
  struct Record {
    std::uint64_t until_ns = 0;
    int strikes = 0;
  };
  void forget_quiet(std::uint64_t now_ns);
  std::map<std::string, Record, std::less<>> records_;
};

/// [ns] Monotonic time, for the buckets and the log throttle.
std::uint64_t monotonic_ns();


/// Lines about peers, through a LogThrottle: at most one a second per peer and kind, eight a second in all,
/// the rest counted into "… N more 'KIND' from PEER in the last second" — the warnings (a bad request, a
/// client dropped) and the news (a view opened, a client left) alike, as a flood is made of either.
class PeerLog {
 public:
  explicit PeerLog(std::string prefix) : prefix_(std::move(prefix)) {}
  void warn(std::string_view peer, std::string_view kind, const std::string& line);
  void info(std::string_view peer, std::string_view kind, const std::string& line);
  /// Writes the summaries of seconds that ended (the server's timer calls it).
  void flush();

 private:
  void write(bool warning, std::string_view peer, std::string_view kind, const std::string& line);
  std::string prefix_;
  LogThrottle throttle_;
};

}  // namespace forcelink::view
