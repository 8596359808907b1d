#include "common/net/frame_connection.hpp"
#include "common/net/endpoint.hpp"

#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <openssl/err.h>
#include <openssl/ssl.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "common/net/tls.hpp"
#include "common/net/tls_socket_bio.hpp"
#include "common/rt/clock.hpp"

namespace forcelink {

namespace asio = boost::asio;

namespace {
// While the kernel holds too many unsent bytes, the writer looks again this often (a new frame to send looks
// at once): a timer, not EPOLLOUT, so that no edge can be missed.
constexpr std::chrono::milliseconds kRoomRetry{1};
}  // namespace

FrameConnection::FrameConnection(NetStream stream, std::chrono::milliseconds stall_timeout)
    : stream_(std::move(stream)),
      stall_timeout_(stall_timeout),
      stall_timer_(stream_.socket().get_executor()),
      room_timer_(stream_.socket().get_executor()),
      close_timer_(stream_.socket().get_executor()),
      direct_(encoder_, stall_timeout) {
  tcp::socket& socket = stream_.socket();
  boost::system::error_code ec;
  socket.set_option(tcp::no_delay(true), ec);  // one small frame per tick: never wait for Nagle
  // Wake a writer only when the unsent queue has drained below our bound (see pump()).
  const int lowat = kMaxUnsentBytes;
  ::setsockopt(socket.native_handle(), IPPROTO_TCP, TCP_NOTSENT_LOWAT, &lowat, sizeof lowat);
  const auto ep = socket.remote_endpoint(ec);
  peer_ = ec ? std::string("?") : endpoint_text(ep);
  last_frame_ns_ = monotonic_ns();
}

FrameConnection::~FrameConnection() {
  stop_own_reader();  // a connection dropped without a close: its reader thread ends with it
}

void FrameConnection::start(Handlers handlers) {
  handlers_ = std::move(handlers);
  read_more();
}

void FrameConnection::read_more() {
  if (closed_ || closing_) return;
  if (own_wanted_) {
    // The handover, once the Welcome is written (the direct writer opens then): no read is pending now, and
    // the decoder's state (a frame begun) goes on in the thread.
    if (direct_.is_open() && !own_reader_.joinable()) start_own_reader();
    return;
  }
  stream_.async_read_some(asio::buffer(read_buf_),
                          [self = shared_from_this()](const boost::system::error_code& ec, std::size_t n) {
                            self->on_read(ec, n);
                          });
}

void FrameConnection::on_read(const boost::system::error_code& ec, std::size_t n) {
  if (closed_ || closing_) return;  // closing: the receive side was shut on purpose, let the writes finish
  if (ec) {
    close(ec == asio::error::eof ? "peer closed the connection" : "read failed: " + ec.message());
    return;
  }
  consume({read_buf_.data(), n});
}

FrameConnection::Decoded FrameConnection::decode_next(std::span<const std::uint8_t>& in) {
  while (!in.empty()) {
    in = in.subspan(decoder_.feed(in));
    if (decoder_.status() == protocol::FrameDecoder::Status::kError)
      return {Decoded::kError,
              decoder_.header(),
              {},
              decoder_.error(),
              std::string(protocol::describe(decoder_.error()))};
    if (decoder_.status() != protocol::FrameDecoder::Status::kFrameReady) break;
    last_frame_ns_.store(monotonic_ns(), std::memory_order_relaxed);
    protocol::DecodeResult r = protocol::decode(decoder_.header(), decoder_.payload());
    const protocol::FrameHeader header = decoder_.header();
    decoder_.next();
    if (r.ignored) continue;
    if (r.error != protocol::ProtocolError::kNone)
      return {
          Decoded::kError, header, {}, r.error, std::string(protocol::describe(r.error)) + ": " + r.detail};
    return {Decoded::kMessage, header, std::move(r.message)};
  }
  return {};
}

void FrameConnection::consume(std::span<const std::uint8_t> in) {
  while (!in.empty() && !closed_ && !closing_) {
    if (ordered_size_ == kOrderedCapacity) {
      // Every lockstep answer slot is taken: read on once the peer has taken some (TCP holds the rest).
      reading_paused_ = true;
      unread_ = in;
      return;
    }
    Decoded d = decode_next(in);
    if (d.kind == Decoded::kMore) break;
    if (d.kind == Decoded::kError) return on_protocol_error(d);
    handlers_.on_message(d.header, std::move(d.message));
  }
  read_more();
}

void FrameConnection::on_protocol_error(const Decoded& d) {
  handlers_.on_error(d.error, d.detail, d.header);
  if (!closing_) close("protocol error: " + d.detail);
}

void FrameConnection::read_on_own_thread(DemandHandler on_demand) {
  if (closed_ || closing_) return;
  own_on_demand_ = std::move(on_demand);
  own_wanted_ = true;
  // The answers go out as direct frames once everything queued (the Welcome) is written; over TLS too,
  // where the own reader holds the stream (enable_direct() is the real-time loop's, in the clear only).
  direct_wanted_ = true;
  pump();
}

void FrameConnection::start_own_reader() {
  // The socket leaves the io thread's reactor while the thread reads it. Registered, every demand's arrival
  // would also wake the io thread's epoll_wait (the edge fires whoever reads), a second thread woken per
  // round trip: on a machine whose cores are busy, that wake-up took a core from the round trip
  // (docs/LATENCY.md, "Where the cores-awake cost went"). No operation is pending here, so none is cancelled.
  tcp::socket& socket = stream_.socket();
  // Read on by the io thread instead. Over TLS the direct writer closes too: without the own reader it has no
  // SSL of its own, and a frame written past Asio's stream would be clear bytes in a TLS stream.
  const auto io_thread_reads_on = [this] {
    own_wanted_ = false;
    if (stream_.is_tls()) {
      direct_wanted_ = false;
      direct_.close();
    }
    read_more();
  };
  if (stream_.is_tls() && !tls_onto_socket()) return io_thread_reads_on();  // Asio's TLS holds input
  boost::system::error_code ec;
  own_protocol_ = socket.local_endpoint(ec).protocol();
  const int fd = ec ? -1 : socket.release(ec);
  if (ec || fd < 0) {  // the socket stays the io thread's, read by its reactor as before
    tls_back_to_asio();
    return io_thread_reads_on();
  }
  own_fd_ = fd;
  own_reader_ = std::thread([this, fd, weak = weak_from_this()] { own_read_loop(fd, weak); });
}

bool FrameConnection::tls_onto_socket() {
  // Asio's TLS runs OpenSSL on a memory BIO pair that its io thread feeds. The own reader swaps in a BIO on
  // the descriptor itself (one recv per record, one send per answer) and keeps the pair to give back; only
  // when nothing waits in the pair or in OpenSSL, so that no byte is left behind on either side.
  SSL* ssl = stream_.tls_native();
  BIO* pair = SSL_get_rbio(ssl);
  if (!pair || SSL_has_pending(ssl) || BIO_ctrl_pending(pair) > 0 || BIO_ctrl_wpending(pair) > 0)
    return false;
  BIO* on_socket = make_tls_socket_bio(stream_.socket().native_handle(), &own_tls_read_);
  if (!on_socket) return false;
  BIO_up_ref(pair);  // SSL_set_bio lets go of the pair's references: this one keeps it
  own_tls_pair_ = pair;
  SSL_set_bio(ssl, on_socket, on_socket);
  SSL_set_read_ahead(ssl, 1);  // a whole record, header and body, in one recv
  direct_.use_tls(ssl);
  return true;
}

void FrameConnection::tls_back_to_asio() {
  if (!own_tls_pair_) return;
  direct_.use_tls(nullptr);
  SSL_set_read_ahead(stream_.tls_native(), 0);  // what it read ahead stays in OpenSSL, read first
  SSL_set_bio(stream_.tls_native(), own_tls_pair_, own_tls_pair_);  // takes our reference; frees the other
  own_tls_pair_ = nullptr;
}

ssize_t FrameConnection::own_receive(int fd) {
  if (!own_tls_pair_) return ::recv(fd, read_buf_.data(), read_buf_.size(), 0);
  SSL* ssl = stream_.tls_native();
  if (const DirectWriter::TlsFailure w = direct_.tls_failure(); w.ssl_error != 0) {
    // The last answer could not be written: its reason, still in this thread's queue, is the close's.
    own_tls_failure_ = "an answer could not be written: " + tls_failure_text(w.ssl_error, w.saved_errno);
    errno = EPROTO;
    return -1;
  }
  std::size_t n = 0;
  ERR_clear_error();
  errno = 0;
  const int r = SSL_read_ex(ssl, read_buf_.data(), read_buf_.size(), &n);
  if (r == 1) return static_cast<ssize_t>(n);
  const int saved_errno = errno;
  const int e = SSL_get_error(ssl, r);
  switch (e) {
    case SSL_ERROR_WANT_READ:
    case SSL_ERROR_WANT_WRITE:
      errno = EAGAIN;  // SO_RCVTIMEO's look at the stop flag, or a signal
      return -1;
    case SSL_ERROR_ZERO_RETURN:
      return 0;  // close_notify
    case SSL_ERROR_SYSCALL:
      if (saved_errno == 0 && ERR_peek_error() == 0) return 0;  // the peer closed without close_notify
      [[fallthrough]];
    default:  // a bad record, an alert, the descriptor's error: the close says OpenSSL's reason (or errno's)
      own_tls_failure_ = tls_failure_text(e, saved_errno);
      errno = EPROTO;
      return -1;
  }
}

int FrameConnection::descriptor() noexcept {
  return own_fd_ >= 0 ? own_fd_ : stream_.socket().native_handle();
}

template <class F>
void FrameConnection::post_to_io(const std::weak_ptr<FrameConnection>& weak, F f) {
  asio::post(stream_.socket().get_executor(), [weak, f = std::move(f)]() mutable {
    if (auto self = weak.lock(); self && !self->closed_) f(*self);
  });
}

void FrameConnection::own_read_loop(int fd, std::weak_ptr<FrameConnection> weak) {
  // Blocking, as the floor's echo thread: one recv per wait. The io thread does nothing on the socket until
  // it has joined this thread, so the flag it set (Asio reads non-blocking) is restored before it does.
  const int flags = ::fcntl(fd, F_GETFL);
  ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  timeval look{0, 200'000};  // wakes to see own_stop_ even if the wake-up (shutdown) is missed
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &look, sizeof look);
  // A TLS answer is a blocking send (no MSG_DONTWAIT through OpenSSL): bounded, so write_answer() can look
  // at the stop flag and the stall while the peer takes nothing.
  timeval room{0, 10'000}, unbounded{0, 0};
  if (own_tls_pair_) ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &room, sizeof room);
  while (!own_stop_.load(std::memory_order_acquire)) {
    const ssize_t n = own_receive(fd);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) continue;
    if (own_stop_.load(std::memory_order_acquire)) break;  // the io thread woke it to end it
    if (n <= 0) {
      std::string why = n == 0 ? "peer closed the connection"
                               : "read failed: " + (own_tls_failure_.empty() ? std::string(std::strerror(errno))
                                                                             : own_tls_failure_);
      post_to_io(weak, [why = std::move(why)](FrameConnection& c) { c.close(why); });
      break;
    }
    if (!own_consume({read_buf_.data(), static_cast<std::size_t>(n)}, weak)) break;
  }
  if (own_tls_pair_) ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &unbounded, sizeof unbounded);
  ::fcntl(fd, F_SETFL, flags);
}

