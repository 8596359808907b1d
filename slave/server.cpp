#include "slave/server.hpp"
#include "common/net/endpoint.hpp"

#include <ctime>

#include <spdlog/spdlog.h>

#include "common/error.hpp"
#include "common/net/frame_connection.hpp"
#include "common/net/tls.hpp"
#include "common/rt/clock.hpp"
#include "slave/session.hpp"

namespace forcelink::slave {

namespace asio = boost::asio;

namespace {
constexpr auto kAcceptPause = std::chrono::milliseconds(100);
/// TLS handshakes at once that only carry a refusal: beyond, a connection to a full TLS slave is closed
/// without a word (each costs the thread a handshake, and the slave is full anyway).
constexpr std::size_t kMaxTlsRefusals = 16;

/// The address a connection comes from, without its port: one host's connections share its budgets.
AdmissionLimits admission_limits(const SlaveConfig& c) {
  return {static_cast<std::size_t>(c.max_connections), static_cast<std::size_t>(c.max_pending),
          static_cast<std::size_t>(c.max_pending_per_source)};
}
}  // namespace

std::string utc_now_iso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

Server::Server(asio::io_context& io, SlaveConfig config, const tcp::endpoint& endpoint,
               std::unique_ptr<Environment> environment)
    : io_(io),
      config_(std::move(config)),
      acceptor_(io),
      session_settings_{config_.handshake_timeout_s, config_.idle_timeout_s, config_.demand_rules(),
                        config_.sessions == Sessions::kShared},
      feedback_(io, [this](const PublishedFeedback& published) { on_feedback(published); }),
      engine_(config_.engine_settings(),
              environment ? std::move(environment) : make_environment(config_.environment), feedback_),
      running_{engine_.environment().name(),
               welcome_parameters(engine_.environment(), config_.demand_rules(),
                                  static_cast<double>(engine_.demand_window_ns()) * 1e-9)},
      admission_(admission_limits(config_)),
      log_summary_timer_(io),
      accept_pause_(io) {
  if (engine_.hardware() && config_.sessions == Sessions::kIndependent)
    throw ConfigError("sessions: independent gives each lockstep controller a copy of the model, and " +
                      running_.name + " is one physical arm: use sessions: shared");
  boost::system::error_code ec;
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw NetworkError("cannot listen on " + endpoint_text(endpoint) + ": " + ec.message());
  port_ = acceptor_.local_endpoint().port();
  if (config_.tls.settings.enabled()) tls_ = make_tls_context(config_.tls.settings, TlsSide::kServer);
  feedback_.set_deadband(config_.deadband, config_.rate_hz);
}

Server::~Server() {
  engine_.stop();
  feedback_.close();
}

void Server::start() {
  feedback_.start();
  engine_.start();
  accept();
}

void Server::accept() {
  acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
    if (stopping_) return;
    if (ec) return on_accept_error(ec);
    on_accepted(std::move(socket));
    accept();
  });
}

void Server::on_accepted(tcp::socket socket) {
  const std::string source = source_block(socket);
  const Admission::Decision decision = admission_.arrive(source);
  for (const auto id : decision.evicted) evict(id);
  if (!decision.admitted) return refuse_over_capacity(std::move(socket), source);
  if (tls_) return accept_tls(std::move(socket), *decision.admitted, source);
  open_session(std::make_shared<FrameConnection>(std::move(socket), idle_timeout()), *decision.admitted, source);
}

void Server::open_session(std::shared_ptr<FrameConnection> connection, std::uint64_t id,
                          const std::string& source) {
  auto session = std::make_shared<Session>(*this, io_, std::move(connection), id, source);
  sessions_.emplace(id, session);
  session->start();
}

void Server::evict(std::uint64_t id) {
  if (const auto it = sessions_.find(id); it != sessions_.end()) {
    const auto session = it->second;  // its close erases it from the map
    return session->refuse(protocol::RejectCode::kServerFull,
                           "server full: closed before its Hello to make room for a newer connection "
                           "(max_pending " + std::to_string(config_.max_pending) + ", max_pending_per_source " +
                               std::to_string(config_.max_pending_per_source) + ")");
  }
  if (const auto it = handshakes_.find(id); it != handshakes_.end())
    if (auto stream = it->second.lock()) {
      boost::system::error_code ignored;
      (*stream)->next_layer().close(ignored);  // its handshake ends with an error, and forgets it
    }
}

