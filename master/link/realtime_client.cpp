#include "common/net/endpoint.hpp"
#include "master/link/realtime_client.hpp"

#include <cmath>

#include <spdlog/spdlog.h>

#include "common/error.hpp"
#include "common/net/handshake.hpp"
#include "common/net/tls_hint.hpp"
#include "common/rt/clock.hpp"
#include "common/trial/link_welcome.hpp"

namespace forcelink::master {

namespace asio = boost::asio;
using namespace protocol;

RealtimeClient::RealtimeClient(const asio::ip::tcp::endpoint& slave, std::string name, double rate_hz,
                               double reconnect_max_s, std::shared_ptr<const TlsClient> tls,
                               const DeadbandConfig& deadband)
    : slave_(slave),
      name_(std::move(name)),
      rate_hz_(rate_hz),
      reconnect_max_s_(reconnect_max_s),
      tls_(std::move(tls)),
      timer_(io_),
      deadband_(deadband),
      wakeup_(io_) {}

RealtimeClient::~RealtimeClient() {
  stop("client destroyed");
}

void RealtimeClient::start() {
  started_ns_ = monotonic_ns();
  asio::post(io_, [this] {
    connect();
    wakeup_.wait([this] {
      bool fresh = false;
      const StreamOut& out = demand_box_.read(&fresh);
      if (!fresh || !conn_ || !welcomed_ || !conn_->is_open() || conn_->direct_open()) return;
      if (out.keep_alive)
        conn_->send_stream(out.alive);
      else
        conn_->send_stream(out.demand);
    });
  });
  thread_ = std::thread([this] { io_.run(); });
}

void RealtimeClient::stop(const std::string& reason) {
  if (!thread_.joinable()) return;
  asio::post(io_, [this, reason] {
    stopping_ = true;
    timer_.cancel();
    wakeup_.close();
    direct_.set(nullptr);
    if (conn_) {
      conn_->send_control(Bye{reason});
      conn_->close_after_flush(reason);
    }
  });
  {
    // A slave that never reads would hold the Bye forever: give it a moment, then stop regardless.
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::milliseconds(500), [this] { return !link_open_; });
  }
  io_.stop();
  thread_.join();
}

bool RealtimeClient::wait_connected(std::chrono::milliseconds timeout, const std::atomic<bool>* stop) {
  std::unique_lock lock(mutex_);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto stopped = [stop] { return stop != nullptr && stop->load(); };
  while (!welcome_ && !fatal_ && !stopped() && std::chrono::steady_clock::now() < deadline)
    changed_.wait_for(lock, std::chrono::milliseconds(50), [this] { return welcome_.has_value() || fatal_; });
  if (stopped()) return false;
  if (!welcome_ && error_.empty())
    error_ =
        "no Welcome from " + endpoint_text(slave_) + " within " + std::to_string(timeout.count()) + " ms";
  return welcome_.has_value() && !fatal_;
}

Welcome RealtimeClient::welcome() const {
  std::lock_guard lock(mutex_);
  return welcome_.value_or(Welcome{});
}

std::string RealtimeClient::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

void RealtimeClient::set_fatal(const std::string& why) {
  {
    std::lock_guard lock(mutex_);
    fatal_ = true;
    error_ = why;
  }
  changed_.notify_all();
  spdlog::error("{}", why);
}

void RealtimeClient::send(const ForceDemand& demand) noexcept {
  ticks_.fetch_add(1, std::memory_order_relaxed);
  StreamOut out;
  if (deadband_session_.load(std::memory_order_acquire)) {
    if (const std::uint64_t e = epoch_.load(std::memory_order_acquire); e != codec_epoch_ || !codec_) {
      codec_epoch_ = e;
      codec_.emplace(deadband_, rate_hz_);  // a new session: its first frame is a sample
    }
    switch (codec_->offer(demand)) {
      case PerceptualDeadband::Send::kSample:
        break;
      case PerceptualDeadband::Send::kKeepAlive:
        out.keep_alive = true;
        out.alive = codec_->keep_alive(demand);
        break;
      case PerceptualDeadband::Send::kNothing:
        return;
    }
  }
  (out.keep_alive ? keepalives_ : samples_).fetch_add(1, std::memory_order_relaxed);
  if (out.keep_alive ? direct_.send(out.alive) : direct_.send(demand)) return;
  out.demand = demand;
  demand_box_.publish(out);
  wakeup_.notify();
}

std::uint64_t RealtimeClient::silence_allowance_ns() const noexcept {
  // The feedback's age is the time since the master sent the frame the slave echoes: up to one master
  // keep-alive interval before the master's newest (it sent nothing newer), and the slave's frame carrying
  // that echo up to one slave keep-alive interval after the slave applied it. Each side's silence by
  // design adds to the plain link's bound (docs/DATA_REDUCTION.md, "The master's watchdog").
  const std::uint64_t own = deadband_session_.load(std::memory_order_relaxed)
                                ? static_cast<std::uint64_t>(deadband_.keepalive_ticks(rate_hz_) * 1e9 / rate_hz_)
                                : 0;
  return own + slave_silence_ns_.load(std::memory_order_relaxed);
}

