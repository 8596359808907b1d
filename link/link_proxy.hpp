#pragma once
// forcelink-link: a TCP proxy between a master and a slave that makes the wall-clock link a real network
// would be (docs/DELAY.md). Each direction delays every chunk of bytes by a constant plus a seeded jitter,
// and — as TCP cannot reorder — never releases a chunk before the one read before it; a bandwidth cap
// spaces the chunks by their size; a timeline holds bytes (a stall: one retransmission; an outage: the
// cable pulled, bytes kept and released when it is back, as TCP does) or resets every connection (RST).
// The proxy knows nothing of forcelink's frames: it moves bytes.
#include <chrono>
#include <cstdint>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <boost/asio.hpp>

#include "common/config/schema.hpp"

namespace forcelink::link {

enum class EventKind { kHold, kReset, kDelay };
inline constexpr config::Name<EventKind> kEventKinds[] = {
    {"hold", EventKind::kHold}, {"reset", EventKind::kReset}, {"delay", EventKind::kDelay}};
enum class Direction { kBoth, kForward, kBackward };
inline constexpr config::Name<Direction> kDirections[] = {
    {"both", Direction::kBoth}, {"forward", Direction::kForward}, {"backward", Direction::kBackward}};

/// One moment of the timeline, from the proxy's start.
struct LinkEvent {
  double at_s = 0;
  EventKind kind = EventKind::kHold;
  double for_s = 1.0;   ///< hold: how long bytes are held (a stall of one retransmission: ~0.2 s)
  double delay_ms = 0;  ///< delay: the one-way delay from then on
  Direction direction = Direction::kBoth;

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("at_s", at_s, non_negative(1e6), "when, from the proxy's start [s]");
    choose(v, "kind", kind, kEventKinds, "hold (bytes kept, then released), reset (RST), or delay");
    v.number("for_s", for_s, positive(1e6), "hold: how long [s]");
    v.number("delay_ms", delay_ms, non_negative(1e6), "delay: the new one-way delay [ms]");
    choose(v, "direction", direction, kDirections, "both, forward (master to slave) or backward");
  }
};

struct LinkConfig {
  double forward_delay_ms = 0;   ///< master → slave, one way
  double backward_delay_ms = 0;  ///< slave → master
  double jitter_ms = 0;          ///< up to this much more for each chunk, uniform, each way
  double bandwidth_kbps = 0;     ///< each way; 0: no cap
  int seed = 1;
  std::vector<LinkEvent> events;

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("forward_delay_ms", forward_delay_ms, non_negative(1e6), "master to slave delay [ms]");
    v.number("backward_delay_ms", backward_delay_ms, non_negative(1e6), "slave to master delay [ms]");
    v.number("jitter_ms", jitter_ms, non_negative(1e6), "extra delay of each chunk, 0 to this [ms]");
    v.number("bandwidth_kbps", bandwidth_kbps, non_negative(1e9), "cap each way [kbit/s]; 0: none");
    v.integer("seed", seed, 0, 2147483647, "seed of the jitter");
    v.list("events", events, 0, "the timeline: holds, resets and delay changes");
  }
};

class LinkSession;

class LinkProxy {
 public:
  using tcp = boost::asio::ip::tcp;
  LinkProxy(boost::asio::io_context& io, const tcp::endpoint& listen, const tcp::endpoint& upstream,
            LinkConfig config);
  ~LinkProxy();
  void start();
  void stop();
  [[nodiscard]] std::uint16_t port() const { return acceptor_.local_endpoint().port(); }

  // For the sessions (the io_context's thread).
  /// When a chunk read now in `forward` (master → slave) direction, `bytes` long, may be written.
  std::chrono::steady_clock::time_point release_time(bool forward, std::size_t bytes,
                                                     std::chrono::steady_clock::time_point after);
  void leave(const std::shared_ptr<LinkSession>& s);
  /// Until when the timeline holds bytes of that direction (the past: not held).
  [[nodiscard]] std::chrono::steady_clock::time_point held_until(bool forward) const;
  [[nodiscard]] const tcp::endpoint& upstream() const { return upstream_; }
  std::uint64_t bytes[2] = {0, 0};  ///< moved forward, backward

 private:
  void accept();
  void schedule(std::size_t next_event);

  tcp::acceptor acceptor_;
  tcp::endpoint upstream_;
  LinkConfig config_;
  std::chrono::steady_clock::time_point start_;
  std::mt19937_64 rng_;
  double delay_ms_[2];
  std::chrono::steady_clock::time_point held_until_[2]{};
  std::chrono::steady_clock::time_point wire_free_[2]{};  // the bandwidth cap: when the last chunk is through
  boost::asio::steady_timer timeline_;
  std::set<std::shared_ptr<LinkSession>> sessions_;
  std::uint64_t sessions_opened_ = 0;
  bool stopped_ = false;
};

}  // namespace forcelink::link
