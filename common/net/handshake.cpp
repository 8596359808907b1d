#include "common/net/handshake.hpp"

#include "common/error.hpp"

namespace forcelink {

using namespace protocol;

Hello make_hello(Role role, Mode mode, double rate_hz, const std::string& name) {
  return Hello{{kVersionMajor, kVersionMinor}, role, mode, rate_hz, name.substr(0, kMaxNameBytes)};
}

Welcome accept_welcome(const Message& reply) {
  if (const auto* reject = std::get_if<Reject>(&reply)) {
    if (reject->code == RejectCode::kIncompatibleVersion) throw IncompatibleVersionError(reject->reason);
    throw RejectedError("slave refused the connection: " + reject->reason);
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
