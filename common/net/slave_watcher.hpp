#pragma once
// An observer of a slave on its own thread, holding the slave's newest feedback: what a person watching a
// screen sees (the simulated Falcon's operator, forcelink-view). It never steers anything: an observer
// session, at the rate it asks for (the slave decimates for it). If the session ends it reconnects, and
// keeps the last picture meanwhile.
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "common/net/frame_socket.hpp"
#include "protocol/messages.hpp"

namespace forcelink {

class SlaveWatcher {
 public:
  /// Connects (trying for `patience` while the slave starts) and completes an observer's handshake; throws
  /// NetworkError (or the handshake's errors) if it cannot.
  /// `tls`: TLS to the slave with an observer's certificate (docs/SECURITY.md); nullptr: in the clear.
  SlaveWatcher(const boost::asio::ip::tcp::endpoint& slave, double rate_hz, std::string name,
               std::chrono::milliseconds patience = std::chrono::seconds(5),
               std::shared_ptr<const TlsClient> tls = nullptr);
  ~SlaveWatcher();
  SlaveWatcher(const SlaveWatcher&) = delete;
  SlaveWatcher& operator=(const SlaveWatcher&) = delete;

  [[nodiscard]] protocol::Welcome welcome() const;
  [[nodiscard]] protocol::EnvFeedback latest() const;
  /// Feedback frames received so far (a view's update counter), and sessions opened (1 + reconnects).
  [[nodiscard]] std::uint64_t updates() const { return updates_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t sessions() const { return sessions_.load(std::memory_order_relaxed); }
  /// False between a lost session and the next one.
  [[nodiscard]] bool connected() const { return connected_.load(std::memory_order_relaxed); }

 private:
  void connect(std::chrono::milliseconds patience);
  void run();

  boost::asio::ip::tcp::endpoint slave_;
  double rate_hz_;
  std::string name_;
  std::shared_ptr<const TlsClient> tls_;
  std::unique_ptr<FrameSocket> socket_;  // the watcher's thread's only, after construction
  mutable std::mutex mutex_;
  protocol::Welcome welcome_;
  protocol::EnvFeedback latest_;
  std::atomic<std::uint64_t> updates_{0}, sessions_{0};
  std::atomic<bool> connected_{false}, stop_{false};
  std::thread thread_;
};

}  // namespace forcelink
