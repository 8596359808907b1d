#pragma once
// The perceptual deadband of both directions in a lockstep trial or a study (docs/DATA_REDUCTION.md): each
// exchange is one tick of both sides, and each side's sender (common/codec/deadband_messages.hpp) decides
// as the real-time daemons do — a sample, a keep-alive or nothing — while the receiving side holds what it
// was last sent. The master's codec is its config's; the slave's is what its Welcome says (deadband_k …),
// so an in-process study and a TCP lockstep slave run the same one. The counts are the frames each way.
#include <optional>

#include "common/codec/deadband_messages.hpp"
#include "common/trial/link_welcome.hpp"
#include "common/trial/lockstep_link.hpp"

namespace forcelink {

/// Frames each way over a trial, and how old the held values got.
struct DeadbandCounts {
  std::uint64_t ticks = 0;
  std::uint64_t demand_samples = 0, demand_keepalives = 0;      ///< master → slave
  std::uint64_t feedback_samples = 0, feedback_keepalives = 0;  ///< slave → master
  std::uint32_t longest_demand_hold = 0, longest_feedback_hold = 0;  ///< [ticks]
  [[nodiscard]] std::uint64_t demand_frames() const { return demand_samples + demand_keepalives; }
  [[nodiscard]] std::uint64_t feedback_frames() const { return feedback_samples + feedback_keepalives; }
};

class DeadbandLink : public LockstepLink {
 public:
  /// `master`: the master's F_s deadband; `rate_hz`: the lockstep rate (one exchange per tick).
  DeadbandLink(LockstepLink& inner, const DeadbandConfig& master, double rate_hz)
      : inner_(inner),
        demand_(master, rate_hz),
        feedback_(LinkWelcome::decode(inner.welcome().parameters).feedback_deadband(), rate_hz) {}

  [[nodiscard]] const protocol::Welcome& welcome() const override { return inner_.welcome(); }

  protocol::EnvFeedback exchange(const protocol::ForceDemand& demand, std::uint64_t timestamp_ns) override {
    using Send = PerceptualDeadband::Send;
    ++counts_.ticks;
    const Send forward = demand_.offer(demand);
    if (forward == Send::kSample) held_demand_ = demand;
    if (forward == Send::kKeepAlive) hold_with(held_demand_, demand_.keep_alive(demand));
    counts_.longest_demand_hold = std::max(counts_.longest_demand_hold, demand_.codec().held_ticks());
    slave_latest_ = inner_.exchange(held_demand_, timestamp_ns);
    const Send backward = feedback_.offer(slave_latest_);
    if (backward == Send::kSample || !received_.held()) received_.sample(slave_latest_);
    if (backward == Send::kKeepAlive) received_.keep_alive(feedback_.keep_alive(slave_latest_));
    counts_.longest_feedback_hold = received_.longest_stated_hold_ticks();  // as a real-time master counts
    counts_.demand_samples = demand_.codec().samples();
    counts_.demand_keepalives = demand_.codec().keepalives();
    counts_.feedback_samples = feedback_.codec().samples();
    counts_.feedback_keepalives = feedback_.codec().keepalives();
    return *received_.held();
  }

  [[nodiscard]] std::optional<std::uint64_t> slave_passivity_ticks() const override {
    return inner_.slave_passivity_ticks();
  }
  [[nodiscard]] bool round_trip_timed() const override { return inner_.round_trip_timed(); }

  [[nodiscard]] const DeadbandCounts& counts() const { return counts_; }
  /// The slave's own answer of the last exchange, before its deadband (its energies as of now).
  [[nodiscard]] const protocol::EnvFeedback& slave_latest() const { return slave_latest_; }
  /// How many ticks before the slave's newest frame it sent the feedback the master holds: what the newest
  /// frame stated (0 on a sample, a keep-alive's held ticks), as a real-time master records it.
  [[nodiscard]] std::uint32_t feedback_held_ticks() const { return received_.stated_hold_ticks(); }

 private:
  LockstepLink& inner_;
  DeadbandSender<protocol::ForceDemand> demand_;
  DeadbandSender<protocol::EnvFeedback> feedback_;
  protocol::ForceDemand held_demand_;
  DeadbandReceiver<protocol::EnvFeedback> received_;  // the master's end of the feedback
  protocol::EnvFeedback slave_latest_;
  DeadbandCounts counts_;
};

}  // namespace forcelink
