#pragma once
// The OpenIGTLink bridge (docs/VIEW.md): 3D Slicer's OpenIGTLinkIF (or any OpenIGTLink client) connects and
// receives, at the view's rate, the slave's tip as a TRANSFORM "forcelink_tip" (frame "world" of the view,
// z up, millimetres) and the forces as a STRING "forcelink_forces" (JSON, newtons, the slave's own frame).
// It runs on the view server's thread and reads no more of the loop than the view does. What a client sends
// is read and dropped (Slicer sends its own messages); a header announcing more than 1 MiB closes that
// client.
#include <cstdint>
#include <memory>
#include <set>

#include <boost/asio.hpp>

#include "view/foxglove.hpp"
#include "view/state_source.hpp"

namespace forcelink::view {

class IgtlClient;

class IgtlBridge {
 public:
  IgtlBridge(boost::asio::io_context& io, const boost::asio::ip::tcp::endpoint& listen,
             std::size_t max_clients = 8);
  ~IgtlBridge();
  void start();
  void stop();
  [[nodiscard]] std::uint16_t port() const { return acceptor_.local_endpoint().port(); }
  [[nodiscard]] std::size_t clients() const { return clients_.size(); }
  /// This state to every client; one not done writing the last skips it (latest wins, nothing queues).
  void send(const ViewState& state, const ViewScene& scene, std::uint64_t unix_ns);
  void leave(const std::shared_ptr<IgtlClient>& c);

 private:
  void accept();
  boost::asio::ip::tcp::acceptor acceptor_;
  std::size_t max_clients_;
  std::set<std::shared_ptr<IgtlClient>> clients_;
  bool stopped_ = false;
};

}  // namespace forcelink::view
