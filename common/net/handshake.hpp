#pragma once
// The client half of the handshake (docs/PROTOCOL.md, "Session"), shared by the lockstep link and the
// real-time client so both refuse the same answers the same way.
#include <string>

#include "common/error.hpp"
#include "protocol/messages.hpp"

namespace forcelink {

/// The slave refused us for now: it is full, or another controller holds control. Worth retrying a while.
struct BusyError : RejectedError {
  using RejectedError::RejectedError;
};

protocol::Hello make_hello(protocol::Role role, protocol::Mode mode, double rate_hz, const std::string& name);

/// The Welcome in `reply`, checked; otherwise throws IncompatibleVersionError (naming both versions),
/// BusyError (server full, controller busy: worth retrying), RejectedError (with the slave's reason,
/// sanitised) or ProtocolViolation.
protocol::Welcome accept_welcome(const protocol::Message& reply);

}  // namespace forcelink
