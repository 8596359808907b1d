#pragma once
// Frames written onto a connection's socket by a thread other than its io thread, the two fast paths of
// docs/LATENCY.md, one method each:
//  - write_stream(): a real-time loop's stream frame (its feedback or demand), at once and never waiting —
//    dropped while the kernel holds kMaxUnsentBytes unsent (the newest goes next, as the io thread's
//    latest-value slot does);
//  - write_answer(): the own reader's lockstep answer, whole and in order, waiting for room while the peer
//    is slow (TCP then slows a pipelining peer, as pausing the reads does).
// The connection opens the writer once everything it queued is written and closes it before its io thread
// writes or closes again, so no direct write meets a closed or reused descriptor. write_stream() is in the
// clear only (a real-time TLS stream's state belongs to the io thread); write_answer() also writes a TLS own
// reader's records, whose stream that thread holds. The mutex orders a write against close(); a real-time
// loop only tries it.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>

#include <openssl/ssl.h>

#include "common/net/frame_encoder.hpp"

namespace forcelink {

/// [bytes] unsent bytes in the kernel above which no further frame is written: two EnvFeedback frames.
inline constexpr int kMaxUnsentBytes = 2 * 129;

/// The bytes a socket's kernel queue holds not yet sent (0 when it cannot say).
int unsent_bytes_of(int fd) noexcept;

class DirectWriter {
 public:
  /// `encoder`: the connection's, shared with its io thread (never at once: see above).
  DirectWriter(FrameEncoder& encoder, std::chrono::milliseconds stall_timeout)
      : encoder_(encoder), stall_timeout_(stall_timeout) {}

  /// Io thread: direct writes go onto `fd` from now on.
  void open(int fd) noexcept;
  /// Io thread, while no direct write can be under way: the answers are TLS records of `ssl` (its BIO on the
  /// descriptor, common/net/tls_socket_bio.hpp); nullptr: raw bytes again.
  void use_tls(SSL* ssl) noexcept;
  /// Io thread: no direct write from now on; true when a frame was left half written (the stream is torn).
  bool close() noexcept;
  [[nodiscard]] bool is_open() const noexcept { return on_.load(std::memory_order_acquire); }

  /// Any one other thread (a real-time loop): true when the frame is written or dropped for room; false
  /// while the writer is closed, or being opened or closed: then the caller sends the ordinary way.
  bool write_stream(const protocol::Message& m) noexcept;
  /// The own reader's thread: waits (up to the stall timeout) for the writer to open, then writes the frame
  /// whole; false when it could not, or `stop` was set meanwhile (the io thread takes the socket back).
  bool write_answer(const protocol::Message& m, const std::atomic<bool>& stop) noexcept;

  /// A TLS answer's SSL_write that failed: SSL_get_error's code and errno after it (code 0: none). The own
  /// reader's thread, which wrote it, reads it; OpenSSL's reason waits in that thread's error queue.
  struct TlsFailure {
    int ssl_error = 0;
    int saved_errno = 0;
  };
  [[nodiscard]] TlsFailure tls_failure() const noexcept { return tls_failure_; }

  /// [ns] since when a direct frame finds no room (0: it does not): the io thread closes a peer that takes
  /// nothing for the stall timeout.
  [[nodiscard]] std::uint64_t blocked_since_ns() const noexcept {
    return blocked_since_ns_.load(std::memory_order_relaxed);
  }

 private:
  enum class Put { kDone, kWouldBlock, kFailed };
  /// One non-blocking write of what is left of the frame (mutex_ held).
  Put put() noexcept;
  void mark_blocked() noexcept;

  FrameEncoder& encoder_;
  std::chrono::milliseconds stall_timeout_;
  std::mutex mutex_;
  std::atomic<bool> on_{false};
  std::array<std::uint8_t, 256> out_{};  // the frame being written (stream frames are ≤ 129 bytes)
  std::size_t begin_ = 0, end_ = 0;      // its unwritten part
  int fd_ = -1;
  SSL* ssl_ = nullptr;  // a TLS own reader's stream: each frame one record, written by SSL_write
  TlsFailure tls_failure_;  // the first failed SSL_write's (the stream is over after it)
  std::atomic<std::uint64_t> blocked_since_ns_{0};
};

}  // namespace forcelink
