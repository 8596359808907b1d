#pragma once
// The in-memory Link: the master's lockstep code talking straight to a SlaveCore, no sockets, no threads.
// Studies run millions of steps per second through it; tests check it gives the very numbers TCP gives.
#include "common/trial/lockstep_link.hpp"
#include "slave/slave_config.hpp"
#include "slave/slave_core.hpp"

namespace forcelink::slave {

class InProcessLink final : public LockstepLink {
 public:
  /// rate_hz: the master's lockstep rate, as it would request it from a TCP slave.
  InProcessLink(const SlaveConfig& config, double rate_hz);

  [[nodiscard]] const protocol::Welcome& welcome() const override { return welcome_; }
  protocol::EnvFeedback exchange(const protocol::ForceDemand& demand, std::uint64_t timestamp_ns) override;
  [[nodiscard]] std::optional<std::uint64_t> slave_passivity_ticks() const override {
    return core_.passivity_ticks();
  }
  /// No link to time: the trial's loop reads no clock per step.
  [[nodiscard]] bool round_trip_timed() const override { return false; }

 private:
  SlaveCore core_;
  protocol::Welcome welcome_;
  double period_s_ = 0.0;
  std::uint32_t sequence_ = 0;
};

}  // namespace forcelink::slave
