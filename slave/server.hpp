#pragma once
// forcelink-slave's TCP server: an acceptor, one Session per connection, the controller slot (one controller
// at a time in shared mode), and the real-time engine whose feedback goes to the realtime controller and to
// every observer. Everything here runs on one io_context thread; only the engine's loop has its own.
//
// Control first: the controller's feedback is sent before any observer's, observers and connections are
// capped (max_observers, max_connections: Reject 6 beyond), an observer that stops reading is closed after
// the stall timeout, and every close has a deadline, so no peer can hold the slot, the thread or a shutdown.
// Connections that have not said Hello have a budget of their own (Admission: max_pending, overall and per
// source address), and a newer one closes the oldest of them, so silent connections cannot keep a master
// out. Log lines about peers go through one LogThrottle, so no peer can flood the log.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include <boost/asio.hpp>
#include <boost/asio/ssl.hpp>

#include "common/log/log_throttle.hpp"
#include "common/net/admission.hpp"
#include "common/net/net_stream.hpp"
#include "slave/fault_log.hpp"
#include "slave/realtime_feedback.hpp"
#include "slave/rt/realtime_engine.hpp"
#include "slave/session_host.hpp"
#include "slave/slave_config.hpp"

namespace forcelink {
class FrameConnection;
}  // namespace forcelink

namespace forcelink::slave {

class Session;

struct ControllerSlot {
  std::uint64_t session_id = 0;  ///< 0 = free
  std::string name;
  std::string since;  ///< UTC time (ISO 8601) it took control, for the Reject text
  protocol::Mode mode = protocol::Mode::kRealtime;
};

class Server final : public SessionHost {
 public:
  using tcp = boost::asio::ip::tcp;

  /// `environment`: what the real-time loop runs (a hardware backend, a test's model); by default the one
  /// the config names. Welcomes describe whichever runs.
  Server(boost::asio::io_context& io, SlaveConfig config, const tcp::endpoint& endpoint,
         std::unique_ptr<Environment> environment = nullptr);
  ~Server();

  void start();
  /// Bye to every peer, acceptor closed, loop stopped; io_context::run() then returns by itself, within
  /// FrameConnection::kCloseDeadline whatever the peers do.
  void stop(const std::string& why);
  /// Before the process stops (SIGTSTP) and after it continues: the hardware safe meanwhile
  /// (RealtimeEngine::suspend). The sessions stay; their watchdogs judge the gap.
  void suspend() { engine_.suspend(); }
  void resume() { engine_.resume(); }

  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] const SlaveConfig& config() const { return config_; }
  [[nodiscard]] std::size_t session_count() const { return sessions_.size(); }
  [[nodiscard]] bool stopping() const { return stopping_; }
  [[nodiscard]] const RealtimeEngine& engine() const { return engine_; }

  // SessionHost.
  [[nodiscard]] const SessionSettings& session_settings() const override { return session_settings_; }
  [[nodiscard]] std::optional<protocol::Reject> admit(const Session& s) override;
  void left(const Session& s) override;
  [[nodiscard]] std::uint64_t period_ns_for(const protocol::Hello& hello) const override;
  [[nodiscard]] const EnvironmentDescription& running_environment() const override { return running_; }
  [[nodiscard]] std::unique_ptr<Environment> lockstep_environment() override {
    return engine_.lockstep_environment();
  }
  void realtime_demand(const protocol::ForceDemand& demand, std::uint32_t sequence,
                       std::uint64_t timestamp_ns, std::uint64_t queued_ns) override {
    engine_.set_demand(demand, sequence, timestamp_ns, queued_ns);
  }
  void lockstep_feedback(const protocol::EnvFeedback& fb, const Session& from) override;
  [[nodiscard]] bool observed() const noexcept override { return observed_.load(std::memory_order_relaxed); }
  void direct_controller(std::shared_ptr<FrameConnection> connection) override {
    feedback_.set_direct_controller(std::move(connection));
  }
  void peer_log(spdlog::level::level_enum level, std::string_view source, std::string_view kind,
                const std::string& line) override;

