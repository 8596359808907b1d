#include "common/net/frame_socket.hpp"

#include <poll.h>

#include "common/error.hpp"
#include "common/rt/clock.hpp"

namespace forcelink {

namespace asio = boost::asio;

FrameSocket::FrameSocket(const tcp::endpoint& endpoint, std::chrono::milliseconds timeout) : socket_(io_) {
  const std::string where = endpoint.address().to_string() + ":" + std::to_string(endpoint.port());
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
  socket_.non_blocking(false, ec);
  socket_.set_option(tcp::no_delay(true), ec);
}

std::uint32_t FrameSocket::send(const protocol::Message& m, std::uint8_t flags) {
  const std::uint32_t seq = next_sequence_++;
  const std::size_t n = protocol::encode(m, {seq, monotonic_ns(), flags, peer_minor_}, out_);
  if (n == 0) throw ProtocolViolation("cannot encode message: a field exceeds its maximum");
  send_raw(std::span<const std::uint8_t>(out_.data(), n));
  return seq;
}

void FrameSocket::send_raw(std::span<const std::uint8_t> bytes) {
  boost::system::error_code ec;
  asio::write(socket_, asio::buffer(bytes.data(), bytes.size()), ec);
  if (ec) throw NetworkError("send failed: " + ec.message());
}

bool FrameSocket::wait_readable(std::chrono::milliseconds timeout) {
  pollfd p{socket_.native_handle(), POLLIN, 0};
  return ::poll(&p, 1, static_cast<int>(timeout.count())) == 1;
}

std::optional<ReceivedMessage> FrameSocket::receive(std::chrono::milliseconds timeout) {
  const std::uint64_t deadline = monotonic_ns() + static_cast<std::uint64_t>(timeout.count()) * 1'000'000ull;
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
    const std::uint64_t now = monotonic_ns();
    const auto left =
        std::chrono::milliseconds(now >= deadline ? 0 : (deadline - now + 999'999ull) / 1'000'000ull);
    if (!wait_readable(left)) return std::nullopt;
    boost::system::error_code ec;
    const std::size_t n = socket_.read_some(asio::buffer(buf_), ec);
    if (ec) {
      peer_closed_ = true;
      throw NetworkError(ec == asio::error::eof ? "peer closed the connection"
                                                : "receive failed: " + ec.message());
    }
    buf_begin_ = 0;
    buf_end_ = n;
  }
}

void FrameSocket::set_receive_buffer(int bytes) {
  boost::system::error_code ec;
  socket_.set_option(boost::asio::socket_base::receive_buffer_size(bytes), ec);
}

void FrameSocket::close() {
  boost::system::error_code ec;
  socket_.shutdown(tcp::socket::shutdown_both, ec);
  socket_.close(ec);
}

}  // namespace forcelink
