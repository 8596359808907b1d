#include "common/net/slave_watcher.hpp"

#include <spdlog/spdlog.h>

#include "common/error.hpp"
#include "common/net/handshake.hpp"

namespace forcelink {

SlaveWatcher::SlaveWatcher(const boost::asio::ip::tcp::endpoint& slave, double rate_hz, std::string name,
                           std::chrono::milliseconds patience, std::shared_ptr<const TlsClient> tls)
    : slave_(slave), rate_hz_(rate_hz), name_(std::move(name)), tls_(std::move(tls)) {
  connect(patience);
  thread_ = std::thread([this] { run(); });
}

SlaveWatcher::~SlaveWatcher() {
  stop_ = true;
  thread_.join();
}

void SlaveWatcher::connect(std::chrono::milliseconds patience) {
  const auto give_up = std::chrono::steady_clock::now() + patience;
  for (;;) {
    try {
      socket_ = std::make_unique<FrameSocket>(slave_, std::chrono::milliseconds(1000), tls_.get());
      break;
    } catch (const NetworkError&) {
      if (std::chrono::steady_clock::now() >= give_up) throw;  // the slave may still be starting: retry
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  socket_->send(make_hello(protocol::Role::kObserver, protocol::Mode::kRealtime, rate_hz_, name_));
  auto reply = socket_->receive(std::chrono::seconds(5));
  if (!reply) throw NetworkError("the slave did not answer the observer's Hello");
  const protocol::Welcome w = accept_welcome(reply->message);
  socket_->set_peer_minor(w.version.minor);
  {
    std::lock_guard lock(mutex_);
    welcome_ = w;
  }
  ++sessions_;
  connected_ = true;
}

protocol::Welcome SlaveWatcher::welcome() const {
  std::lock_guard lock(mutex_);
  return welcome_;
}

protocol::EnvFeedback SlaveWatcher::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

void SlaveWatcher::run() {
  auto beat = std::chrono::steady_clock::now();
  while (!stop_) {
    try {
      if (!connected_) connect(std::chrono::milliseconds(0));
      if (auto m = socket_->receive(std::chrono::milliseconds(50))) {
        if (const auto* fb = std::get_if<protocol::EnvFeedback>(&m->message)) {
          std::lock_guard lock(mutex_);
          latest_ = *fb;
          ++updates_;
        }
      }
      if (std::chrono::steady_clock::now() - beat > std::chrono::milliseconds(200)) {
        socket_->send(protocol::Heartbeat{});  // an observer that says nothing is dropped as idle
        beat = std::chrono::steady_clock::now();
      }
    } catch (const std::exception& e) {
      if (connected_) spdlog::warn("{}: the observer session ended ({}); reconnecting", name_, e.what());
      connected_ = false;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
  }
}

}  // namespace forcelink
