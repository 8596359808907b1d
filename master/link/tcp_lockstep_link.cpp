#include "master/link/tcp_lockstep_link.hpp"

#include "common/error.hpp"
#include "common/net/handshake.hpp"

namespace forcelink::master {

using namespace protocol;

TcpLockstepLink::TcpLockstepLink(const boost::asio::ip::tcp::endpoint& slave, double rate_hz,
                                 const std::string& name, std::chrono::milliseconds timeout,
                                 const TlsClient* tls)
    : socket_(slave, timeout, tls), timeout_(timeout) {
  socket_.send(make_hello(Role::kController, Mode::kLockstep, rate_hz, name));
  auto reply = socket_.receive(timeout);
  if (!reply)
    throw NetworkError("slave did not answer Hello within " + std::to_string(timeout.count()) + " ms");
  welcome_ = accept_welcome(reply->message);
  socket_.set_peer_minor(welcome_.version.minor);  // a 1.3 slave gets 1.3 demands
}

TcpLockstepLink::~TcpLockstepLink() {
  try {
    close("link closed");
  } catch (const std::exception&) {
    // Closing is best effort: the peer may already be gone.
  }
}

EnvFeedback TcpLockstepLink::exchange(const ForceDemand& demand, std::uint64_t /*timestamp_ns*/) {
  const std::uint32_t seq = socket_.send(demand);
  for (;;) {
    auto reply = socket_.receive(timeout_);
    if (!reply)
      throw NetworkError("slave did not answer ForceDemand " + std::to_string(seq) + " within " +
                         std::to_string(timeout_.count()) + " ms");
    if (const auto* fb = std::get_if<EnvFeedback>(&reply->message)) {
      if (fb->echo_sequence != seq)
        throw ProtocolViolation("lockstep feedback answers demand " + std::to_string(fb->echo_sequence) +
                                ", expected " + std::to_string(seq));
      slave_passivity_ticks_ = fb->passivity_ticks;
      return *fb;
    }
    if (const auto* bye = std::get_if<Bye>(&reply->message))
      throw NetworkError("slave said bye: " + bye->reason);
    if (std::holds_alternative<Heartbeat>(reply->message)) continue;
    throw ProtocolViolation("unexpected message type " +
                            std::to_string(static_cast<int>(type_of(reply->message))) + " in lockstep");
  }
}

void TcpLockstepLink::close(const std::string& reason) {
  if (!open_) return;
  open_ = false;
  if (!socket_.peer_closed() && !socket_.torn()) socket_.send(Bye{reason});
  socket_.close();
}

}  // namespace forcelink::master
