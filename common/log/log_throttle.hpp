#pragma once
// Which log lines about peers get written, so that no peer can fill a disk or bury the lines that matter: per
// peer and kind of event at most `lines_per_key` a second, all peers together at most `lines_total` a second;
// the rest are counted, and each count comes back once its second is over as one summary line, "… 4211 more
// 'bad magic' from 10.0.0.7 in the last second". No I/O and no clock of its own (the caller passes
// monotonic time), so it is tested with an injected clock; the servers of the slave, the view and the bridge
// share it.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace forcelink {

struct LogThrottleLimits {
  std::size_t lines_per_key = 1;  ///< lines a second about one peer and kind
  std::size_t lines_total = 8;    ///< lines a second about all peers, summaries apart
  std::size_t max_keys = 256;     ///< peers and kinds remembered at once; beyond, they count as "other peers"
};

class LogThrottle {
 public:
  static constexpr std::uint64_t kWindowNs = 1'000'000'000;  ///< [ns] the second the limits count in

  struct Summary {
    std::string peer;
    std::string kind;
    std::uint64_t suppressed = 0;  ///< lines not written in that second
  };
  struct Verdict {
    bool write = false;              ///< write the line
    std::optional<Summary> summary;  ///< the same key's last second, ended: write it first
  };

  explicit LogThrottle(LogThrottleLimits limits = {}) : limits_(limits) {}

  /// A line about `peer` of `kind` (a short constant: "bad magic", "server full") at `now_ns` [ns].
  [[nodiscard]] Verdict allow(std::string_view peer, std::string_view kind, std::uint64_t now_ns);
  /// The summaries of every second that ended by `now_ns` with lines suppressed, and forgets those keys (a
  /// timer calls this so that a flood's last second is reported when it stops).
  [[nodiscard]] std::vector<Summary> take_due(std::uint64_t now_ns);
  /// [ns] When take_due() will next have a summary; nullopt when nothing is suppressed.
  [[nodiscard]] std::optional<std::uint64_t> next_due_ns() const;
  [[nodiscard]] std::size_t keys() const { return keys_.size(); }

  /// "4211 more 'bad magic' from 10.0.0.7 in the last second".
  [[nodiscard]] static std::string text(const Summary& s);
  /// The peer name the lines of keys beyond max_keys share.
  static constexpr std::string_view kOtherPeers = "other peers";

 private:
  struct Window {
    std::uint64_t start_ns = 0;
    std::size_t written = 0;
    std::uint64_t suppressed = 0;
  };
  using Key = std::pair<std::string, std::string>;  // peer, kind
  [[nodiscard]] bool total_allows(std::uint64_t now_ns);
  [[nodiscard]] Window& window_of(std::string_view peer, std::string_view kind, std::uint64_t now_ns,
                                  std::optional<Summary>& ended);

  LogThrottleLimits limits_;
  std::map<Key, Window> keys_;
  Window total_;
};

}  // namespace forcelink
