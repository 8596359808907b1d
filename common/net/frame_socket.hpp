#pragma once
// A blocking frame socket: connect, send a message, receive the next message with a timeout. The lockstep
// path uses it (one demand out, one feedback in, nothing to multiplex — a blocking read is the fastest way to
// wait), and so do the tests' scripted peers, which also need to send raw, deliberately broken bytes.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include <boost/asio.hpp>

#include "common/net/tls.hpp"
#include "common/net/tls_socket_bio.hpp"
#include "protocol/codec.hpp"

namespace forcelink {

struct ReceivedMessage {
  protocol::FrameHeader header;
  protocol::Message message;
};

class FrameSocket {
 public:
  using tcp = boost::asio::ip::tcp;

  /// Connects within `timeout` — and with `tls`, completes TLS within it, verifying the slave's
  /// certificate and name; throws NetworkError naming the endpoint (and OpenSSL's reason).
  FrameSocket(const tcp::endpoint& endpoint, std::chrono::milliseconds timeout,
              const TlsClient* tls = nullptr);
  FrameSocket(const FrameSocket&) = delete;
  FrameSocket& operator=(const FrameSocket&) = delete;

  /// Sends one message; returns its sequence number. Throws NetworkError.
  std::uint32_t send(const protocol::Message& m, std::uint8_t flags = 0);
  /// Sends bytes as they are (tests of malformed input).
  void send_raw(std::span<const std::uint8_t> bytes);
  /// The next message, or nothing on timeout. Throws ProtocolViolation on a bad frame (the message names the
  /// error) and NetworkError when the peer closes.
  std::optional<ReceivedMessage> receive(std::chrono::milliseconds timeout);

  /// Caps the kernel's receive buffer (SO_RCVBUF): a live view that wants the newest state, not a backlog.
  void set_receive_buffer(int bytes);
  /// While true, the kernel holds what is sent (TCP_CORK) and sends it together when it turns false: the
  /// tests that need several TLS records in one segment.
  void hold_sends(bool hold);

  void close();
  [[nodiscard]] bool peer_closed() const { return peer_closed_; }
  /// A TLS record was left half sent (a send timed out): nothing more can be sent on this stream.
  [[nodiscard]] bool torn() const { return tls_torn_; }
  /// The TLS cipher suite the handshake settled on ("" in the clear): AES-GCM where the CPU has AES-NI.
  [[nodiscard]] std::string tls_cipher() const { return ssl_ ? SSL_get_cipher_name(ssl_.get()) : ""; }
  /// The minor the handshake settled on: frames are encoded in its layout from then on.
  void set_peer_minor(std::uint8_t minor) { peer_minor_ = minor; }

 private:
  void handshake(const TlsClient& tls, std::chrono::milliseconds timeout, const std::string& where);
  /// Waits until OpenSSL's last call can go on (it wanted to read or to write), or the deadline.
  bool wait_tls(int ssl_result, std::uint64_t deadline_ns);
  std::size_t read_some(std::chrono::milliseconds timeout);  // 0: nothing within the timeout
  /// SO_RCVTIMEO, set only when it changes; a zero timeout leaves it (such a read does not wait).
  void set_receive_timeout(std::chrono::milliseconds timeout);
  /// A TLS send that makes no progress for this long fails: the peer is gone.
  static constexpr std::chrono::milliseconds kSendTimeout{5000};

  boost::asio::io_context io_;
  tcp::socket socket_;
  protocol::FrameDecoder decoder_;
  std::array<std::uint8_t, 4096> buf_{};
  std::size_t buf_begin_ = 0, buf_end_ = 0;
  std::array<std::uint8_t, protocol::kMaxFrameSize> out_{};
  std::uint32_t next_sequence_ = 0;
  std::uint8_t peer_minor_ = protocol::kVersionMinor;
  bool peer_closed_ = false;
  std::chrono::milliseconds receive_timeout_{-1};  // the SO_RCVTIMEO set last
  TlsRead tls_read_ = TlsRead::kBlock;             // how the TLS BIO's next read waits (read_some sets it)
  bool tls_torn_ = false;                          // a TLS record was left half sent
  // TLS: OpenSSL on the socket's descriptor itself (common/net/tls_socket_bio.hpp): non-blocking and waited
  // on with poll during the handshake, blocking with the socket's timeouts after it; nullptr in the clear.
  struct SslFree {
    void operator()(SSL* s) const { SSL_free(s); }
  };
  std::unique_ptr<SSL, SslFree>
      ssl_;  // a member, so that a handshake that throws in the constructor frees it
};

}  // namespace forcelink
