#pragma once
// One TCP connection carrying forcelink frames, shared by the slave's sessions and the master's client (the
// Boost.Asio examples' shape: a reader and a writer per connection, all on one io_context thread, so no
// lock).
//
// The Asio transport. One way to send per purpose, so that memory *and delay* per connection stay bounded
// whatever the peer or the network does:
//  - send_control(): control messages (Hello, Welcome, Reject, Heartbeat, Bye) in order, at most
//    kMaxControlQueue;
//  - send_stream(): the real-time stream (ForceDemand, EnvFeedback) through a single slot — a frame not yet
//    on the wire is replaced by a newer one (latest value wins), so a slow reader never piles up stale data;
//  - send_answer(): the lockstep stream, where every answer counts: in order, none replaced; while
//    kOrderedCapacity answers wait, the connection stops reading, so a pipelining peer is slowed down by
//    TCP's own flow control instead of losing answers.
// Frames are encoded when they go to the socket, so the header's sequence is +1 for each frame on the wire.
// The bound goes down to the kernel: a frame is handed to the socket only while fewer than kMaxUnsentBytes
// (two stream frames) wait unsent in its send queue (TCP_NOTSENT_LOWAT wakes the writer when that falls), so
// under congestion the newest state goes next, not a backlog of old ones.
//
// The direct writer (the controller's fast path, docs/LATENCY.md; common/net/direct_writer.hpp): a real-time
// loop may write its stream frames onto the socket itself, from its own thread, instead of handing each to
// the io thread (one wake-up less per frame). enable_direct() opens it once everything queued is written;
// from then on the io thread writes nothing until it sends again or closes, which close the writer first.
//
// The own reader (the lockstep controller's fast path, docs/LATENCY.md): the one controller of a shared slave
// may have its connection read by a thread of its own, blocking on the socket as the floor's echo thread
// does, instead of by the io thread's reactor; that thread also writes the answers (answer_on_own_thread()).
// The io thread takes the socket back, for good, before it writes or closes.
//
// Every close has a deadline: close_after_flush() closes hard (RST, unsent bytes dropped) after
// kCloseDeadline, and a write that makes no progress for the stall timeout closes the connection, so a dead
// peer never holds a slot or a shutdown.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio.hpp>

#include "common/net/direct_writer.hpp"
#include "common/net/frame_encoder.hpp"
#include "common/net/net_stream.hpp"
#include "common/net/tls_socket_bio.hpp"
#include "protocol/codec.hpp"

namespace forcelink {

class FrameConnection : public std::enable_shared_from_this<FrameConnection> {
 public:
  using tcp = boost::asio::ip::tcp;
  static constexpr std::size_t kMaxControlQueue = 32;
  static constexpr std::size_t kOrderedCapacity = 16;
  /// [bytes] unsent bytes in the kernel above which no further frame is written: two EnvFeedback frames.
  static constexpr int kMaxUnsentBytes = forcelink::kMaxUnsentBytes;
  static constexpr std::chrono::milliseconds kCloseDeadline{250};

  struct Handlers {
    /// A validated message (unknown may-ignore frames are skipped before this).
    std::function<void(const protocol::FrameHeader&, protocol::Message&&)> on_message;
    /// The frame stream broke; the header carries the peer's version for kIncompatibleMajor. The connection
    /// is not yet closed, so the handler may still send() a Reject and then close_after_flush().
    std::function<void(protocol::ProtocolError, const std::string& detail, const protocol::FrameHeader&)>
        on_error;
    /// Called exactly once, when the socket is closed for any reason.
    std::function<void(const std::string& why)> on_close;
  };

  /// stall_timeout: a write (or the wait for room to write) that lasts longer closes the connection.
  explicit FrameConnection(NetStream stream,
                           std::chrono::milliseconds stall_timeout = std::chrono::milliseconds(5000));
  explicit FrameConnection(tcp::socket socket,
                           std::chrono::milliseconds stall_timeout = std::chrono::milliseconds(5000))
      : FrameConnection(NetStream(std::move(socket)), stall_timeout) {}

  ~FrameConnection();
  FrameConnection(const FrameConnection&) = delete;
  FrameConnection& operator=(const FrameConnection&) = delete;

