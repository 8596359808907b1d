#pragma once
// A real forcelink slave server on a loopback port of its own (port 0: the kernel picks a free one), with its
// io_context on its own thread, as forcelink-slave runs it.
#include <chrono>
#include <memory>
#include <thread>

#include <spdlog/spdlog.h>

#include "common/net/frame_socket.hpp"
#include "common/net/handshake.hpp"
#include "slave/server.hpp"

namespace forcelink::testing {

class SlaveFixture {
 public:
  /// `tls`: the clients' TLS (connect() and join() use it); the config's tls: section is the server's.
  explicit SlaveFixture(slave::SlaveConfig config = {},
                        std::unique_ptr<slave::Environment> environment = nullptr,
                        std::shared_ptr<const TlsClient> tls = nullptr)
      : tls_(std::move(tls)) {
    spdlog::set_level(spdlog::level::warn);
    server_ = std::make_unique<slave::Server>(
        io_, config, boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0),
        std::move(environment));
    server_->start();
    thread_ = std::thread([this] { io_.run(); });
  }
  ~SlaveFixture() {
    boost::asio::post(io_, [this] {
      server_->stop("test over");
      io_.stop();
    });
    thread_.join();
  }

  [[nodiscard]] boost::asio::ip::tcp::endpoint endpoint() const {
    return {boost::asio::ip::make_address("127.0.0.1"), server_->port()};
  }
  using Client = std::shared_ptr<const TlsClient>;
  /// With the fixture's TLS, or `tls` if given.
  std::unique_ptr<FrameSocket> connect(const Client& tls = nullptr) {
    return std::make_unique<FrameSocket>(endpoint(), std::chrono::milliseconds(2000),
                                         tls ? tls.get() : tls_.get());
  }
  /// Connects and completes a handshake; returns the socket and the Welcome.
  std::unique_ptr<FrameSocket> join(protocol::Role role, protocol::Mode mode, const std::string& name,
                                    protocol::Welcome* welcome = nullptr, double rate_hz = 0.0,
                                    const Client& tls = nullptr) {
    auto s = connect(tls);
    s->send(make_hello(role, mode, rate_hz, name));
    auto reply = s->receive(std::chrono::milliseconds(2000));
    if (!reply) throw std::runtime_error("no answer to Hello");
    const auto w = accept_welcome(reply->message);
    if (welcome) *welcome = w;
    return s;
  }

 private:
  std::shared_ptr<const TlsClient> tls_;
  boost::asio::io_context io_;
  std::unique_ptr<slave::Server> server_;
  std::thread thread_;
};

/// The next message of type T, skipping others (e.g. realtime feedback racing a reply); fails on timeout.
template <class T>
T expect_message(FrameSocket& s, std::chrono::milliseconds timeout = std::chrono::milliseconds(2000),
                 protocol::FrameHeader* header = nullptr) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    auto m = s.receive(
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
    if (!m) break;
    if (auto* v = std::get_if<T>(&m->message)) {
      if (header) *header = m->header;
      return *v;
    }
  }
  throw std::runtime_error("expected message did not arrive");
}

}  // namespace forcelink::testing
