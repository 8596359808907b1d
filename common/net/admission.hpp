#pragma once
// Who gets a connection slot: the admission policy of every server that faces the network (the slave's port,
// the view's servers, the OpenIGTLink bridge), with no I/O so that it is tested alone.
//
// A peer is *pending* from its accept until it completes the handshake (a Hello, a TLS handshake, an HTTP
// request: what the server calls done), then *established*. Pending peers cost nothing to open, so they are
// what a flood is made of: they have a budget of their own, overall and per source address, and when a
// budget is spent an old pending peer makes room for the newcomer — the oldest of its own source when that
// source's budget is spent, else the oldest of the source with the most pending peers (a flood pays for
// itself: a client alone on its address is evicted only when every source has a single pending peer). An
// established peer is never evicted for a newcomer: a server full of established peers refuses the
// newcomer instead. OpenSSH's MaxStartups refuses the newcomer, at random, instead; docs/SECURITY.md says
// why not here.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace forcelink {

struct AdmissionLimits {
  std::size_t max_peers = 256;              ///< pending and established together
  std::size_t max_pending = 64;             ///< not yet through the handshake, from all sources
  std::size_t max_pending_per_source = 16;  ///< not yet through the handshake, from one source address
};

class Admission {
 public:
  using PeerId = std::uint64_t;

  struct Decision {
    /// The newcomer's id (ids increase with arrival); nullopt: refused, the server is full of established
    /// peers.
    std::optional<PeerId> admitted;
    /// Pending peers the server closes now to make room, oldest first.
    std::vector<PeerId> evicted;
  };

  /// Throws std::invalid_argument when a limit is 0 or max_pending exceeds max_peers (the config's checks
  /// come first and say which key).
  explicit Admission(AdmissionLimits limits);

  /// A connection from `source` (its address, without the port: one host's connections share a budget).
  [[nodiscard]] Decision arrive(std::string_view source);
  /// The peer completed its handshake: it no longer counts against the pending budgets, and is not evicted.
  void established(PeerId id);
  /// The peer is gone (closed, evicted, refused after its handshake). Unknown ids are ignored.
  void left(PeerId id);

  [[nodiscard]] std::size_t peers() const { return peers_.size(); }
  [[nodiscard]] std::size_t pending() const { return pending_.size(); }
  [[nodiscard]] std::size_t pending_from(std::string_view source) const;
  [[nodiscard]] bool is_pending(PeerId id) const { return pending_.count(id) != 0; }
  [[nodiscard]] const AdmissionLimits& limits() const { return limits_; }

 private:
  struct Peer {
    std::string source;
    bool pending = true;
  };
  /// Evicts the oldest of `candidates` (a set of pending ids), recording it in `decision`.
  void evict_oldest(const std::set<PeerId>& candidates, Decision& decision);
  /// The pending ids of the source with the most of them (of two as many, the one with the older peer).
  [[nodiscard]] const std::set<PeerId>& heaviest_source() const;
  void forget_pending(PeerId id, const std::string& source);

  AdmissionLimits limits_;
  PeerId next_id_ = 1;
  std::map<PeerId, Peer> peers_;
  std::set<PeerId> pending_;  // ordered by id, so by arrival: begin() is the oldest
  std::map<std::string, std::set<PeerId>, std::less<>> pending_by_source_;
};

}  // namespace forcelink
