#include "common/net/direct_writer.hpp"

#include <linux/sockios.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>

#include <cerrno>
#include <thread>

#include <openssl/err.h>

namespace forcelink {

int unsent_bytes_of(int fd) noexcept {
  int unsent = 0;
  // Under TLS these are the encrypted bytes: each frame a record, 22 bytes more than in the clear.
  if (::ioctl(fd, SIOCOUTQNSD, &unsent) != 0) return 0;
  return unsent;
}

void DirectWriter::open(int fd) noexcept {
  std::lock_guard hold(mutex_);
  fd_ = fd;
  on_.store(true, std::memory_order_release);
}

bool DirectWriter::close() noexcept {
  std::lock_guard hold(mutex_);
  on_.store(false, std::memory_order_release);
  return begin_ != end_;
}

void DirectWriter::use_tls(SSL* ssl) noexcept {
  std::lock_guard hold(mutex_);
  ssl_ = ssl;
}

DirectWriter::Put DirectWriter::put() noexcept {
  if (ssl_) {
    // The record whole, or retried with the same bytes (OpenSSL's rule) until it is.
    if (tls_failure_.ssl_error != 0) return Put::kFailed;  // the stream is over; its reason kept in the queue
    std::size_t written = 0;
    ERR_clear_error();
    errno = 0;
    const int r = SSL_write_ex(ssl_, out_.data() + begin_, end_ - begin_, &written);
    const int saved_errno = errno;
    if (r == 1) begin_ += written;
    if (begin_ == end_) return Put::kDone;
    const int e = SSL_get_error(ssl_, r);
    if (e == SSL_ERROR_WANT_WRITE || e == SSL_ERROR_WANT_READ) return Put::kWouldBlock;
    // OpenSSL's reason stays in this thread's queue for the own reader's next read to say (no allocation).
    tls_failure_ = {e, saved_errno};
    return Put::kFailed;
  }
  const ssize_t n = ::send(fd_, out_.data() + begin_, end_ - begin_, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n > 0) begin_ += static_cast<std::size_t>(n);
  if (begin_ == end_) return Put::kDone;
  return n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR ? Put::kFailed : Put::kWouldBlock;
}

void DirectWriter::mark_blocked() noexcept {
  std::uint64_t none = 0;
  blocked_since_ns_.compare_exchange_strong(none, monotonic_ns(), std::memory_order_relaxed);
}

bool DirectWriter::write_stream(const protocol::Message& m) noexcept {
  std::unique_lock hold(mutex_, std::try_to_lock);  // the io thread opening or closing: the ordinary way
  if (!hold.owns_lock() || !on_.load(std::memory_order_relaxed)) return false;
  // Over TLS the stream is the own reader's (its SSL_read and this SSL_write may not meet): the ordinary way.
  if (ssl_) return false;
  // A failed write is the io thread's to see, as a full buffer is: its read fails and it closes.
  const auto blocked = [this] {
    mark_blocked();
    return true;
  };
  if (begin_ != end_ && put() != Put::kDone) return blocked();  // the rest goes first
  if (unsent_bytes_of(fd_) >= kMaxUnsentBytes) return blocked();  // dropped: a newer one comes
  begin_ = 0;
  end_ = encoder_.encode(m, out_);
  if (end_ == 0) return false;  // it does not fit a frame: not sent, not "done"
  if (put() != Put::kDone) return blocked();
  blocked_since_ns_.store(0, std::memory_order_relaxed);
  return true;
}

bool DirectWriter::write_answer(const protocol::Message& m, const std::atomic<bool>& stop) noexcept {
  // The Welcome may still be on its way out: the writer opens when it is written.
  const std::uint64_t since = monotonic_ns();
  const auto stalled = [&] {
    return std::chrono::nanoseconds(monotonic_ns() - since) >= stall_timeout_ ||
           stop.load(std::memory_order_acquire);
  };
  while (!on_.load(std::memory_order_acquire)) {
    if (stalled()) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(20));
  }
  std::lock_guard hold(mutex_);
  if (!on_.load(std::memory_order_relaxed)) return false;
  begin_ = 0;
  end_ = encoder_.encode(m, out_);
  if (end_ == 0) return false;  // it does not fit a frame: the answer is lost, and the caller is told
  for (Put p; (p = put()) != Put::kDone;) {
    if (p == Put::kFailed) return false;  // the read sees why
    mark_blocked();
    pollfd wait_for_room{fd_, POLLOUT, 0};
    ::poll(&wait_for_room, 1, 10);
    if (stop.load(std::memory_order_acquire)) return false;
  }
  blocked_since_ns_.store(0, std::memory_order_relaxed);
  return true;
}

}  // namespace forcelink
