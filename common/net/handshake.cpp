#include "common/net/handshake.hpp"

#include "common/error.hpp"
#include "common/log/wire_text.hpp"

namespace forcelink {

using namespace protocol;

Hello make_hello(Role role, Mode mode, double rate_hz, const std::string& name) {
  return Hello{{kVersionMajor, kVersionMinor}, role, mode, rate_hz, name.substr(0, kMaxNameBytes)};
}

Welcome accept_welcome(const Message& reply) {
  if (const auto* reject = std::get_if<Reject>(&reply)) {
    // The slave's words go to our log and terminal: sanitised, as any text from the wire.
    const std::string reason = sanitize_wire_text(reject->reason, kMaxReasonBytes);
    if (reject->code == RejectCode::kIncompatibleVersion) throw IncompatibleVersionError(reason);
    if (reject->code == RejectCode::kServerFull || reject->code == RejectCode::kControllerBusy)
      throw BusyError("slave refused the connection: " + reason);
    throw RejectedError("slave refused the connection: " + reason);
  }
  const auto* welcome = std::get_if<Welcome>(&reply);
  if (!welcome)
    throw ProtocolViolation("expected Welcome or Reject, got message type " +
                            std::to_string(static_cast<int>(type_of(reply))));
  if (!negotiate({kVersionMajor, kVersionMinor}, welcome->version))
    throw IncompatibleVersionError(
        incompatible_version_reason({kVersionMajor, kVersionMinor}, welcome->version));
  if (welcome->control_period_ns == 0) throw ProtocolViolation("Welcome has a control period of 0 ns");
  return *welcome;
}

}  // namespace forcelink