bool FrameConnection::own_consume(std::span<const std::uint8_t> in,
                                  const std::weak_ptr<FrameConnection>& weak) {
  while (!in.empty()) {
    if (own_stop_.load(std::memory_order_acquire)) return false;
    Decoded d = decode_next(in);
    if (d.kind == Decoded::kMore) break;
    if (d.kind == Decoded::kError) {
      post_to_io(weak, [d = std::move(d)](FrameConnection& c) {
        if (c.closing_) return;
        c.stop_own_reader();
        c.on_protocol_error(d);
      });
      return false;
    }
    if (const auto* demand = std::get_if<protocol::ForceDemand>(&d.message)) {
      own_on_demand_(d.header, *demand);
      continue;
    }
    // Anything else is rare (a Bye, a Heartbeat, a message a master may not send): the io thread's.
    const bool bye = std::holds_alternative<protocol::Bye>(d.message);
    post_to_io(weak, [d = std::move(d)](FrameConnection& c) mutable {
      if (!c.closing_) c.handlers_.on_message(d.header, std::move(d.message));
    });
    // A Bye is the last frame a receiver reads (docs/PROTOCOL.md): demands after it get no answer.
    if (bye) return false;
  }
  return true;
}

bool FrameConnection::peer_closed_its_end() noexcept {
  if (closed_) return true;
  tcp_info info{};
  socklen_t length = sizeof info;
  if (::getsockopt(descriptor(), IPPROTO_TCP, TCP_INFO, &info, &length) != 0) return true;
  return info.tcpi_state == TCP_CLOSE_WAIT || info.tcpi_state == TCP_LAST_ACK || info.tcpi_state == TCP_CLOSE;
}

