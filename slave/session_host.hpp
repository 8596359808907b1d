#pragma once
// What a Session needs of the server that holds it — and nothing else, so a session can be driven by a test
// host or another server. The Welcome describes the environment that actually runs: the engine's in real
// time (whatever built it: the config, a hardware backend, a test), a fresh instance (or the borrowed
// hardware) for lockstep.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <spdlog/common.h>

#include "protocol/messages.hpp"
#include "slave/environment.hpp"
#include "slave/slave_core.hpp"

namespace forcelink::slave {

class Session;

struct SessionSettings {
  double handshake_timeout_s = 2.0;  ///< time a new connection has to send Hello
  double idle_timeout_s = 5.0;       ///< silence after which a session is closed
  DemandRules demand;                ///< how lockstep demands are clamped (and coupled), as the Welcome says
  /// A lockstep controller's connection is read and answered by a thread of its own (docs/LATENCY.md): for
  /// the one controller of shared sessions, not for the many of independent ones (a thread each).
  bool lockstep_on_own_thread = false;
};

/// An environment as a Welcome names it: its name and its parameters (max_demand included).
struct EnvironmentDescription {
  std::string name;
  ParameterList parameters;
};

class SessionHost {
 public:
  virtual ~SessionHost() = default;
  [[nodiscard]] virtual const SessionSettings& session_settings() const = 0;
  /// Whether a session that said Hello may join; if not, the Reject to send (shutting down, server full,
  /// control held).
  [[nodiscard]] virtual std::optional<protocol::Reject> admit(const Session& s) = 0;
  /// The session is over: its control, if it held it, is released and the host forgets it.
  virtual void left(const Session& s) = 0;
  /// The control period the session gets: the slave's tick, or a lockstep controller's own rate.
  [[nodiscard]] virtual std::uint64_t period_ns_for(const protocol::Hello& hello) const = 0;
  /// The environment the real-time loop runs.
  [[nodiscard]] virtual const EnvironmentDescription& running_environment() const = 0;
  /// What a lockstep controller steps: a new instance at its initial state, or the hardware itself, lent.
  [[nodiscard]] virtual std::unique_ptr<Environment> lockstep_environment() = 0;
  /// A realtime controller's demand, for the loop; queued_ns: its wait on the way (the watchdog counts it).
  virtual void realtime_demand(const protocol::ForceDemand& demand, std::uint32_t sequence,
                               std::uint64_t timestamp_ns, std::uint64_t queued_ns) = 0;
  /// A lockstep controller's feedback: observers see it when the slave's sessions are shared.
  virtual void lockstep_feedback(const protocol::EnvFeedback& fb, const Session& from) = 0;
  /// Any thread: whether an observer may be connected (a lockstep controller's own thread wakes the io
  /// thread with its feedback only then).
  [[nodiscard]] virtual bool observed() const noexcept = 0;
  /// The realtime controller's connection, for the loop to write its feedback onto directly (the fast path,
  /// DirectWriter::write_stream); nullptr when it leaves.
  virtual void direct_controller(std::shared_ptr<FrameConnection> connection) = 0;
  /// A log line about a peer: written unless that source address has had its line of this `kind` this
  /// second (LogThrottle: the rest are counted in a summary line).
  virtual void peer_log(spdlog::level::level_enum level, std::string_view source, std::string_view kind,
                        const std::string& line) = 0;
};

}  // namespace forcelink::slave