void Server::accept_tls(tcp::socket socket, std::uint64_t id, const std::string& source,
                        std::optional<protocol::Reject> refusal) {
  using TlsStream = NetStream::TlsStream;
  boost::system::error_code ec;
  const auto ep = socket.remote_endpoint(ec);
  const std::string peer = ec ? "?" : endpoint_text(ep);
  auto stream =
      std::make_shared<std::unique_ptr<TlsStream>>(std::make_unique<TlsStream>(std::move(socket), *tls_));
  handshakes_.emplace(id, stream);
  if (refusal) ++tls_refusals_under_way_;
  auto timer = std::make_shared<asio::steady_timer>(io_);
  auto done = std::make_shared<bool>(false);
  const bool refusing = refusal.has_value();
  // One ending per connection: the handshake's or the timer's, whichever comes first. A handshake that
  // failed frees its slot; one that succeeded keeps it for the session.
  const auto finish = [this, done, timer, id, source, refusing, peer](const std::string& failure) {
    if (*done) return false;
    *done = true;
    handshakes_.erase(id);
    if (refusing) --tls_refusals_under_way_;
    timer->cancel();
    if (failure.empty()) return true;
    if (!refusing) admission_.left(id);
    peer_log(spdlog::level::warn, source, "TLS refused", "TLS: " + peer + " refused: " + failure);
    return true;
  };
  timer->expires_after(
      std::chrono::nanoseconds(static_cast<std::int64_t>(config_.handshake_timeout_s * 1e9)));
  timer->async_wait([stream, finish, this](const boost::system::error_code& e) {
    if (e || !finish("no TLS handshake within " + std::to_string(config_.handshake_timeout_s) + " s")) return;
    boost::system::error_code ignored;
    (*stream)->next_layer().close(ignored);  // the pending wait or handshake ends with an error
  });
  (*stream)->next_layer().async_wait(
      tcp::socket::wait_read,
      [this, stream, finish, id, source, refusal = std::move(refusal)](const boost::system::error_code& e) {
        if (e || stopping_) return void(finish(e ? e.message() : "shutting down"));
        std::uint8_t first = 0;
        const ssize_t n = ::recv((*stream)->next_layer().native_handle(), &first, 1, MSG_PEEK);
        if (n == 1 && first != 0x16) {  // not a TLS handshake record: a client in the clear
          if (!finish("a client in the clear")) return;
          auto conn = std::make_shared<FrameConnection>(std::move((*stream)->next_layer()));
          conn->send_control(protocol::Reject{protocol::RejectCode::kBadHandshake,
                                      "this slave accepts TLS connections only: give the master tls.ca_file, "
                                      "tls.cert_file and tls.key_file (docs/SECURITY.md)"});
          conn->close_after_flush("client in the clear");
          return;
        }
        tls_handshake(stream, finish, id, source, refusal);
      });
}

void Server::tls_handshake(const std::shared_ptr<std::unique_ptr<NetStream::TlsStream>>& stream,
                           std::function<bool(const std::string&)> finish, std::uint64_t id,
                           const std::string& source, const std::optional<protocol::Reject>& refusal) {
  (*stream)->async_handshake(asio::ssl::stream_base::server, [this, stream, finish, id, source, refusal](
                                                                 const boost::system::error_code& h) {
    if (h) return void(finish(h.message()));
    if (!finish("") || stopping_) return;
    auto identities = certificate_identities((*stream)->native_handle());
    auto conn =
        std::make_shared<FrameConnection>(NetStream(std::move(*stream), std::move(identities)), idle_timeout());
    if (!refusal) return open_session(std::move(conn), id, source);
    // The refusal goes inside TLS: a client in TLS cannot read a frame in the clear.
    conn->send_control(*refusal);
    conn->close_after_flush(refusal->reason);
  });
}

void Server::on_accept_error(const boost::system::error_code& ec) {
  if (ec == asio::error::operation_aborted) return;
  // Out of descriptors (EMFILE, ENFILE) or memory: the pending connection stays in the backlog and the next
  // accept would fail at once. Pause, so the thread keeps serving the sessions it has, and log the count.
  if (accept_errors_.due())
    spdlog::warn("accept failed: {} ({} time(s) since the last report); pausing accepts for {} ms",
                 ec.message(), accept_errors_.take(), kAcceptPause.count());
  accept_pause_.expires_after(kAcceptPause);
  accept_pause_.async_wait([this](const boost::system::error_code& e) {
    if (!e && !stopping_) accept();
  });
}

