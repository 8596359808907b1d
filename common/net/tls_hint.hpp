#pragma once
#include <string>

namespace forcelink {

/// " (is the slave running without TLS?)" when a failed TLS handshake's error text is what OpenSSL says of a
/// peer in the clear ("wrong version number", "packet length too long"), else "": the lockstep and the
/// real-time master end their handshake error with it alike.
inline std::string plain_peer_hint(const std::string& handshake_error) {
  return handshake_error.find("wrong version number") != std::string::npos ||
                 handshake_error.find("packet length") != std::string::npos
             ? " (is the slave running without TLS?)"
             : "";
}

}  // namespace forcelink
