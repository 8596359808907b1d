#pragma once
// One slave step as the wire sees it: a validated ForceDemand in, an EnvFeedback out. It clamps the demand
// to the configured limit (the wire is never trusted with magnitude), applies it to the environment, and
// echoes the demand's sequence and timestamp. Shared by the real-time loop, lockstep sessions and the
// in-process link, so all three produce the very same numbers.
#include <cstdint>
#include <memory>

#include "protocol/messages.hpp"
#include "slave/environment.hpp"

namespace forcelink::slave {

/// The Welcome's parameters: the environment's own, then "max_demand", the limit the slave clamps |F_s| to
/// (in the demand's unit: N for the scalpel, N·m for the arm; docs/PROTOCOL.md lists them per environment).
ParameterList welcome_parameters(const Environment& env, double max_demand);

class SlaveCore {
 public:
  SlaveCore(std::unique_ptr<Environment> env, double max_demand);

  /// `zeroed`: the watchdog (or a lost controller) holds the demand at zero for this tick.
  protocol::EnvFeedback step(const protocol::ForceDemand& demand, bool zeroed, std::uint32_t sequence,
                             std::uint64_t timestamp_ns, double dt) noexcept;

  [[nodiscard]] const Environment& environment() const noexcept { return *env_; }
  [[nodiscard]] Environment& environment() noexcept { return *env_; }
  [[nodiscard]] std::uint64_t ticks() const noexcept { return tick_; }
  [[nodiscard]] std::uint64_t clamped() const noexcept { return clamped_; }
  /// Ticks whose model state was not finite (each answered with a zeroed, fault-flagged feedback).
  [[nodiscard]] std::uint64_t faults() const noexcept { return faults_; }

 private:
  std::unique_ptr<Environment> env_;
  double max_demand_;
  std::uint64_t tick_ = 0;
  std::uint64_t clamped_ = 0;
  std::uint64_t faults_ = 0;
  bool faulted_ = false;  // the last step left a non-finite state: hold the demand at zero
};

}  // namespace forcelink::slave