void Server::refuse_over_capacity(tcp::socket socket, const std::string& source) {
  peer_log(spdlog::level::warn, source, "server full",
           "connection from " + source + " refused: server full (max_connections " +
               std::to_string(config_.max_connections) + ", all past their Hello)");
  protocol::Reject refusal{protocol::RejectCode::kServerFull,
                           "server full: " + std::to_string(config_.max_connections) +
                               " connections (max_connections)"};
  if (tls_) {
    if (tls_refusals_under_way_ >= kMaxTlsRefusals) return;  // the socket closes as it goes out of scope
    return accept_tls(std::move(socket), next_tls_refusal_++, source, std::move(refusal));
  }
  auto conn = std::make_shared<FrameConnection>(std::move(socket));
  conn->send_control(refusal);
  conn->close_after_flush("server full");
}

void Server::peer_log(spdlog::level::level_enum level, std::string_view source, std::string_view kind,
                      const std::string& line) {
  const auto verdict = peer_log_throttle_.allow(source, kind, monotonic_ns());
  // The last second's count rides on this second's first line: a steady flood costs one line a second.
  if (verdict.write && verdict.summary)
    spdlog::log(level, "{} (… {})", line, LogThrottle::text(*verdict.summary));
  else if (verdict.write)
    spdlog::log(level, "{}", line);
  else if (verdict.summary)  // the total cap held this line back: the count still goes out
    spdlog::warn("… {}", LogThrottle::text(*verdict.summary));
  if (!verdict.write) schedule_log_summaries();
}

void Server::schedule_log_summaries() {
  if (log_summary_armed_ || stopping_) return;
  auto due = peer_log_throttle_.next_due_ns();
  if (!due) return;
  // At most one batch a second, so that a flood from many addresses costs lines_total summaries a second.
  due = std::max(*due, last_summaries_ns_ + LogThrottle::kWindowNs);
  log_summary_armed_ = true;
  const std::uint64_t now = monotonic_ns();
  log_summary_timer_.expires_after(std::chrono::nanoseconds(*due > now ? *due - now : 0));
  log_summary_timer_.async_wait([this](const boost::system::error_code& e) {
    log_summary_armed_ = false;
    if (e) return;
    last_summaries_ns_ = monotonic_ns();
    for (const auto& summary : peer_log_throttle_.take_due(last_summaries_ns_))
      spdlog::warn("… {}", LogThrottle::text(summary));
    schedule_log_summaries();
  });
}

void Server::stop(const std::string& why) {
  if (stopping_) return;
  stopping_ = true;
  spdlog::info("shutting down: {}", why);
  boost::system::error_code ec;
  acceptor_.close(ec);
  accept_pause_.cancel();
  log_summary_timer_.cancel();
  engine_.stop();
  feedback_.close();
  for (const auto& [id, weak] : std::map(handshakes_))  // each ends with an error, and its handler with it
    if (auto stream = weak.lock()) {
      boost::system::error_code ignored;
      (*stream)->next_layer().close(ignored);
    }
  auto sessions = sessions_;  // shutdown() removes sessions from the map
  for (auto& [id, s] : sessions) s->shutdown(why);
}

bool Server::take_control(const Session& s, std::string& refusal) {
  const bool independent_lockstep =
      config_.sessions == Sessions::kIndependent && s.mode() == protocol::Mode::kLockstep;
  if (independent_lockstep) return true;  // each has its own model: no slot to share
  // A controller that said Bye and closed may not have been heard of yet: its connection is read on a thread
  // of its own, which hands the Bye to this one. A peer that closed its end holds nothing.
  if (auto it = sessions_.find(controller_.session_id); it != sessions_.end() && it->second->peer_left()) {
    const auto holder = it->second;  // its close erases it from the map
    holder->end("peer closed the connection");
  }
  if (controller_.session_id != 0) {
    refusal = "controller '" + controller_.name + "' (session " + std::to_string(controller_.session_id) +
              ") holds control since " + controller_.since;
    return false;
  }
  controller_ = {s.id(), s.name(), utc_now_iso8601(), s.mode()};
  if (s.mode() == protocol::Mode::kLockstep) feedback_.set_publishing(false);
  peer_log(spdlog::level::info, s.source(), "takes control",
           "session " + std::to_string(s.id()) + ": '" + s.name() + "' takes control (" +
               (s.mode() == protocol::Mode::kLockstep ? "lockstep" : "realtime") + ")");
  return true;
}

