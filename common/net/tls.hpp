#pragma once
// TLS 1.3 with mutual authentication for the frame connection (docs/SECURITY.md): a lab's own CA signs the
// slave's certificate and every client's; each side verifies the other's against it, the client also the
// slave's host name. The same settings serve both daemons and forcelink-view; the contexts are OpenSSL's
// through Boost.Asio. Certificate identities are the subject's CN and the DNS names of its SAN.
#include <memory>
#include <string>
#include <vector>

#include <boost/asio/ssl.hpp>

#include "common/config/tls_settings.hpp"

namespace forcelink {

enum class TlsSide { kServer, kClient };

/// A TLS 1.3-only context that requires and verifies the peer's certificate. Throws ConfigError naming the
/// file and what is wrong with it (missing, unreadable, not PEM, a key readable by others, a key that does
/// not match its certificate).
std::shared_ptr<boost::asio::ssl::context> make_tls_context(const TlsSettings& settings, TlsSide side);

/// The identities a verified peer certificate carries: its subject CN, then its SAN's DNS names.
std::vector<std::string> certificate_identities(SSL* ssl);

/// OpenSSL's reasons for the last failure on this thread, each once (and clears its queue), for error
/// messages.
std::string tls_error_text();

/// Why an OpenSSL call on this thread failed with `ssl_error` (SSL_get_error's): OpenSSL's reasons when its
/// queue holds any (cleared), else the system's error `saved_errno` (errno right after the call) or what
/// an error without either means. The one text every TLS error message of the link says.
std::string tls_failure_text(int ssl_error, int saved_errno);

/// " (the slave's certificate: WHY)" when the handshake on `ssl` refused the peer's certificate, else "".
std::string peer_certificate_note(SSL* ssl);

/// A client's TLS: the context and the name to verify the slave's certificate against.
struct TlsClient {
  std::shared_ptr<boost::asio::ssl::context> context;
  std::string server_name;
};

/// Makes the handshake on `ssl` verify that the slave's certificate names `name` (a DNS name, checked
/// against its SAN and CN; or an address, against its SAN's IP entries) and sends it as SNI.
void expect_peer_name(SSL* ssl, const std::string& name);

/// The client side of `settings` for a slave reached as `host` (a name or an address), or nothing when
/// TLS is off.
std::shared_ptr<const TlsClient> make_tls_client(const TlsSettings& settings, const std::string& host);

}  // namespace forcelink
