#pragma once
// The master's real-time link: its own network thread (Boost.Asio) holding the connection to the slave, the
// control loop on another, the latest demand and the latest feedback between them in lock-free mailboxes.
// A lost connection is retried with exponential backoff; so is a refusal for now (server full, controller
// busy) for set_busy_retry()'s time; any other refusal (another major version, a certificate) is final and
// reported.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <boost/asio.hpp>

#include "common/codec/deadband_messages.hpp"
#include "common/net/frame_connection.hpp"
#include "common/net/loop_wakeup.hpp"
#include "common/net/tls.hpp"
#include "common/rt/latest_value.hpp"
#include "master/trial/realtime_link.hpp"
#include "protocol/messages.hpp"

namespace forcelink::master {

class RealtimeClient final : public RealtimeLink {
 public:
  /// `tls`: TLS to the slave (docs/SECURITY.md); nullptr: in the clear.
  /// `deadband`: F_s's perceptual deadband, run with a slave of 1.8 or later (docs/DATA_REDUCTION.md).
  RealtimeClient(const boost::asio::ip::tcp::endpoint& slave, std::string name, double rate_hz,
                 double reconnect_max_s, std::shared_ptr<const TlsClient> tls = nullptr,
                 const DeadbandConfig& deadband = {});
  ~RealtimeClient();

  /// [s] How long a refusal for now (BusyError) is retried before it is final (default 0: at once). Before
  /// start().
  void set_busy_retry(double seconds) { busy_retry_s_ = seconds; }
  void start();
  /// Bye to the slave, connection closed, network thread joined. Idempotent.
  void stop(const std::string& reason);
  /// Waits for the first Welcome, or until *stop is set (looked at every 50 ms). On false, error() says why
  /// (refused, unreachable, stopped).
  bool wait_connected(std::chrono::milliseconds timeout, const std::atomic<bool>* stop = nullptr);
  [[nodiscard]] protocol::Welcome welcome() const;
  [[nodiscard]] std::string error() const;
  [[nodiscard]] std::uint64_t reconnects() const override { return reconnects_.load(); }

  // Control-loop thread only: no lock, no allocation.
  void send(const protocol::ForceDemand& demand) noexcept override;
  const Feedback& feedback(bool* fresh = nullptr) noexcept override { return feedback_box_.read(fresh); }
  [[nodiscard]] std::uint64_t silence_allowance_ns() const noexcept override;
  [[nodiscard]] std::optional<DeadbandCounts> deadband_counts() const override;
  [[nodiscard]] std::optional<std::uint64_t> slave_passivity_ticks() const override;

 private:
  void connect();
  void handshake(std::shared_ptr<boost::asio::ip::tcp::socket> socket);
  void open(NetStream stream);
  void schedule_reconnect();
  void on_message(protocol::Message&& m);
  void on_closed(const std::string& why);
  void set_fatal(const std::string& why);
  /// Io thread: a sample or a keep-alive of the slave's F_e stream, into the held feedback.
  void on_stream(const protocol::Message& m);

  /// What the loop hands the network thread when it cannot write itself (TLS): a demand or a keep-alive.
  struct StreamOut {
    bool keep_alive = false;
    protocol::ForceDemand demand;
    protocol::KeepAlive alive;
  };
  /// The Welcome's answer was a refusal: retried while busy_retry_s_ lasts, final otherwise.
  void on_refused(const std::exception& e, bool for_now);

  boost::asio::io_context io_;
  boost::asio::ip::tcp::endpoint slave_;
  std::string name_;
  double rate_hz_;
  double reconnect_max_s_;
  std::shared_ptr<const TlsClient> tls_;
  double backoff_s_ = 0.05;
  double busy_retry_s_ = 0.0;
  std::uint64_t started_ns_ = 0;  // [ns] start(): the busy retries count from it
  std::shared_ptr<FrameConnection> conn_;
  boost::asio::steady_timer timer_;
  bool welcomed_ = false;  // io thread: this connection's Welcome arrived
  bool refused_for_now_ = false;  // io thread: this connection closes on a BusyError, to be retried
  bool stopping_ = false;  // io thread

  // The fast path: in the clear, the loop writes each demand onto the socket itself
  // (DirectWriter::write_stream); the mailbox and the wake-up of the network thread are the way over TLS.
  DirectSlot direct_;

  LatestValue<StreamOut> demand_box_;

  // The deadband of F_s (control thread), afresh at each new session (the epoch changes on a Welcome).
  DeadbandConfig deadband_;
  std::atomic<std::uint64_t> epoch_{0};
  std::atomic<bool> deadband_session_{false};
  // The slave's TDPA count as its latest frame carried it (1.7), kept when the connection closes.
  std::atomic<bool> slave_counts_damping_{false};
  std::atomic<std::uint32_t> slave_passivity_ticks_{0};
  std::uint64_t codec_epoch_ = 0;
  std::optional<DeadbandSender<protocol::ForceDemand>> codec_;
  std::atomic<std::uint64_t> ticks_{0}, samples_{0}, keepalives_{0};
  // The slave's stream as it arrives (io thread): the held feedback and the counts.
  DeadbandReceiver<protocol::EnvFeedback> received_;
  double slave_period_us_ = 1000;
  std::atomic<bool> slave_deadbands_{false};
  std::atomic<std::uint64_t> slave_silence_ns_{0};  // [ns] the slave's keep-alive interval, while it deadbands
  std::atomic<std::uint64_t> feedback_samples_{0}, feedback_keepalives_{0};
  std::atomic<std::uint32_t> longest_feedback_hold_{0};
  LatestValue<Feedback> feedback_box_;
  LoopWakeup wakeup_;
  std::atomic<std::uint64_t> reconnects_{0};

  mutable std::mutex mutex_;  // guards the fields below, which only start-up and reports read
  std::condition_variable changed_;
  std::optional<protocol::Welcome> welcome_;
  std::string error_;
  bool fatal_ = false;
  bool link_open_ = false;
  std::thread thread_;
};

}  // namespace forcelink::master