void FrameConnection::stop_own_reader() {
  if (!own_reader_.joinable()) return;
  own_stop_.store(true, std::memory_order_release);
  ::shutdown(descriptor(), SHUT_RD);  // wakes its recv
  own_reader_.join();
  tls_back_to_asio();
  if (own_fd_ < 0) return;
  // Back into the reactor, for the writes and the close that follow.
  boost::system::error_code ec;
  stream_.socket().assign(own_protocol_, own_fd_, ec);
  if (ec) ::close(own_fd_);  // never left open unowned: what follows meets a closed socket and says so
  own_fd_ = -1;
}

void FrameConnection::resume_reading() {
  if (!reading_paused_ || ordered_size_ == kOrderedCapacity || closed_) return;
  reading_paused_ = false;
  consume(std::exchange(unread_, {}));
}

void FrameConnection::send_control(const protocol::Message& m) {
  if (closed_ || closing_) return;
  if (!leave_direct()) return;
  if (control_.size() >= kMaxControlQueue) {
    close_hard("peer does not read: control queue full");
    return;
  }
  control_.push_back(m);
  pump();
}

void FrameConnection::send_stream(const protocol::Message& m) {
  if (closed_ || closing_) return;
  if (!leave_direct()) return;
  if (have_latest_) ++replaced_;
  latest_ = m;  // same alternative as before: a copy, no allocation
  have_latest_ = true;
  pump();
}

