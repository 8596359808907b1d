#include "common/net/frame_socket.hpp"
#include "common/net/endpoint.hpp"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>

#include <cerrno>
#include <system_error>

#include <openssl/err.h>
#include <openssl/ssl.h>

#include "common/error.hpp"
#include "common/net/tls_hint.hpp"
#include "common/net/tls_socket_bio.hpp"
#include "common/rt/clock.hpp"

namespace forcelink {

namespace asio = boost::asio;

namespace {
std::uint64_t deadline_after(std::chrono::milliseconds t) {
  return monotonic_ns() + static_cast<std::uint64_t>(t.count()) * 1'000'000ull;
}
int ms_until(std::uint64_t deadline_ns) {
  const std::uint64_t now = monotonic_ns();
  return now >= deadline_ns ? 0 : static_cast<int>((deadline_ns - now + 999'999ull) / 1'000'000ull);
}
}  // namespace

FrameSocket::FrameSocket(const tcp::endpoint& endpoint, std::chrono::milliseconds timeout,
                         const TlsClient* tls)
    : socket_(io_) {
  const std::string where = endpoint_text(endpoint);
  boost::system::error_code ec;
  socket_.open(endpoint.protocol(), ec);
  if (ec) throw NetworkError("cannot open a socket for " + where + ": " + ec.message());
  // A non-blocking connect raced against poll(): a dead host costs `timeout`, not the kernel's minutes.
  socket_.non_blocking(true, ec);
  socket_.connect(endpoint, ec);
  if (ec == asio::error::would_block || ec == asio::error::in_progress) {
    pollfd p{socket_.native_handle(), POLLOUT, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) != 1)
      throw NetworkError("cannot connect to " + where + ": timed out after " +
                         std::to_string(timeout.count()) + " ms");
    int err = 0;
    socklen_t len = sizeof err;
    ::getsockopt(socket_.native_handle(), SOL_SOCKET, SO_ERROR, &err, &len);
    ec = boost::system::error_code(err, boost::system::system_category());
  }
  if (ec) throw NetworkError("cannot connect to " + where + ": " + ec.message());
  socket_.set_option(tcp::no_delay(true), ec);
  if (tls) {
    handshake(*tls, timeout, where);  // non-blocking: its waits are poll()'s, within the timeout
    // Over TLS a send is bounded: a peer that takes nothing for kSendTimeout is gone (SO_SNDTIMEO ends the
    // blocking send). The clear socket's blocking write has no bound, as before.
    const timeval send_bound{static_cast<time_t>(kSendTimeout.count() / 1000),
                             static_cast<suseconds_t>(kSendTimeout.count() % 1000 * 1000)};
    ::setsockopt(socket_.native_handle(), SOL_SOCKET, SO_SNDTIMEO, &send_bound, sizeof send_bound);
  }
  // Blocking from here on, in the clear and over TLS alike: a receive is one recv that waits (SO_RCVTIMEO),
  // a send one send (TLS: no poll() before each, as when the descriptor stayed non-blocking).
  socket_.non_blocking(false, ec);
}

void FrameSocket::handshake(const TlsClient& tls, std::chrono::milliseconds timeout,
                            const std::string& where) {
  ssl_.reset(SSL_new(tls.context->native_handle()));
  if (!ssl_) throw NetworkError("TLS with " + where + ": " + tls_error_text());
  // Our BIO sends with MSG_NOSIGNAL (no SIGPIPE to hold off per frame); read-ahead takes a whole record,
  // header and body, in one recv where OpenSSL would make two.
  BIO* bio = make_tls_socket_bio(socket_.native_handle(), &tls_read_);
  if (!bio) throw NetworkError("TLS with " + where + ": " + tls_error_text());
  SSL_set_bio(ssl_.get(), bio, bio);
  SSL_set_read_ahead(ssl_.get(), 1);
  expect_peer_name(ssl_.get(), tls.server_name);  // the slave's certificate must name the host we meant
  const std::uint64_t deadline = deadline_after(timeout);
  ERR_clear_error();
  for (;;) {
    const int r = SSL_connect(ssl_.get());
    const int saved_errno = errno;
    if (r == 1) return;
    if (wait_tls(r, deadline)) continue;
    const int e = SSL_get_error(ssl_.get(), r);
    std::string why = e == SSL_ERROR_WANT_READ || e == SSL_ERROR_WANT_WRITE
                          ? "timed out after " + std::to_string(timeout.count()) + " ms"
                          : tls_failure_text(e, saved_errno);
    why += peer_certificate_note(ssl_.get());
    why += plain_peer_hint(why);
    throw NetworkError("TLS handshake with " + where + " failed: " + why);
  }
}

bool FrameSocket::wait_tls(int ssl_result, std::uint64_t deadline_ns) {
  const int e = SSL_get_error(ssl_.get(), ssl_result);
  if (e != SSL_ERROR_WANT_READ && e != SSL_ERROR_WANT_WRITE) return false;
  pollfd p{socket_.native_handle(), static_cast<short>(e == SSL_ERROR_WANT_READ ? POLLIN : POLLOUT), 0};
  return ::poll(&p, 1, ms_until(deadline_ns)) == 1;
}

std::uint32_t FrameSocket::send(const protocol::Message& m, std::uint8_t flags) {
  const std::uint32_t seq = next_sequence_++;
  const std::size_t n = protocol::encode(m, {seq, monotonic_ns(), flags, peer_minor_}, out_);
  if (n == 0) throw ProtocolViolation("cannot encode message: a field exceeds its maximum");
  send_raw(std::span<const std::uint8_t>(out_.data(), n));
  return seq;
}

void FrameSocket::send_raw(std::span<const std::uint8_t> bytes) {
  if (ssl_) {
    // One record per call, sent whole: a send that SO_SNDTIMEO ended is a peer that takes nothing. A record
    // left half sent is a torn stream: no later frame (a Bye) may be written after it, nor close_notify.
    if (tls_torn_) throw NetworkError("send failed: an earlier frame was left half sent");
    ERR_clear_error();
    while (!bytes.empty()) {
      std::size_t written = 0;
      errno = 0;
      const int r = SSL_write_ex(ssl_.get(), bytes.data(), bytes.size(), &written);
      if (r != 1) {
        const int saved_errno = errno;
        tls_torn_ = true;
        const int e = SSL_get_error(ssl_.get(), r);
        throw NetworkError(std::string("send failed: ") +
                           (e == SSL_ERROR_WANT_WRITE
                                ? "the peer took nothing for " + std::to_string(kSendTimeout.count()) + " ms"
                                : tls_failure_text(e, saved_errno)));
      }
      bytes = bytes.subspan(written);
    }
    return;
  }
  boost::system::error_code ec;
  asio::write(socket_, asio::buffer(bytes.data(), bytes.size()), ec);
  if (ec) throw NetworkError("send failed: " + ec.message());
}

std::optional<ReceivedMessage> FrameSocket::receive(std::chrono::milliseconds timeout) {
  const std::uint64_t deadline = deadline_after(timeout);
  for (;;) {
    while (buf_begin_ < buf_end_) {
      buf_begin_ +=
          decoder_.feed(std::span<const std::uint8_t>(buf_.data() + buf_begin_, buf_end_ - buf_begin_));
      if (decoder_.status() == protocol::FrameDecoder::Status::kError)
        throw ProtocolViolation(std::string("bad frame from peer: ") +
                                std::string(protocol::describe(decoder_.error())));
      if (decoder_.status() == protocol::FrameDecoder::Status::kFrameReady) {
        protocol::DecodeResult r = protocol::decode(decoder_.header(), decoder_.payload());
        ReceivedMessage out{decoder_.header(), std::move(r.message)};
        decoder_.next();
        if (r.ignored) continue;
        if (r.error != protocol::ProtocolError::kNone)
          throw ProtocolViolation("bad message from peer: " + std::string(protocol::describe(r.error)) +
                                  ": " + r.detail);
        return out;
      }
    }
    // A zero or spent timeout still takes bytes that are already waiting.
    const std::size_t n = read_some(std::chrono::milliseconds(ms_until(deadline)));
    if (n == 0) return std::nullopt;
    buf_begin_ = 0;
    buf_end_ = n;
  }
}

void FrameSocket::set_receive_timeout(std::chrono::milliseconds timeout) {
  if (timeout.count() <= 0 || timeout == receive_timeout_) return;  // a zero timeout does not wait at all
  const timeval tv{static_cast<time_t>(timeout.count() / 1000),
                   static_cast<suseconds_t>(timeout.count() % 1000 * 1000)};
  ::setsockopt(socket_.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  receive_timeout_ = timeout;
}

std::size_t FrameSocket::read_some(std::chrono::milliseconds timeout) {
  const auto closed = [&](const std::string& why) {
    peer_closed_ = true;
    throw NetworkError(why);
  };
  if (ssl_) {
    // OpenSSL may hold decrypted bytes the descriptor no longer shows, so it is asked first; a record half
    // arrived is waited for within the same deadline. Each wait is one recv (read-ahead: a whole record).
    // Each SSL_read waits in its first recv only (kBlockOnce): a record's later pieces are waited for here,
    // within what is left of the deadline, not a whole SO_RCVTIMEO each.
    const std::uint64_t deadline = deadline_after(timeout);
    const bool waits = timeout.count() > 0;
    set_receive_timeout(timeout);
    ERR_clear_error();
    for (;;) {
      tls_read_ = waits ? TlsRead::kBlockOnce : TlsRead::kNoWait;
      std::size_t n = 0;
      errno = 0;
      const int r = SSL_read_ex(ssl_.get(), buf_.data(), buf_.size(), &n);
      if (r == 1) return n;
      const int saved_errno = errno;
      const int e = SSL_get_error(ssl_.get(), r);
      const bool ended = e == SSL_ERROR_ZERO_RETURN || (e == SSL_ERROR_SYSCALL && saved_errno == 0 && ERR_peek_error() == 0);
      if (ended) closed("peer closed the connection");
      if (e != SSL_ERROR_WANT_READ && e != SSL_ERROR_WANT_WRITE)
        closed("receive failed: " + tls_failure_text(e, saved_errno));
      const std::chrono::milliseconds left(ms_until(deadline));
      if (!waits || left.count() == 0) return 0;
      set_receive_timeout(left);
    }
  }
  // One system call per wait, as the floor's: a blocking recv whose timeout is the socket's own (SO_RCVTIMEO,
  // set again only when it changes); a zero timeout takes what is there.
  const int fd = socket_.native_handle();
  set_receive_timeout(timeout);
  const ssize_t n = ::recv(fd, buf_.data(), buf_.size(), timeout.count() > 0 ? 0 : MSG_DONTWAIT);
  if (n > 0) return static_cast<std::size_t>(n);
  if (n == 0) closed("peer closed the connection");
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
  closed("receive failed: " + std::system_category().message(errno));
  return 0;
}

void FrameSocket::set_receive_buffer(int bytes) {
  boost::system::error_code ec;
  socket_.set_option(boost::asio::socket_base::receive_buffer_size(bytes), ec);
}

void FrameSocket::hold_sends(bool hold) {
  const int on = hold ? 1 : 0;
  ::setsockopt(socket_.native_handle(), IPPROTO_TCP, TCP_CORK, &on, sizeof on);
}

void FrameSocket::close() {
  if (ssl_ && !tls_torn_) SSL_shutdown(ssl_.get());  // close_notify, best effort: the socket closes next
  boost::system::error_code ec;
  socket_.shutdown(tcp::socket::shutdown_both, ec);
  socket_.close(ec);
}

}  // namespace forcelink