 private:
  void accept();
  void on_accepted(tcp::socket socket);
  /// `id`: the connection's Admission id, which the session keeps as its own.
  void open_session(std::shared_ptr<FrameConnection> connection, std::uint64_t id, const std::string& source);
  /// Admission chose this pending connection to make room: a session is refused, a TLS handshake cut.
  void evict(std::uint64_t id);
  [[nodiscard]] std::chrono::milliseconds idle_timeout() const {
    return std::chrono::milliseconds(static_cast<std::int64_t>(config_.idle_timeout_s * 1e3));
  }
  /// TLS: peeks at the first byte (a client in the clear gets a Reject it can read), then the handshake,
  /// both within handshake_timeout_s; the session opens once the client's certificate is verified, or, with
  /// a `refusal`, that Reject goes to the client inside TLS and the connection closes.
  void accept_tls(tcp::socket socket, std::uint64_t id, const std::string& source,
                  std::optional<protocol::Reject> refusal = std::nullopt);
  void tls_handshake(const std::shared_ptr<std::unique_ptr<NetStream::TlsStream>>& stream,
                     std::function<bool(const std::string&)> finish, std::uint64_t id, const std::string& source,
                     const std::optional<protocol::Reject>& refusal);
  void on_accept_error(const boost::system::error_code& ec);
  void refuse_over_capacity(tcp::socket socket, const std::string& source);
  /// Arms the timer that writes the log summaries of seconds that ended (LogThrottle::take_due).
  void schedule_log_summaries();
  void on_feedback(const PublishedFeedback& published);
  /// Takes the controller slot, or explains who holds it.
  bool take_control(const Session& s, std::string& refusal);
  void release_control(const Session& s);
  [[nodiscard]] std::size_t observer_count() const;
  void publish_to_observers(const protocol::EnvFeedback& fb, std::uint64_t except_session);

  boost::asio::io_context& io_;
  SlaveConfig config_;
  tcp::acceptor acceptor_;
  std::uint16_t port_ = 0;
  SessionSettings session_settings_;
  std::atomic<bool> observed_{false};  // set when an observer is admitted, recounted when a session leaves
  RealtimeFeedback feedback_;  // the engine's sink: before the engine, which publishes to it
  RealtimeEngine engine_;
  EnvironmentDescription running_;
  std::map<std::uint64_t, std::shared_ptr<Session>> sessions_;
  std::shared_ptr<boost::asio::ssl::context> tls_;  // null: in the clear
  // TLS handshakes under way: they count as connections, and stop() ends them.
  std::map<std::uint64_t, std::weak_ptr<std::unique_ptr<NetStream::TlsStream>>> handshakes_;
  Admission admission_;
  // Refusals inside TLS (the server full of peers that said Hello) take a handshake each: they are ids of
  // their own (above any Admission id) in handshakes_, at most kMaxTlsRefusals at once.
  std::uint64_t next_tls_refusal_ = std::uint64_t{1} << 63;
  std::size_t tls_refusals_under_way_ = 0;
  LogThrottle peer_log_throttle_;
  boost::asio::steady_timer log_summary_timer_;
  bool log_summary_armed_ = false;
  std::uint64_t last_summaries_ns_ = 0;  // [ns] when the timer last wrote summaries
  ControllerSlot controller_;
  std::uint64_t logged_trips_ = 0;
  std::uint64_t logged_skips_ = 0;  // RealtimeEngine::skipped_steps() last logged
  bool stopping_ = false;
  bool priority_checked_ = false;
  /// Counts events and says when a warning about them is due: at most once a second, with the count.
  struct ThrottledWarning {
    std::uint64_t count = 0;
    std::chrono::steady_clock::time_point last{};
    /// Counts one event; true (and the count is then count, reset by the caller's read) when a line is due.
    bool due() {
      ++count;
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::seconds(1)) return false;
      last = now;
      return true;
    }
    std::uint64_t take() { return std::exchange(count, 0); }
  };
  // Accept errors (EMFILE: out of descriptors) pause accepting; logged at most once a second.
  boost::asio::steady_timer accept_pause_;
  ThrottledWarning accept_errors_;
  FaultLog fault_log_{"real-time environment"};
};

/// [ISO 8601, UTC] now, as the reasons and logs name times: "2026-12-13T18:12:57Z".
std::string utc_now_iso8601();

}  // namespace forcelink::slave