void FrameConnection::send_answer(const protocol::Message& m) {
  if (closed_ || closing_) return;
  if (!leave_direct()) return;
  if (ordered_size_ == kOrderedCapacity) {  // reading pauses before this can happen; never drop an answer
    close_hard("lockstep answer queue overflow");
    return;
  }
  ordered_[(ordered_head_ + ordered_size_++) % kOrderedCapacity] = m;
  pump();
}

int FrameConnection::unsent_bytes() const {
  return unsent_bytes_of(const_cast<FrameConnection*>(this)->descriptor());
}

void FrameConnection::pump() {
  if (writing_ || closed_) return;
  if (control_.empty() && ordered_size_ == 0 && !have_latest_) {
    blocked_since_ns_ = 0;
    if (closing_) return close(close_reason_);
    if (direct_wanted_ && !direct_.is_open()) {
      direct_.open(stream_.socket().native_handle());
      watch_direct();
      if (own_wanted_) read_more();  // the own reader waited for the Welcome to be written
    }
    return;
  }
  if (unsent_bytes() >= kMaxUnsentBytes) {
    // The network (or the peer) is behind: keep the frame here, where a newer one may still replace it.
    if (blocked_since_ns_ == 0) blocked_since_ns_ = monotonic_ns();
    retry_when_room();
    watch_stall();
    return;
  }
  if (!control_.empty()) {
    const protocol::Message m = std::move(control_.front());
    control_.pop_front();
    write_message(m);
  } else if (ordered_size_ != 0) {
    const std::size_t at = ordered_head_;
    ordered_head_ = (ordered_head_ + 1) % kOrderedCapacity;
    --ordered_size_;
    write_message(ordered_[at]);
  } else {
    have_latest_ = false;
    write_message(latest_);
  }
}

void FrameConnection::write_message(const protocol::Message& m) {
  const bool stream =
      std::holds_alternative<protocol::EnvFeedback>(m) || std::holds_alternative<protocol::ForceDemand>(m) ||
      std::holds_alternative<protocol::KeepAlive>(m);
  std::size_t n = 0;
  if (stream) {
    n = encoder_.encode(m, stream_out_);
  } else {
    // Control frames are rare and up to 64 kB: encode in one scratch buffer per thread, keep only the frame.
    thread_local std::vector<std::uint8_t> scratch(protocol::kMaxFrameSize);
    n = encoder_.encode(m, scratch);
    control_out_.assign(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(n));
  }
  if (n == 0) return pump();  // a field over its maximum: never put a frame we could not encode right
  write(stream ? asio::buffer(stream_out_.data(), n) : asio::buffer(control_out_));
}

