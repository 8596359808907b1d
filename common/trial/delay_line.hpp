#pragma once
// A deterministic link delay for lockstep trials and studies (docs/DELAY.md): whole ticks each way with a
// seeded jitter, and — as over TCP — never a reordering. Message i, sent at tick i, arrives at
//   a_i = max(a_{i−1}, i + ticks + J_i),   J_i uniform in {0, …, jitter_ticks} from a seeded generator,
// and at tick k the receiver holds the newest message with a_i ≤ k (older ones that arrived with it are
// superseded, as a real-time loop takes only the latest), or still the one it held. A delayed trial
// therefore replays bit for bit, and a delay sweep runs at lockstep speed.
#include <cstdint>
#include <random>
#include <vector>

#include "common/config/schema.hpp"
#include "common/trial/lockstep_link.hpp"

namespace forcelink {

/// The delay of both directions. Zero everywhere: no delay line at all.
struct LinkDelayConfig {
  int forward_ticks = 0;   ///< master → slave, in control periods
  int backward_ticks = 0;  ///< slave → master
  int jitter_ticks = 0;    ///< up to this many more, each message, each way
  int seed = 1;            ///< of the jitter

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.integer("forward_ticks", forward_ticks, 0, 100000, "master → slave delay [control periods]");
    v.integer("backward_ticks", backward_ticks, 0, 100000, "slave → master delay [control periods]");
    v.integer("jitter_ticks", jitter_ticks, 0, 100000, "extra delay of each message, 0 to this [periods]");
    v.integer("seed", seed, 0, 2147483647, "seed of the jitter");
  }
  [[nodiscard]] bool any() const { return forward_ticks > 0 || backward_ticks > 0 || jitter_ticks > 0; }
};

template <class T>
class DelayLine {
 public:
  DelayLine(int ticks, int jitter_ticks, std::uint64_t seed, const T& initial)
      : ticks_(ticks),
        jitter_(jitter_ticks),
        rng_(seed),
        held_(initial),
        ring_(static_cast<std::size_t>(ticks + jitter_ticks + 2)) {}

  /// Sends `value` at this tick and returns what the receiver holds at it; then the tick advances.
  const T& pass(const T& value) {
    const std::uint64_t jitter = jitter_ > 0 ? rng_() % static_cast<std::uint64_t>(jitter_ + 1) : 0;
    last_arrival_ = std::max(last_arrival_, tick_ + static_cast<std::uint64_t>(ticks_) + jitter);
    ring_[(head_ + size_) % ring_.size()] = {last_arrival_, value};
    ++size_;  // at most ticks + jitter + 1 in flight: each arrives by its tick + ticks + jitter
    while (size_ > 0 && ring_[head_].arrival <= tick_) {
      held_ = ring_[head_].value;
      head_ = (head_ + 1) % ring_.size();
      --size_;
    }
    ++tick_;
    return held_;
  }

 private:
  struct InFlight {
    std::uint64_t arrival = 0;
    T value{};
  };
  int ticks_, jitter_;
  std::mt19937_64 rng_;
  T held_;
  std::vector<InFlight> ring_;
  std::size_t head_ = 0, size_ = 0;
  std::uint64_t tick_ = 0, last_arrival_ = 0;
};

/// A LockstepLink with a DelayLine each way: each exchange is one tick of both sides. Until the first demand
/// arrives the slave is stepped with a zero demand; until the first feedback arrives the master holds a zero
/// feedback.
class DelayedLink : public LockstepLink {
 public:
  DelayedLink(LockstepLink& inner, const LinkDelayConfig& c)
      : inner_(inner),
        forward_(c.forward_ticks, c.jitter_ticks, static_cast<std::uint64_t>(c.seed), {}),
        backward_(c.backward_ticks, c.jitter_ticks,
                  static_cast<std::uint64_t>(c.seed) + 0x9E3779B97F4A7C15ULL, {}) {}
  [[nodiscard]] const protocol::Welcome& welcome() const override { return inner_.welcome(); }
  [[nodiscard]] std::optional<std::uint64_t> slave_passivity_ticks() const override {
    return inner_.slave_passivity_ticks();
  }
  [[nodiscard]] bool round_trip_timed() const override { return inner_.round_trip_timed(); }
  protocol::EnvFeedback exchange(const protocol::ForceDemand& demand, std::uint64_t timestamp_ns) override {
    const Sent& at_slave = forward_.pass({demand, timestamp_ns});
    slave_latest_ = inner_.exchange(at_slave.demand, at_slave.timestamp_ns);
    return backward_.pass(slave_latest_);
  }
  /// What the slave answered last, before the backward delay (its energies as of now).
  [[nodiscard]] const protocol::EnvFeedback& slave_latest() const { return slave_latest_; }

 private:
  struct Sent {
    protocol::ForceDemand demand;
    std::uint64_t timestamp_ns = 0;
  };
  LockstepLink& inner_;
  protocol::EnvFeedback slave_latest_;
  DelayLine<Sent> forward_;
  DelayLine<protocol::EnvFeedback> backward_;
};

}  // namespace forcelink
