#pragma once
// The byte stream under a FrameConnection: a TCP socket, or TLS over one (docs/SECURITY.md). The frame code
// is the same for both; socket options, the kernel's send queue and closing act on the TCP socket beneath.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <boost/asio.hpp>
#include <boost/asio/ssl.hpp>

namespace forcelink {

class NetStream {
 public:
  using tcp = boost::asio::ip::tcp;
  using TlsStream = boost::asio::ssl::stream<tcp::socket>;

  explicit NetStream(tcp::socket socket) : plain_(std::move(socket)) {}
  /// A TLS stream whose handshake is done; `identities`: the peer certificate's (certificate_identities).
  NetStream(std::unique_ptr<TlsStream> tls, std::vector<std::string> identities)
      : tls_(std::move(tls)), identities_(std::move(identities)) {}

  tcp::socket& socket() { return tls_ ? tls_->next_layer() : *plain_; }
  [[nodiscard]] bool is_tls() const { return tls_ != nullptr; }
  /// The TLS stream's OpenSSL object (nullptr in the clear): the own reader drives it while it holds the
  /// socket.
  [[nodiscard]] SSL* tls_native() { return tls_ ? tls_->native_handle() : nullptr; }
  [[nodiscard]] const std::vector<std::string>& peer_identities() const { return identities_; }

  template <class Buffer, class Handler>
  void async_read_some(const Buffer& buffer, Handler&& handler) {
    if (tls_)
      tls_->async_read_some(buffer, std::forward<Handler>(handler));
    else
      plain_->async_read_some(buffer, std::forward<Handler>(handler));
  }
  template <class Buffer, class Handler>
  void async_write(const Buffer& buffer, Handler&& handler) {
    if (tls_)
      boost::asio::async_write(*tls_, buffer, std::forward<Handler>(handler));
    else
      boost::asio::async_write(*plain_, buffer, std::forward<Handler>(handler));
  }

 private:
  std::optional<tcp::socket> plain_;
  std::unique_ptr<TlsStream> tls_;
  std::vector<std::string> identities_;
};

}  // namespace forcelink