  void start(Handlers handlers);
  void send_control(const protocol::Message& m);
  void send_stream(const protocol::Message& m);
  void send_answer(const protocol::Message& m);
  /// Closes now; pending frames are dropped.
  void close(const std::string& why);
  /// Stops reading, writes what is queued, then closes; after kCloseDeadline it closes hard regardless.
  void close_after_flush(const std::string& why);

  /// Io thread: open the direct writer for another thread's stream frames once the queues are empty (a
  /// no-op over TLS).
  void enable_direct();
  /// The direct writer: its write_stream() from one other thread (a real-time loop). While it is open, the
  /// io thread closes the connection when direct frames find no room for longer than the stall timeout, as
  /// it does for its own writes.
  [[nodiscard]] DirectWriter& direct() noexcept { return direct_; }
  [[nodiscard]] bool direct_open() const noexcept { return direct_.is_open(); }

  using DemandHandler = std::function<void(const protocol::FrameHeader&, const protocol::ForceDemand&)>;
  /// Io thread, from a message handler: from the next read on, a thread of the connection's own reads,
  /// blocking, and calls on_demand for each ForceDemand on that thread (which answers with
  /// answer_on_own_thread()). Every other message, each protocol error and the end of the stream go to the
  /// handlers on the io thread, as before. Over TLS too: the thread then holds the TLS stream, whose OpenSSL
  /// object it reads and writes on the descriptor (tls_onto_socket()).
  void read_on_own_thread(DemandHandler on_demand);
  /// The own reader's thread: the answer written whole and in order (DirectWriter::write_answer); false
  /// once the io thread has taken the socket back. A peer that takes nothing for the stall timeout is closed
  /// by the io thread.
  bool answer_on_own_thread(const protocol::Message& m) noexcept { return direct_.write_answer(m, own_stop_); }
  [[nodiscard]] bool reads_on_own_thread() const noexcept { return own_wanted_; }
  /// Whether the peer has closed its end (the kernel has its FIN), whoever reads the socket: a peer that
  /// closed will send nothing more, whatever of its last frames is still being read.
  [[nodiscard]] bool peer_closed_its_end() noexcept;

