#include "common/net/tls.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cstring>

#include <openssl/err.h>
#include <openssl/x509v3.h>
#include <boost/asio/ip/address.hpp>

#include "common/error.hpp"

namespace forcelink {

namespace ssl = boost::asio::ssl;

std::string tls_error_text() {
  std::vector<std::string> reasons;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    const char* reason = ERR_reason_error_string(e);
    std::string text = reason ? reason : buf;
    // Once: a failure OpenSSL stacks at several levels can carry the same reason more than once.
    if (std::find(reasons.begin(), reasons.end(), text) == reasons.end()) reasons.push_back(std::move(text));
  }
  std::string out;
  for (const std::string& r : reasons) out += (out.empty() ? "" : "; ") + r;
  return out.empty() ? "unknown TLS error" : out;
}

std::string tls_failure_text(int ssl_error, int saved_errno) {
  if (ERR_peek_error() != 0) return tls_error_text();
  if (ssl_error == SSL_ERROR_SYSCALL)  // the descriptor's own error, or an end without close_notify
    return saved_errno != 0 ? std::strerror(saved_errno) : "the peer closed the connection without close_notify";
  if (ssl_error == SSL_ERROR_ZERO_RETURN) return "the peer closed the TLS stream (close_notify)";
  return tls_error_text();
}

std::string peer_certificate_note(SSL* ssl) {
  const long verify = SSL_get_verify_result(ssl);
  if (verify == X509_V_OK) return "";
  return " (the slave's certificate: " + std::string(X509_verify_cert_error_string(verify)) + ")";
}

namespace {

/// The file's status; throws ConfigError when it is not set or not there.
struct stat require_readable(const std::string& what, const std::string& path) {
  struct stat st {};
  if (path.empty())
    throw ConfigError("tls." + what + ": not set (TLS needs ca_file, cert_file and key_file)");
  if (::stat(path.c_str(), &st) != 0) throw ConfigError("tls." + what + ": " + path + ": no such file");
  return st;
}

void require_private_key(const std::string& path) {
  const struct stat st = require_readable("key_file", path);
  // As ssh does for its keys: a private key that others may read is no longer private.
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw ConfigError("tls.key_file: " + path + " has mode " + mode +
                      ": a private key must be readable by its owner only (chmod 600 " + path + ")");
  }
}

}  // namespace

std::shared_ptr<ssl::context> make_tls_context(const TlsSettings& s, TlsSide side) {
  require_readable("ca_file", s.ca_file);
  require_readable("cert_file", s.cert_file);
  require_private_key(s.key_file);
  auto ctx = std::make_shared<ssl::context>(side == TlsSide::kServer ? ssl::context::tls_server
                                                                     : ssl::context::tls_client);
  SSL_CTX* native = ctx->native_handle();
  SSL_CTX_set_min_proto_version(native, TLS1_3_VERSION);
  ERR_clear_error();
  const auto load = [&](const char* what, const std::string& path, bool ok) {
    if (!ok) throw ConfigError("tls." + std::string(what) + ": " + path + ": " + tls_error_text());
  };
  load("ca_file", s.ca_file, SSL_CTX_load_verify_locations(native, s.ca_file.c_str(), nullptr) == 1);
  load("cert_file", s.cert_file, SSL_CTX_use_certificate_chain_file(native, s.cert_file.c_str()) == 1);
  load("key_file", s.key_file,
       SSL_CTX_use_PrivateKey_file(native, s.key_file.c_str(), SSL_FILETYPE_PEM) == 1);
  load("key_file", s.key_file + " (against " + s.cert_file + ")", SSL_CTX_check_private_key(native) == 1);
  // Both sides present a certificate and neither talks to a peer without one the CA signed.
  SSL_CTX_set_verify(native, SSL_VERIFY_PEER | SSL_VERIFY_FAIL_IF_NO_PEER_CERT, nullptr);
  return ctx;
}

std::vector<std::string> certificate_identities(SSL* ssl) {
  std::vector<std::string> out;
  X509* cert = SSL_get0_peer_certificate(ssl);
  if (!cert) return out;
  char cn[256];
  if (X509_NAME_get_text_by_NID(X509_get_subject_name(cert), NID_commonName, cn, sizeof cn) > 0)
    out.emplace_back(cn);
  auto* names = static_cast<GENERAL_NAMES*>(X509_get_ext_d2i(cert, NID_subject_alt_name, nullptr, nullptr));
  for (int i = 0; names && i < sk_GENERAL_NAME_num(names); ++i) {
    const GENERAL_NAME* n = sk_GENERAL_NAME_value(names, i);
    if (n->type != GEN_DNS) continue;
    const auto* s = n->d.dNSName;
    std::string name(reinterpret_cast<const char*>(ASN1_STRING_get0_data(s)),
                     static_cast<std::size_t>(ASN1_STRING_length(s)));
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(std::move(name));
  }
  GENERAL_NAMES_free(names);
  return out;
}

void expect_peer_name(SSL* ssl, const std::string& name) {
  boost::system::error_code ec;
  boost::asio::ip::make_address(name, ec);
  X509_VERIFY_PARAM* param = SSL_get0_param(ssl);
  if (!ec) {
    X509_VERIFY_PARAM_set1_ip_asc(param, name.c_str());
  } else {
    X509_VERIFY_PARAM_set1_host(param, name.c_str(), 0);
    SSL_set_tlsext_host_name(ssl, name.c_str());
  }
}

std::shared_ptr<const TlsClient> make_tls_client(const TlsSettings& settings, const std::string& host) {
  if (!settings.enabled()) return nullptr;
  auto client = std::make_shared<TlsClient>();
  client->context = make_tls_context(settings, TlsSide::kClient);
  client->server_name = settings.server_name.empty() ? host : settings.server_name;
  return client;
}

}  // namespace forcelink
