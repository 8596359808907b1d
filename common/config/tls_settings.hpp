#pragma once
// What a config says of TLS (docs/SECURITY.md): the files of the lab's CA, this side's certificate and its
// key, and the name a client expects of the slave. Plain text, declared once with visit(); the contexts made
// from it are common/net/tls.hpp's, so a config struct names its TLS without reaching OpenSSL or Asio.
#include <string>

#include "common/config/schema.hpp"

namespace forcelink {

struct TlsSettings {
  std::string ca_file;      ///< PEM: the CA every peer's certificate must chain to; empty: TLS is off
  std::string cert_file;    ///< PEM: this side's certificate (and chain)
  std::string key_file;     ///< PEM: its private key, readable by its owner only
  std::string server_name;  ///< client: the name the slave's certificate must carry (default: the host given)

  template <class V>
  void visit(V& v) {
    v.path("ca_file", ca_file, "PEM file of the lab's CA (docs/SECURITY.md); empty: no TLS");
    v.path("cert_file", cert_file, "PEM file of this side's certificate");
    v.path("key_file", key_file, "PEM file of its private key (mode 0600 or stricter)");
    v.text("server_name", server_name,
           "client only: the host name the slave's certificate must carry (default: the slave's host)");
  }
  [[nodiscard]] bool enabled() const { return !ca_file.empty(); }
};

}  // namespace forcelink