  /// The minor version the session negotiated: frames sent from now on leave out newer fields.
  void set_peer_minor(std::uint8_t minor) { encoder_.peer_minor = minor; }
  [[nodiscard]] std::uint8_t peer_minor() const { return encoder_.peer_minor; }
  [[nodiscard]] bool is_open() const { return !closed_; }
  /// [ns] when the last *complete* frame arrived: a peer trickling bytes that never make a frame stays idle.
  [[nodiscard]] std::uint64_t last_frame_ns() const { return last_frame_ns_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t replaced_frames() const { return replaced_; }
  [[nodiscard]] std::string peer() const { return peer_; }
  tcp::socket& socket() { return stream_.socket(); }
  [[nodiscard]] bool is_tls() const { return stream_.is_tls(); }
  /// The verified peer certificate's identities (TLS only; empty in the clear).
  [[nodiscard]] const std::vector<std::string>& peer_identities() const { return stream_.peer_identities(); }

 private:
  void read_more();
  void on_read(const boost::system::error_code& ec, std::size_t n);
  void consume(std::span<const std::uint8_t> in);
  void resume_reading();
  void pump();
  void write(boost::asio::const_buffer out);
  void retry_when_room();
  void watch_stall();
  void watch_direct();
  void close_hard(const std::string& why);
  [[nodiscard]] int unsent_bytes() const;
  void write_message(const protocol::Message& m);
  /// What the decoder made of the input so far: nothing whole yet, a message, or a protocol error (`detail`
  /// names it). Frames a peer may send and we may ignore are skipped.
  struct Decoded {
    enum Kind { kMore, kMessage, kError } kind = kMore;
    protocol::FrameHeader header{};
    protocol::Message message{};
    protocol::ProtocolError error = protocol::ProtocolError::kNone;
    std::string detail;
  };
  /// Feeds `in` to the decoder up to the next message or error; `in` keeps what it did not take.
  Decoded decode_next(std::span<const std::uint8_t>& in);
  /// The handlers hear of it, then the connection closes (unless the handler is closing it already).
  void on_protocol_error(const Decoded& d);
  void own_read_loop(int fd, std::weak_ptr<FrameConnection> weak);
  /// The own reader's consume(): false when reading must end (a protocol error went to the io thread).
  bool own_consume(std::span<const std::uint8_t> in, const std::weak_ptr<FrameConnection>& weak);
  /// Io thread: takes the socket out of the reactor and starts the own reader on it.
  void start_own_reader();
  /// Io thread: ends the own reader and joins it (it must not be inside a handler that holds the io thread),
  /// and gives the socket back to the reactor.
  void stop_own_reader();
  /// Over TLS, before the own reader starts: OpenSSL onto the descriptor; false (nothing changed) while
  /// Asio's TLS still holds bytes.
  bool tls_onto_socket();
  /// After the own reader: OpenSSL back onto Asio's BIO pair (nothing to do in the clear).
  void tls_back_to_asio();
  /// The own reader's recv, or SSL_read over TLS with recv's results (-1 and EAGAIN: nothing yet).
  ssize_t own_receive(int fd);
  /// The socket's descriptor, also while the own reader holds it.
  [[nodiscard]] int descriptor() noexcept;
  template <class F>
  void post_to_io(const std::weak_ptr<FrameConnection>& weak, F f);
  /// Before the io thread writes: the direct writer closed; false (and closed hard) when it tore the stream.
  bool leave_direct();

  NetStream stream_;
  std::string peer_;
  Handlers handlers_;
  protocol::FrameDecoder decoder_;
  std::array<std::uint8_t, 4096> read_buf_{};

  std::span<const std::uint8_t> unread_;  // input left in read_buf_ while reading is paused
  bool reading_paused_ = false;

  std::deque<protocol::Message> control_;
  std::array<protocol::Message, kOrderedCapacity> ordered_;  // a ring: no allocation per lockstep answer
  std::size_t ordered_head_ = 0, ordered_size_ = 0;
  protocol::Message latest_;  // the real-time slot
  bool have_latest_ = false;
  std::array<std::uint8_t, 256> stream_out_{};  // stream frames are ≤ 129 bytes
  std::vector<std::uint8_t> control_out_;
  bool writing_ = false;                // an async_write is under way
  std::uint64_t blocked_since_ns_ = 0;  // [ns] since when a frame waits for room or a write (0: none)

  std::chrono::milliseconds stall_timeout_;
  boost::asio::steady_timer stall_timer_;
  bool stall_timer_armed_ = false;
  boost::asio::steady_timer room_timer_;
  bool room_timer_armed_ = false;
  boost::asio::steady_timer close_timer_;

  FrameEncoder encoder_;
  std::atomic<std::uint64_t> last_frame_ns_{0};  // the own reader stores it, the io thread's idle timer reads
  std::uint64_t replaced_ = 0;
  bool closing_ = false;
  bool closed_ = false;
  std::string close_reason_;

  DirectWriter direct_;
  bool direct_wanted_ = false;  // io thread

  // The own reader.
  DemandHandler own_on_demand_;
  bool own_wanted_ = false;  // io thread
  std::thread own_reader_;
  int own_fd_ = -1;              // io thread: the socket, out of the reactor while the own reader reads it
  BIO* own_tls_pair_ = nullptr;  // TLS: Asio's BIO pair, kept while OpenSSL is on the descriptor
  TlsRead own_tls_read_ = TlsRead::kBlock;  // the own reader waits in its recv (SO_RCVTIMEO)
  std::string own_tls_failure_;  // the own reader's thread: why its SSL_read failed (OpenSSL's reason)
  tcp::socket::protocol_type own_protocol_ = tcp::v4();
  std::atomic<bool> own_stop_{false};
};

/// Where a real-time loop finds the connection it writes its frames onto (DirectWriter::write_stream): the
/// network thread sets and clears it, the loop sends through it. A clear returns once no send uses the
/// connection it held. The loop never waits here: it only tries the lock, which the network thread holds
/// just while it swaps the connection.
class DirectSlot {
 public:
  void set(std::shared_ptr<FrameConnection> connection) {
    std::lock_guard hold(mutex_);
    connection_ = std::move(connection);
  }
  /// False when there is no connection, its direct stream is off, or the network thread is swapping it:
  /// then the caller sends the ordinary way.
  bool send(const protocol::Message& m) noexcept {
    std::unique_lock hold(mutex_, std::try_to_lock);
    return hold.owns_lock() && connection_ && connection_->direct().write_stream(m);
  }

 private:
  std::mutex mutex_;
  std::shared_ptr<FrameConnection> connection_;
};

}  // namespace forcelink
