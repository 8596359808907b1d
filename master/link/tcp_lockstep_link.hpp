#pragma once
// The lockstep Link over TCP: a blocking FrameSocket, one ForceDemand out, its EnvFeedback back.
#include <chrono>
#include <string>

#include "common/net/frame_socket.hpp"
#include "common/trial/lockstep_link.hpp"

namespace forcelink::master {

class TcpLockstepLink final : public LockstepLink {
 public:
  /// Connects and handshakes as a lockstep controller asking for rate_hz. Throws NetworkError,
  /// IncompatibleVersionError, RejectedError.
  /// `tls`: TLS to the slave (docs/SECURITY.md); nullptr: in the clear.
  TcpLockstepLink(const boost::asio::ip::tcp::endpoint& slave, double rate_hz, const std::string& name,
                  std::chrono::milliseconds timeout = std::chrono::milliseconds(2000),
                  const TlsClient* tls = nullptr);
  ~TcpLockstepLink() override;

  [[nodiscard]] const protocol::Welcome& welcome() const override { return welcome_; }
  protocol::EnvFeedback exchange(const protocol::ForceDemand& demand, std::uint64_t timestamp_ns) override;
  /// A slave of 1.7 or later says in each feedback how many ticks its passivity controller damped.
  [[nodiscard]] std::optional<std::uint64_t> slave_passivity_ticks() const override {
    if (welcome_.version.minor < 7) return std::nullopt;
    return slave_passivity_ticks_;
  }
  /// Says Bye and closes.
  void close(const std::string& reason);
  /// The TLS cipher suite the handshake settled on ("" in the clear).
  [[nodiscard]] std::string tls_cipher() const { return socket_.tls_cipher(); }

 private:
  FrameSocket socket_;
  protocol::Welcome welcome_;
  std::chrono::milliseconds timeout_;
  bool open_ = true;
  std::uint64_t slave_passivity_ticks_ = 0;  // the latest feedback's
};

}  // namespace forcelink::master