void Server::release_control(const Session& s) {
  if (controller_.session_id != s.id()) return;
  feedback_.set_direct_controller(nullptr);
  if (controller_.mode == protocol::Mode::kRealtime) engine_.controller_left();
  feedback_.set_publishing(true);
  peer_log(spdlog::level::info, s.source(), "released control",
           "session " + std::to_string(s.id()) + ": '" + s.name() + "' released control; demand is zero");
  controller_ = {};
}

std::optional<protocol::Reject> Server::admit(const Session& s) {
  using protocol::RejectCode;
  if (stopping_) return protocol::Reject{RejectCode::kShuttingDown, "the slave is shutting down"};
  const auto max_observers = static_cast<std::size_t>(config_.max_observers);
  if (!s.is_controller_candidate() && observer_count() >= max_observers)
    return protocol::Reject{RejectCode::kServerFull,
                            "server full: " + std::to_string(max_observers) + " observers (max_observers)"};
  if (tls_) {
    // Roles from certificates: an identity the config does not grant the role it asks for is refused.
    const Permission may = config_.tls.permission(s.identities());
    const bool wants_control = s.is_controller_candidate();
    if (may < (wants_control ? Permission::kControl : Permission::kObserve)) {
      std::string who;
      for (const auto& id : s.identities()) who += (who.empty() ? "'" : ", '") + id + "'";
      return protocol::Reject{RejectCode::kBadHandshake,
                              "certificate " + (who.empty() ? std::string("without a name") : who) + " may " +
                                  (may == Permission::kObserve ? "only observe" : "do nothing here") +
                                  ", and asked to " + (wants_control ? "control" : "observe") +
                                  " (tls.roles in the slave's config)"};
    }
  }
  std::string refusal;
  if (s.is_controller_candidate() && !take_control(s, refusal))
    return protocol::Reject{RejectCode::kControllerBusy, refusal};
  if (!s.is_controller_candidate()) observed_.store(true, std::memory_order_relaxed);
  admission_.established(s.id());
  return std::nullopt;
}

void Server::left(const Session& s) {
  release_control(s);
  sessions_.erase(s.id());
  admission_.left(s.id());
  observed_.store(observer_count() > 0, std::memory_order_relaxed);
}

void Server::lockstep_feedback(const protocol::EnvFeedback& fb, const Session& from) {
  if (config_.sessions == Sessions::kShared) publish_to_observers(fb, from.id());
}

std::size_t Server::observer_count() const {
  std::size_t n = 0;
  for (const auto& [id, s] : sessions_) n += s->is_observer();
  return n;
}

std::uint64_t Server::period_ns_for(const protocol::Hello& hello) const {
  // Lockstep steps are simulated time: the controller may ask for its own rate. Realtime runs the slave's.
  if (hello.mode == protocol::Mode::kLockstep && hello.requested_rate_hz > 0)
    return period_ns_of(hello.requested_rate_hz);
  return engine_.period_ns();
}

void Server::on_feedback(const PublishedFeedback& published) {
  const protocol::EnvFeedback& fb = published.feedback;
  if (!priority_checked_) {
    priority_checked_ = true;
    if (config_.realtime_priority > 0 && !engine_.loop().priority_applied())
      spdlog::warn(
          "realtime_priority {}: SCHED_FIFO was refused (needs root or CAP_SYS_NICE); normal priority",
          config_.realtime_priority);
  }
  if (engine_.watchdog_trips() != logged_trips_) {
    logged_trips_ = engine_.watchdog_trips();
    spdlog::warn("watchdog: controller silent for more than {} ms, demand zeroed (trip {})",
                 config_.watchdog_ms, logged_trips_);
  }
  if (engine_.skipped_steps() != logged_skips_) {
    logged_skips_ = engine_.skipped_steps();
    spdlog::warn("real-time loop: a period left unstepped, the network thread held the step for a whole "
                 "period ({} so far)",
                 logged_skips_);
  }
  fault_log_.see(fb, engine_.hardware());
  // The controller first (unless the loop wrote it its frame already): it closes the control loop; observers
  // only watch, so they never delay it.
  if (auto it = sessions_.find(controller_.session_id); !published.sent_to_controller && it != sessions_.end() &&
                                                        it->second->is_controller() &&
                                                        it->second->mode() == protocol::Mode::kRealtime)
    it->second->deliver(fb);
  for (auto& [id, s] : sessions_)
    if (s->is_observer()) s->deliver(fb);
}

void Server::publish_to_observers(const protocol::EnvFeedback& fb, std::uint64_t except_session) {
  for (auto& [id, s] : sessions_)
    if (id != except_session && s->is_observer()) s->deliver(fb);
}

}  // namespace forcelink::slave