std::optional<DeadbandCounts> RealtimeClient::deadband_counts() const {
  if (!deadband_.on() && !slave_deadbands_.load()) return std::nullopt;
  DeadbandCounts c;
  c.ticks = ticks_.load();
  c.demand_samples = samples_.load();
  c.demand_keepalives = keepalives_.load();
  c.feedback_samples = feedback_samples_.load();
  c.feedback_keepalives = feedback_keepalives_.load();
  c.longest_feedback_hold = longest_feedback_hold_.load();
  return c;
}

std::optional<std::uint64_t> RealtimeClient::slave_passivity_ticks() const {
  if (!slave_counts_damping_.load()) return std::nullopt;
  return slave_passivity_ticks_.load();
}

void RealtimeClient::on_stream(const Message& m) {
  if (const auto* fb = std::get_if<EnvFeedback>(&m)) {
    feedback_samples_.fetch_add(1, std::memory_order_relaxed);
    slave_passivity_ticks_.store(fb->passivity_ticks, std::memory_order_relaxed);
    received_.sample(*fb);
    // A deadbanding slave's frame answers its echo only when it left on the tick that applied the echoed
    // demand (it then carries that demand's wait); a later one carries the same echo, older by its wait for
    // the deadband. Every frame of a slave without one leaves on its tick.
    const bool answer = !slave_silence_ns_.load(std::memory_order_relaxed) || fb->demand_wait_ns != kNoDemandWait;
    feedback_box_.publish({*fb, monotonic_ns(), true, 0.0, answer});
    return;
  }
  const auto& alive = std::get<KeepAlive>(m);
  feedback_keepalives_.fetch_add(1, std::memory_order_relaxed);
  slave_passivity_ticks_.store(alive.passivity_ticks, std::memory_order_relaxed);
  // Nothing held yet and no sample in the keep-alive (a 1.7 slave's): the loop still sees no feedback, and
  // renders nothing. A 1.8 keep-alive carries the slave's last sample, so a lost first one is held too.
  if (!received_.keep_alive(alive)) return;
  longest_feedback_hold_.store(received_.longest_stated_hold_ticks(), std::memory_order_relaxed);
  // A keep-alive's echo is no answer: it left up to a keep-alive interval after the tick that applied it.
  feedback_box_.publish(
      {*received_.held(), monotonic_ns(), true, received_.stated_hold_ticks() * slave_period_us_, false});
}

void RealtimeClient::connect() {
  auto socket = std::make_shared<asio::ip::tcp::socket>(io_);
  timer_.expires_after(std::chrono::seconds(1));
  timer_.async_wait([socket](const boost::system::error_code& ec) {
    if (!ec) socket->close();  // a connect that hangs is abandoned after 1 s
  });
  socket->async_connect(slave_, [this, socket](const boost::system::error_code& ec) {
    timer_.cancel();
    if (stopping_) return;
    if (ec) {
      {
        std::lock_guard lock(mutex_);
        error_ = "cannot connect to " + endpoint_text(slave_) + ": " + ec.message();
      }
      schedule_reconnect();
      return;
    }
    if (tls_) return handshake(socket);
    open(NetStream(std::move(*socket)));
  });
}

void RealtimeClient::handshake(std::shared_ptr<asio::ip::tcp::socket> socket) {
  using TlsStream = NetStream::TlsStream;
  auto stream = std::make_shared<std::unique_ptr<TlsStream>>(
      std::make_unique<TlsStream>(std::move(*socket), *tls_->context));
  expect_peer_name((*stream)->native_handle(), tls_->server_name);
  timer_.expires_after(std::chrono::seconds(2));
  timer_.async_wait([stream](const boost::system::error_code& ec) {
    boost::system::error_code ignored;
    if (!ec) (*stream)->next_layer().close(ignored);  // a handshake that hangs is abandoned after 2 s
  });
  (*stream)->async_handshake(
      asio::ssl::stream_base::client, [this, stream](const boost::system::error_code& ec) {
        timer_.cancel();
        if (stopping_) return;
        if (ec) {
          const std::string where = endpoint_text(slave_);
          if (ec.category() == asio::error::get_ssl_category()) {
            // A certificate refused (theirs or ours) stays refused: say so once, do not hammer the slave.
            const std::string why = ec.message() + peer_certificate_note((*stream)->native_handle());
            return set_fatal("TLS handshake with " + where + " failed: " + why + plain_peer_hint(why));
          }
          {
            std::lock_guard lock(mutex_);
            error_ = "TLS handshake with " + where + ": " + ec.message();
          }
          return schedule_reconnect();
        }
        open(NetStream(std::move(*stream), certificate_identities((*stream)->native_handle())));
      });
}

