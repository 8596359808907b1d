#pragma once
// Certificates for the TLS tests, made with OpenSSL's API in a folder of their own: a lab CA and leaves it
// signs, with any name and any validity — including the broken ones (expired, not yet valid, another CA's,
// the wrong host) that scripts/certs, rightly, cannot make.
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509v3.h>

#include "common/net/tls.hpp"

namespace forcelink::testing {

class TestCa {
 public:
  TestCa(std::filesystem::path dir, const std::string& name) : dir_(std::move(dir)), name_(name) {
    std::filesystem::create_directories(dir_);
    key_ = new_key();
    cert_ = make(name, key_.get(), nullptr, {}, -60, 86400, true);
    write_cert(cert_.get(), ca_file());
  }
  [[nodiscard]] std::string ca_file() const { return (dir_ / (name_ + "-ca.pem")).string(); }

  /// A leaf signed by this CA: CN `cn`, SAN entries ("DNS:x" or "IP:a.b.c.d"), valid from now + from_s to
  /// now + to_s. Returns the settings that use it with this CA (as the verifier's trust, too).
  TlsSettings leaf(const std::string& cn, const std::vector<std::string>& san, long from_s = -60,
                   long to_s = 3600, const std::string& trust = "") {
    auto key = new_key();
    auto cert = make(cn, key.get(), this, san, from_s, to_s, false);
    TlsSettings s;
    s.ca_file = trust.empty() ? ca_file() : trust;
    s.cert_file = (dir_ / (name_ + "-" + cn + ".pem")).string();
    s.key_file = (dir_ / (name_ + "-" + cn + ".key")).string();
    write_cert(cert.get(), s.cert_file);
    std::FILE* f = std::fopen(s.key_file.c_str(), "w");
    PEM_write_PrivateKey(f, key.get(), nullptr, nullptr, 0, nullptr, nullptr);
    std::fclose(f);
    ::chmod(s.key_file.c_str(), 0600);
    return s;
  }

 private:
  using Key = std::unique_ptr<EVP_PKEY, decltype(&EVP_PKEY_free)>;
  using Cert = std::unique_ptr<X509, decltype(&X509_free)>;

  static Key new_key() { return Key(EVP_EC_gen("P-256"), EVP_PKEY_free); }

  Cert make(const std::string& cn, EVP_PKEY* key, const TestCa* issuer, const std::vector<std::string>& san,
            long from_s, long to_s, bool ca) {
    Cert x(X509_new(), X509_free);
    X509_set_version(x.get(), 2);
    ASN1_INTEGER_set(X509_get_serialNumber(x.get()), ++serial_);
    X509_gmtime_adj(X509_getm_notBefore(x.get()), from_s);
    X509_gmtime_adj(X509_getm_notAfter(x.get()), to_s);
    X509_set_pubkey(x.get(), key);
    X509_NAME* name = X509_get_subject_name(x.get());
    X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>(cn.c_str()),
                               -1, -1, 0);
    X509_set_issuer_name(x.get(), issuer ? X509_get_subject_name(issuer->cert_.get()) : name);
    X509V3_CTX ctx;
    X509V3_set_ctx(&ctx, issuer ? issuer->cert_.get() : x.get(), x.get(), nullptr, nullptr, 0);
    const auto add = [&](int nid, const std::string& value) {
      X509_EXTENSION* e = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value.c_str());
      X509_add_ext(x.get(), e, -1);
      X509_EXTENSION_free(e);
    };
    add(NID_basic_constraints, ca ? "critical,CA:TRUE" : "CA:FALSE");
    if (ca) add(NID_key_usage, "critical,keyCertSign,cRLSign");
    std::string list;
    for (const auto& s : san) list += (list.empty() ? "" : ",") + s;
    if (!list.empty()) add(NID_subject_alt_name, list);
    X509_sign(x.get(), issuer ? issuer->key_.get() : key, EVP_sha256());
    return x;
  }
  static void write_cert(X509* x, const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    PEM_write_X509(f, x);
    std::fclose(f);
  }

  std::filesystem::path dir_;
  std::string name_;
  Key key_{nullptr, EVP_PKEY_free};
  Cert cert_{nullptr, X509_free};
  inline static long serial_ = 0;
};

/// A lab as scripts/certs makes one, in a temporary folder: a CA, the slave's certificate for localhost and
/// 127.0.0.1, a controller "ctl" and an observer "obs" (and "nobody", signed but granted nothing).
class TlsLab {
 public:
  TlsLab()
      : dir_(std::filesystem::temp_directory_path() /
             ("forcelink_tls_" + std::to_string(::getpid()) + "_" + std::to_string(++count_))),
        ca_(dir_, "lab") {
    slave_ = ca_.leaf("slave", {"DNS:localhost", "IP:127.0.0.1"});
  }
  ~TlsLab() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TlsLab(const TlsLab&) = delete;
  TlsLab& operator=(const TlsLab&) = delete;

  TestCa& ca() { return ca_; }
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }
  /// The slave's TLS section: its certificate, "ctl" may control and "obs" observe.
  [[nodiscard]] TlsSettings slave_settings() const { return slave_; }
  /// A client of this lab with the certificate CN = name, verifying the slave as 127.0.0.1.
  std::shared_ptr<const TlsClient> client(const std::string& name) {
    return make_tls_client(ca_.leaf(name, {"DNS:" + name}), "127.0.0.1");
  }

 private:
  std::filesystem::path dir_;
  TestCa ca_;
  TlsSettings slave_;
  inline static int count_ = 0;
};

}  // namespace forcelink::testing
