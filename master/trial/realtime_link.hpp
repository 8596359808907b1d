#pragma once
// The real-time side of a link, as the control loop sees it: the latest feedback in a mailbox, the latest
// demand out, both without a lock or an allocation. Implemented over TCP (master/realtime_client); a TLS
// or an emulated (delayed, lossy) link is another implementation, and the real-time runner needs no change.
#include <cstdint>
#include <optional>

#include "common/trial/deadband_link.hpp"

#include "protocol/messages.hpp"

namespace forcelink::master {

class RealtimeLink {
 public:
  struct Feedback {
    protocol::EnvFeedback message;
    std::uint64_t received_ns = 0;  ///< [ns] monotonic
    bool valid = false;             ///< false while there is no connection
    double hold_us = 0;  ///< how long before its latest frame the slave sent the F_e held here (its deadband)
    /// The frame left the slave on the tick that applied the demand it echoes, so that its arrival less the
    /// echo timestamp is a round trip (false for a keep-alive, and a deadbanded sample sent on a later tick).
    bool answers_echo = true;
  };
  virtual ~RealtimeLink() = default;
  /// The newest feedback; *fresh (when given) says whether it arrived since the last call.
  virtual const Feedback& feedback(bool* fresh) noexcept = 0;
  virtual void send(const protocol::ForceDemand& demand) noexcept = 0;
  /// Connections re-established so far.
  [[nodiscard]] virtual std::uint64_t reconnects() const = 0;
  /// [ns] how much older than the watchdog a feedback's age may be and still be data: the longest each side
  /// stays silent by design (this side's deadband keep-alive interval plus the slave's, as its Welcome says
  /// it), by which the slave's echo lags while both live (docs/DATA_REDUCTION.md). 0 without a deadband.
  [[nodiscard]] virtual std::uint64_t silence_allowance_ns() const noexcept { return 0; }
  /// The frames each way so far, when either side deadbands (the demands as this side sent them, the
  /// feedback as it arrived).
  [[nodiscard]] virtual std::optional<DeadbandCounts> deadband_counts() const { return std::nullopt; }
  /// The ticks the slave's passivity controller damped, as its latest frame said (a slave of 1.7 or later;
  /// none from an older one, which only logs its own).
  [[nodiscard]] virtual std::optional<std::uint64_t> slave_passivity_ticks() const { return std::nullopt; }
};

}  // namespace forcelink::master
