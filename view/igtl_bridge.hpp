#pragma once
// The OpenIGTLink bridge (docs/VIEW.md): 3D Slicer's OpenIGTLinkIF (or any OpenIGTLink client) connects and
// receives, at the view's rate, the slave's tip as a TRANSFORM "forcelink_tip" (frame "world" of the view,
// z up, millimetres) and the forces as a STRING "forcelink_forces" (JSON, newtons, the slave's own frame).
// It runs on the view server's thread and reads no more of the loop than the view does. What a client sends
// is read and dropped (Slicer sends its own messages); a header announcing more than 1 MiB closes that
// client.
//
// Its slots hold against clients that never read (common/net/admission.hpp): a client is pending until it
// sends one well-formed OpenIGTLink header (any message: Slicer's outgoing nodes, a STATUS, a GET_), and
// when the slots are taken the oldest pending client is closed for the newcomer; a client that never sends
// is served all the same while nobody else needs its slot. One message at a time is in flight to a client,
// its socket's send buffer is kIgtlSendBufferBytes, and a write not done within kIgtlWriteTimeout closes the
// client (view/peer_limits.hpp): a client that does not read holds a slot for seconds, not for ever.
#include <cstdint>
#include <map>
#include <memory>

#include <boost/asio.hpp>

#include "common/net/admission.hpp"
#include "view/foxglove.hpp"
#include "view/peer_limits.hpp"
#include "view/state_source.hpp"

namespace forcelink::view {

class IgtlClient;

class IgtlBridge {
 public:
  /// `log` is the view server's (one throttle for the lines about all its peers).
  IgtlBridge(boost::asio::io_context& io, const boost::asio::ip::tcp::endpoint& listen, PeerLog& log,
             std::size_t max_clients = 8);
  ~IgtlBridge();
  void start();
  void stop();
  [[nodiscard]] std::uint16_t port() const { return acceptor_.local_endpoint().port(); }
  [[nodiscard]] std::size_t clients() const { return clients_.size(); }
  /// This state to every client; one not done writing the last skips it (latest wins, nothing queues).
  void send(const ViewState& state, const ViewScene& scene, std::uint64_t unix_ns);

  // For the clients.
  void leave(Admission::PeerId id, const std::string& peer);
  void established(Admission::PeerId id) { admission_.established(id); }
  [[nodiscard]] PeerLog& peer_log() { return log_; }

 private:
  void accept();
  boost::asio::ip::tcp::acceptor acceptor_;
  PeerLog& log_;
  Admission admission_;
  std::map<Admission::PeerId, std::shared_ptr<IgtlClient>> clients_;
  bool stopped_ = false;
};

/// True when `header` (kHeaderBytes of it) looks like an OpenIGTLink header: version 1 to 3, and a type of
/// printable ASCII padded with NULs (what makes a client established).
bool is_igtl_header(const unsigned char* header);

}  // namespace forcelink::view
