#include "common/frame_connection.hpp"

#include "common/clock.hpp"

namespace forcelink {

namespace asio = boost::asio;

FrameConnection::FrameConnection(tcp::socket socket) : socket_(std::move(socket)) {
  boost::system::error_code ec;
  socket_.set_option(tcp::no_delay(true), ec);  // one small frame per tick: never wait for Nagle
  const auto ep = socket_.remote_endpoint(ec);
  peer_ = ec ? std::string("?") : ep.address().to_string() + ":" + std::to_string(ep.port());
  last_frame_ns_ = monotonic_ns();
}

void FrameConnection::start(Handlers handlers) {
  handlers_ = std::move(handlers);
  read_more();
}

void FrameConnection::read_more() {
  if (closed_ || closing_) return;
  socket_.async_read_some(asio::buffer(read_buf_),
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
  std::span<const std::uint8_t> in(read_buf_.data(), n);
  while (!in.empty() && !closed_ && !closing_) {
    in = in.subspan(decoder_.feed(in));
    if (decoder_.status() == protocol::FrameDecoder::Status::kError) {
      handlers_.on_error(decoder_.error(), std::string(protocol::describe(decoder_.error())),
                         decoder_.header());
      if (!closing_)
        close(std::string("protocol error: ") + std::string(protocol::describe(decoder_.error())));
      return;
    }
    if (decoder_.status() != protocol::FrameDecoder::Status::kFrameReady) break;
    last_frame_ns_ = monotonic_ns();
    protocol::DecodeResult r = protocol::decode(decoder_.header(), decoder_.payload());
    const protocol::FrameHeader header = decoder_.header();
    decoder_.next();
    if (r.ignored) continue;
    if (r.error != protocol::ProtocolError::kNone) {
      handlers_.on_error(r.error, std::string(protocol::describe(r.error)) + ": " + r.detail, header);
      if (!closing_) close("protocol error: " + std::string(protocol::describe(r.error)) + ": " + r.detail);
      return;
    }
    handlers_.on_message(header, std::move(r.message));
  }
  read_more();
}

std::size_t FrameConnection::encode_into(const protocol::Message& m, std::span<std::uint8_t> out) {
  return protocol::encode(m, {next_sequence_++, monotonic_ns(), 0}, out);
}

void FrameConnection::send(const protocol::Message& m) {
  if (closed_ || closing_) return;
  if (control_.size() >= kMaxControlQueue) {
    close("peer does not read: control queue full");
    return;
  }
  std::vector<std::uint8_t> frame(protocol::kMaxFrameSize);
  frame.resize(encode_into(m, frame));
  if (frame.empty()) return;  // a field over its maximum: never put a frame we could not encode right
  control_.push_back(std::move(frame));
  pump();
}

void FrameConnection::send_latest(const protocol::Message& m) {
  if (closed_ || closing_) return;
  if (latest_size_ != 0) ++replaced_;
  latest_size_ = encode_into(m, latest_);
  pump();
}

void FrameConnection::pump() {
  if (writing_ || closed_) return;
  asio::const_buffer out;
  if (!control_.empty()) {
    control_out_ = std::move(control_.front());
    control_.pop_front();
    out = asio::buffer(control_out_);
  } else if (latest_size_ != 0) {
    std::copy_n(latest_.begin(), latest_size_, stream_out_.begin());
    out = asio::buffer(stream_out_.data(), latest_size_);
    latest_size_ = 0;
  } else {
    if (closing_) close(close_reason_);
    return;
  }
  writing_ = true;
  asio::async_write(socket_, out,
                    [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                      self->writing_ = false;
                      if (ec) {
                        self->close("write failed: " + ec.message());
                        return;
                      }
                      self->pump();
                    });
}

void FrameConnection::close_after_flush(const std::string& why) {
  if (closed_ || closing_) return;
  closing_ = true;
  close_reason_ = why;
  boost::system::error_code ec;
  socket_.shutdown(tcp::socket::shutdown_receive, ec);
  if (!writing_) pump();
}

void FrameConnection::close(const std::string& why) {
  if (closed_) return;
  closed_ = true;
  control_.clear();
  latest_size_ = 0;
  boost::system::error_code ec;
  socket_.shutdown(tcp::socket::shutdown_both, ec);
  socket_.close(ec);
  auto on_close = std::move(handlers_.on_close);
  handlers_.on_close = nullptr;
  if (on_close) on_close(why);
}

}  // namespace forcelink
