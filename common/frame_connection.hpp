#pragma once
// One TCP connection carrying forcelink frames, shared by the slave's sessions and the master's client (the
// Boost.Asio examples' shape: a reader and a writer per connection, all on one io_context thread, so no
// lock).
//
// Two ways to send, so that memory per connection stays bounded whatever the peer does:
//  - send(): control messages (Hello, Welcome, Reject, Heartbeat, Bye) in order, at most kMaxControlQueue;
//  - send_latest(): the per-tick stream (ForceDemand, EnvFeedback) through a single slot — a frame not yet
//    on the wire is replaced by a newer one (latest value wins), so a slow reader never piles up stale data.
#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <boost/asio.hpp>

#include "protocol/codec.hpp"

namespace forcelink {

class FrameConnection : public std::enable_shared_from_this<FrameConnection> {
 public:
  using tcp = boost::asio::ip::tcp;
  static constexpr std::size_t kMaxControlQueue = 32;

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

  explicit FrameConnection(tcp::socket socket);

  void start(Handlers handlers);
  void send(const protocol::Message& m);
  void send_latest(const protocol::Message& m);
  /// Closes now; pending frames are dropped.
  void close(const std::string& why);
  /// Stops reading, writes what is queued, then closes.
  void close_after_flush(const std::string& why);

  [[nodiscard]] bool is_open() const { return !closed_; }
  /// [ns] when the last *complete* frame arrived: a peer trickling bytes that never make a frame stays idle.
  [[nodiscard]] std::uint64_t last_frame_ns() const { return last_frame_ns_; }
  [[nodiscard]] std::uint64_t replaced_frames() const { return replaced_; }
  [[nodiscard]] std::string peer() const { return peer_; }
  tcp::socket& socket() { return socket_; }

 private:
  void read_more();
  void on_read(const boost::system::error_code& ec, std::size_t n);
  void pump();
  std::size_t encode_into(const protocol::Message& m, std::span<std::uint8_t> out);

  tcp::socket socket_;
  std::string peer_;
  Handlers handlers_;
  protocol::FrameDecoder decoder_;
  std::array<std::uint8_t, 4096> read_buf_{};

  std::deque<std::vector<std::uint8_t>> control_;
  std::array<std::uint8_t, 256> latest_{};  // the stream slot; stream frames are ≤ 129 bytes
  std::size_t latest_size_ = 0;
  std::array<std::uint8_t, 256> stream_out_{};
  std::vector<std::uint8_t> control_out_;
  bool writing_ = false;

  std::uint32_t next_sequence_ = 0;
  std::uint64_t last_frame_ns_ = 0;
  std::uint64_t replaced_ = 0;
  bool closing_ = false;
  bool closed_ = false;
  std::string close_reason_;
};

}  // namespace forcelink
