#pragma once
// The real-time side of a link, as the control loop sees it: the latest feedback in a mailbox, the latest
// demand out, both without a lock or an allocation. Implemented over TCP (master/realtime_client); a TLS
// or an emulated (delayed, lossy) link is another implementation, and the real-time runner needs no change.
#include <cstdint>

#include "protocol/messages.hpp"

namespace forcelink::master {

class RealtimeLink {
 public:
  struct Feedback {
    protocol::EnvFeedback message;
    std::uint64_t received_ns = 0;  ///< [ns] monotonic
    bool valid = false;             ///< false while there is no connection
  };
  virtual ~RealtimeLink() = default;
  /// The newest feedback; *fresh (when given) says whether it arrived since the last call.
  virtual const Feedback& feedback(bool* fresh) noexcept = 0;
  virtual void send(const protocol::ForceDemand& demand) noexcept = 0;
  /// Connections re-established so far.
  [[nodiscard]] virtual std::uint64_t reconnects() const = 0;
};

}  // namespace forcelink::master