void RealtimeClient::open(NetStream stream) {
  welcomed_ = false;
  {
    std::lock_guard lock(mutex_);
    link_open_ = true;
  }
  conn_ = std::make_shared<FrameConnection>(std::move(stream));
  conn_->start({[this](const FrameHeader&, Message&& m) { on_message(std::move(m)); },
                [](ProtocolError, const std::string& detail, const FrameHeader&) {
                  spdlog::error("protocol error from the slave: {}", detail);
                },
                [this](const std::string& why) { on_closed(why); }});
  conn_->send_control(make_hello(Role::kController, Mode::kRealtime, rate_hz_, name_));
}

void RealtimeClient::schedule_reconnect() {
  if (stopping_) return;
  timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(backoff_s_)));
  backoff_s_ = std::min(backoff_s_ * 2.0, reconnect_max_s_);
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || stopping_) return;
    reconnects_.fetch_add(1);
    connect();
  });
}

void RealtimeClient::on_message(Message&& m) {
  if (!welcomed_) {
    try {
      const Welcome w = accept_welcome(m);
      conn_->set_peer_minor(w.version.minor);  // a 1.3 slave gets 1.3 demands
      welcomed_ = true;
      received_.reset();
      slave_period_us_ = static_cast<double>(w.control_period_ns) * 1e-3;
      const DeadbandConfig slave_deadband = LinkWelcome::decode(w.parameters).feedback_deadband();
      slave_deadbands_.store(slave_deadband.on());
      // A 1.7 slave deadbands a 1.7 session too; a 1.8 one only a 1.8 session (this one, then).
      slave_silence_ns_.store(slave_deadband.on() && w.version.minor >= 7
                                  ? static_cast<std::uint64_t>(std::llround(slave_deadband.keepalive_ms * 1e6))
                                  : 0);
      // A slave of 1.6 or before knows no keep-alive, and a 1.7 one's carries no sample, so that a demand
      // whose frame the latest-value slot replaced would be lost for good: both get a demand every tick.
      deadband_session_.store(deadband_.on() && w.version.minor >= 8);
      slave_counts_damping_.store(w.version.minor >= 7);  // a 1.7 slave's frames carry its TDPA count
      slave_passivity_ticks_.store(0);
      epoch_.fetch_add(1);
      conn_->enable_direct();
      direct_.set(conn_);
      backoff_s_ = 0.05;
      {
        std::lock_guard lock(mutex_);
        welcome_ = w;
        error_.clear();
      }
      changed_.notify_all();
      spdlog::info("connected to the slave: {} (session {}, period {} us)", w.environment_name, w.session_id,
                   w.control_period_ns / 1000);
    } catch (const BusyError& e) {
      on_refused(e, true);
    } catch (const std::exception& e) {
      on_refused(e, false);
    }
    return;
  }
  if (std::holds_alternative<EnvFeedback>(m) || std::holds_alternative<KeepAlive>(m)) {
    on_stream(m);
  } else if (auto* bye = std::get_if<Bye>(&m)) {
    spdlog::warn("slave said bye: {}", bye->reason);
  }
}

void RealtimeClient::on_refused(const std::exception& e, bool for_now) {
  const double waited_s = static_cast<double>(monotonic_ns() - started_ns_) * 1e-9;
  if (for_now && waited_s < busy_retry_s_) {
    spdlog::warn("{}; trying again (for up to {} s in all: busy_retry_s)", e.what(), busy_retry_s_);
    {
      std::lock_guard lock(mutex_);
      error_ = e.what();
    }
    refused_for_now_ = true;  // on_closed schedules the retry, without a line of its own
    conn_->close("refused for now");
    return;
  }
  set_fatal(for_now && busy_retry_s_ > 0
                ? fmt::format("{} (still, after {:g} s of retries: busy_retry_s)", e.what(), busy_retry_s_)
                : std::string(e.what()));
  stopping_ = true;
  conn_->close("refused");
}

void RealtimeClient::on_closed(const std::string& why) {
  direct_.set(nullptr);
  deadband_session_.store(false);
  slave_silence_ns_.store(0);
  received_.reset();
  feedback_box_.publish({});  // no connection: the loop sees invalid feedback and renders zero at once
  {
    std::lock_guard lock(mutex_);
    link_open_ = false;
  }
  changed_.notify_all();
  if (stopping_) return;
  if (!std::exchange(refused_for_now_, false)) spdlog::warn("link to the slave lost ({}); reconnecting", why);
  schedule_reconnect();
}

}  // namespace forcelink::master
