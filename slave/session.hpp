#pragma once
// One connection to forcelink-slave: the handshake, then the role's traffic. A protocol violation closes this
// session only; the server and its other sessions go on.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <boost/asio.hpp>

#include "common/codec/deadband_messages.hpp"
#include "common/net/frame_connection.hpp"
#include "common/net/loop_wakeup.hpp"
#include "common/net/one_way_delay.hpp"
#include "common/rt/latest_value.hpp"
#include "slave/fault_log.hpp"
#include "slave/session_host.hpp"
#include "slave/slave_core.hpp"

namespace forcelink::slave {

class Session : public std::enable_shared_from_this<Session> {
 public:
  /// `source`: the peer's address without its port, the key of its log lines (SessionHost::peer_log).
  Session(SessionHost& host, boost::asio::io_context& io, std::shared_ptr<FrameConnection> connection,
          std::uint64_t id, std::string source);

  ~Session();
  void start();
  /// Feedback from the real-time loop, for a realtime controller or an observer.
  void deliver(const protocol::EnvFeedback& fb);
  void shutdown(const std::string& why);
  /// The peer closed its end: nothing more can come from it (its last frames may still be on their way to
  /// this session from its own reader thread).
  [[nodiscard]] bool peer_left() { return conn_->peer_closed_its_end(); }
  /// Ends the session now, as its connection's close would.
  void end(const std::string& why) { conn_->close(why); }

  /// Reject sent, then the connection closes (its frames after this get no answer).
  void refuse(protocol::RejectCode code, const std::string& reason);

  [[nodiscard]] std::uint64_t id() const { return id_; }
  /// The name the Hello gave, sanitised (sanitize_wire_text): safe in a log line and in another peer's
  /// Reject.
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const std::string& source() const { return source_; }
  [[nodiscard]] bool is_controller() const { return active_ && role_ == protocol::Role::kController; }
  [[nodiscard]] bool is_observer() const { return active_ && role_ == protocol::Role::kObserver; }
  [[nodiscard]] protocol::Mode mode() const { return mode_; }
  /// Said Hello as a controller, not yet welcomed (what the host admits or refuses).
  [[nodiscard]] bool is_controller_candidate() const { return role_ == protocol::Role::kController; }
  [[nodiscard]] bool is_tls() const { return conn_->is_tls(); }
  /// The peer certificate's identities (TLS; empty in the clear).
  [[nodiscard]] const std::vector<std::string>& identities() const { return conn_->peer_identities(); }

 private:
  void on_message(const protocol::FrameHeader& h, protocol::Message&& m);
  void on_hello(const protocol::Hello& hello);
  void on_demand(const protocol::FrameHeader& h, const protocol::ForceDemand& d);
  void on_keep_alive(const protocol::FrameHeader& h, const protocol::KeepAlive& k);
  /// The connection's own reader thread: a lockstep demand of the shared slave's controller.
  void on_own_demand(const protocol::FrameHeader& h, const protocol::ForceDemand& d);
  /// Why the sequence does not advance (and records it when it does).
  std::optional<std::string> sequence_problem(const protocol::FrameHeader& h);
  protocol::EnvFeedback step_lockstep(const protocol::FrameHeader& h, const protocol::ForceDemand& d);
  /// Io thread: the own reader's newest feedback, to the observers.
  void publish_lockstep();
  void on_protocol_error(protocol::ProtocolError e, const std::string& detail,
                         const protocol::FrameHeader& h);
  void on_closed(const std::string& why);
  void violation(const std::string& what);
  /// A line about this session, through the host's throttle; `kind` is a constant ("refused", "bye").
  void log(spdlog::level::level_enum level, std::string_view kind, const std::string& line);
  /// "session 12 ('name') from 10.0.0.7:51234": how each line names this session.
  [[nodiscard]] std::string who() const;
  void arm_idle_timer();

  SessionHost& host_;
  boost::asio::io_context& io_;
  std::shared_ptr<FrameConnection> conn_;
  std::uint64_t id_;
  std::string source_;
  boost::asio::steady_timer timer_;
  bool active_ = false;  // Welcome sent
  protocol::Role role_ = protocol::Role::kObserver;
  protocol::Mode mode_ = protocol::Mode::kRealtime;
  std::string name_ = "?";
  std::optional<SlaveCore> lockstep_core_;
  FaultLog fault_log_{"lockstep session"};
  double lockstep_dt_ = 0.001;
  std::optional<std::uint32_t> last_sequence_;
  std::uint64_t observer_every_ = 1;  // an observer that asked for a lower rate gets every n-th tick
  std::uint64_t last_delivered_tick_ = 0;
  std::optional<protocol::ForceDemand> held_demand_;  // a real-time controller's last demand (its deadband)
  OneWayDelay demand_delay_;  // how long each demand waited on the way, for the engine's watchdog
  // A lockstep controller read on its own thread: its feedback reaches the observers through a mailbox.
  LatestValue<protocol::EnvFeedback> lockstep_box_;
  std::optional<LoopWakeup> lockstep_wakeup_;
  bool own_failed_ = false;  // the own reader's thread: a violation went to the io thread, which closes
};

}  // namespace forcelink::slave