void FrameConnection::write(asio::const_buffer out) {
  writing_ = true;
  if (blocked_since_ns_ == 0) blocked_since_ns_ = monotonic_ns();
  stream_.async_write(out, [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
    self->writing_ = false;
    self->blocked_since_ns_ = 0;
    if (ec) {
      self->close("write failed: " + ec.message());
      return;
    }
    self->resume_reading();
    self->pump();
  });
  if (writing_) watch_stall();  // the write did not complete at once
}

void FrameConnection::retry_when_room() {
  if (room_timer_armed_) return;
  room_timer_armed_ = true;
  room_timer_.expires_after(kRoomRetry);
  room_timer_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
    self->room_timer_armed_ = false;
    if (!ec) self->pump();
  });
}

void FrameConnection::watch_stall() {
  if (stall_timer_armed_ || closed_) return;
  stall_timer_armed_ = true;
  stall_timer_.expires_after(stall_timeout_);
  stall_timer_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
    self->stall_timer_armed_ = false;
    if (ec || self->closed_ || self->blocked_since_ns_ == 0) return;
    const auto blocked = std::chrono::nanoseconds(monotonic_ns() - self->blocked_since_ns_);
    if (blocked >= self->stall_timeout_) {
      self->close_hard(
          "peer does not read: nothing could be written for " +
          std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(blocked).count()) + " ms");
      return;
    }
    self->watch_stall();  // blocked again since the timer was armed: look once more when that is due
  });
}

void FrameConnection::enable_direct() {
  if (stream_.is_tls() || closed_ || closing_) return;
  direct_wanted_ = true;
  pump();
}

bool FrameConnection::leave_direct() {
  // The io thread takes the socket back, for good: a reader thread ends (and with it the reading, which only
  // closes follow), one not yet started never starts.
  stop_own_reader();
  own_wanted_ = false;
  if (!direct_wanted_) return true;
  direct_wanted_ = false;
  if (direct_.close()) {
    close_hard("a direct frame was left half written");
    return false;
  }
  return true;
}

void FrameConnection::watch_direct() {
  // The writer thread cannot arm a timer: the io thread looks at its progress a few times per stall timeout.
  stall_timer_.expires_after(stall_timeout_ / 8);
  stall_timer_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
    if (ec || self->closed_ || !self->direct_open()) return;
    const std::uint64_t since = self->direct_.blocked_since_ns();
    const auto blocked = std::chrono::nanoseconds(since == 0 ? 0 : monotonic_ns() - since);
    if (blocked >= self->stall_timeout_)
      return self->close_hard(
          "peer does not read: no frame could be written for " +
          std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(blocked).count()) + " ms");
    self->watch_direct();
  });
}

void FrameConnection::close_after_flush(const std::string& why) {
  if (closed_ || closing_) return;
  // A frame the direct writer left half written cannot be followed by a Bye: the stream is torn.
  if (!leave_direct()) return;
  closing_ = true;
  close_reason_ = why;
  boost::system::error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_receive, ec);
  close_timer_.expires_after(kCloseDeadline);
  close_timer_.async_wait([self = shared_from_this()](const boost::system::error_code& e) {
    if (!e)
      self->close_hard(self->close_reason_ + " (peer did not take the last frames within " +
                       std::to_string(kCloseDeadline.count()) + " ms)");
  });
  pump();
}

void FrameConnection::close_hard(const std::string& why) {
  if (closed_) return;
  stop_own_reader();  // the socket back from the own reader: the linger below is set on it
  // Unsent bytes for a dead peer would keep the kernel's socket alive for minutes: drop them (RST).
  boost::system::error_code ec;
  stream_.socket().set_option(asio::socket_base::linger(true, 0), ec);
  close(why);
}

void FrameConnection::close(const std::string& why) {
  if (closed_) return;
  stop_own_reader();
  direct_wanted_ = false;
  direct_.close();  // before the descriptor closes: no direct write may meet it closed, or reused
  closed_ = true;
  control_.clear();
  ordered_size_ = 0;
  have_latest_ = false;
  stall_timer_.cancel();
  room_timer_.cancel();
  close_timer_.cancel();
  boost::system::error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
  stream_.socket().close(ec);
  auto on_close = std::move(handlers_.on_close);
  handlers_.on_close = nullptr;
  if (on_close) on_close(why);
}

}  // namespace forcelink
