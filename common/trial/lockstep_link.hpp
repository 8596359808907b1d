#pragma once
// The lockstep side of the Link interface: one demand out, one feedback back, as fast as the link allows.
// Implemented over TCP (master/tcp_lockstep_link) and in process (slave/in_process_link), so the same master
// code runs across machines, over loopback, or inside one process for studies.
#include <cstdint>
#include <optional>

#include "protocol/messages.hpp"

namespace forcelink {

class LockstepLink {
 public:
  virtual ~LockstepLink() = default;
  /// What the slave said when the link was set up: environment, parameters, control period.
  [[nodiscard]] virtual const protocol::Welcome& welcome() const = 0;
  /// Sends a demand and returns the slave's answer to it. Throws NetworkError / ProtocolViolation.
  virtual protocol::EnvFeedback exchange(const protocol::ForceDemand& demand, std::uint64_t timestamp_ns) = 0;
  /// Ticks the slave's passivity controller damped, where the link can see the slave (in process); none over
  /// a network: no protocol field carries it, and the slave logs its own count when the session closes.
  [[nodiscard]] virtual std::optional<std::uint64_t> slave_passivity_ticks() const { return std::nullopt; }
  /// Whether an exchange crosses a link whose round trip is worth timing (a socket). In process it is only
  /// the slave model's own computation: the trial then reads no clock per step (two clock_gettime calls were
  /// a tenth of an in-process step), its rows' rtt_us stay 0 and the exchanges' timestamps are 0.
  [[nodiscard]] virtual bool round_trip_timed() const { return true; }
};

}  // namespace forcelink
