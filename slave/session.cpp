#include "slave/session.hpp"

#include <cmath>

#include <spdlog/spdlog.h>

#include "common/log/wire_text.hpp"
#include "common/rt/clock.hpp"

namespace forcelink::slave {

namespace asio = boost::asio;
using namespace protocol;

namespace {
/// An observer gets at least one frame every 10^6 ticks (17 min at 1 kHz) whatever rate it asks for.
constexpr std::uint64_t kMaxObserverDecimation = 1'000'000;
}  // namespace

Session::Session(SessionHost& host, asio::io_context& io, std::shared_ptr<FrameConnection> connection,
                 std::uint64_t id, std::string source)
    : host_(host), io_(io), conn_(std::move(connection)), id_(id), source_(std::move(source)), timer_(io) {}

std::string Session::who() const {
  return "session " + std::to_string(id_) + " ('" + name_ + "') from " + conn_->peer();
}

void Session::log(spdlog::level::level_enum level, std::string_view kind, const std::string& line) {
  host_.peer_log(level, source_, kind, line);
}

Session::~Session() {
  // The own reader calls into this session: it ends before the session does.
  if (conn_->reads_on_own_thread()) conn_->close("session ended");
}

void Session::start() {
  spdlog::debug("session {}: connection from {}", id_, conn_->peer());
  // The server owns the session and the session its connection; the connection's handlers only point back
  // (weakly), so no cycle keeps either alive after the server lets go.
  std::weak_ptr<Session> weak = weak_from_this();
  conn_->start({[weak](const FrameHeader& h, Message&& m) {
                  if (auto s = weak.lock()) s->on_message(h, std::move(m));
                },
                [weak](ProtocolError e, const std::string& d, const FrameHeader& h) {
                  if (auto s = weak.lock()) s->on_protocol_error(e, d, h);
                },
                [weak](const std::string& why) {
                  if (auto s = weak.lock()) s->on_closed(why);
                }});
  auto self = shared_from_this();
  // A connection that never completes the handshake is dropped after handshake_timeout_s.
  timer_.expires_after(std::chrono::nanoseconds(
      static_cast<std::int64_t>(host_.session_settings().handshake_timeout_s * 1e9)));
  timer_.async_wait([self](const boost::system::error_code& ec) {
    if (!ec && !self->active_)
      self->refuse(RejectCode::kBadHandshake, "no Hello within the handshake timeout");
  });
}

void Session::arm_idle_timer() {
  // Due exactly idle_timeout_s after the last whole frame: when it fires early (a frame came meanwhile),
  // it is set again for the new due time.
  const auto idle_ns = saturating_u64(host_.session_settings().idle_timeout_s * 1e9);
  const std::uint64_t due = conn_->last_frame_ns() + idle_ns;
  const std::uint64_t now = monotonic_ns();
  timer_.expires_after(std::chrono::nanoseconds(due > now ? due - now : 0));
  timer_.async_wait([self = shared_from_this(), idle_ns](const boost::system::error_code& ec) {
    if (ec || !self->conn_->is_open()) return;
    if (monotonic_ns() - self->conn_->last_frame_ns() >= idle_ns) {
      self->log(spdlog::level::warn, "idle",
                self->who() + ": silent for " + std::to_string(self->host_.session_settings().idle_timeout_s) +
                    " s, closing");
      self->conn_->send_control(Bye{"idle timeout"});
      self->conn_->close_after_flush("idle timeout");
      return;
    }
    self->arm_idle_timer();
  });
}

void Session::on_message(const FrameHeader& h, Message&& m) {
  if (!active_) {
    if (auto* hello = std::get_if<Hello>(&m)) return on_hello(*hello);
    return refuse(RejectCode::kBadHandshake, "expected Hello as the first message, got type " +
                                                 std::to_string(static_cast<int>(type_of(m))));
  }
  std::visit(
      [&](const auto& msg) {
        using T = std::decay_t<decltype(msg)>;
        if constexpr (std::is_same_v<T, ForceDemand>) {
          on_demand(h, msg);
        } else if constexpr (std::is_same_v<T, KeepAlive>) {
          on_keep_alive(h, msg);
        } else if constexpr (std::is_same_v<T, Heartbeat>) {
        } else if constexpr (std::is_same_v<T, Bye>) {
          // The Bye is the last frame read (docs/PROTOCOL.md): what was answered goes out, nothing after it.
          log(spdlog::level::info, "bye", who() + ": bye (" + sanitize_wire_text(msg.reason) + ")");
          conn_->close_after_flush("peer said bye");
        } else if constexpr (std::is_same_v<T, Hello>) {
          violation("a second Hello");
        } else {
          violation("a message a master may not send (type " +
                    std::to_string(static_cast<int>(type_of(msg))) + ")");
        }
      },
      m);
}

void Session::on_hello(const Hello& hello) {
  // The name goes into log lines and into the next controller's Reject: never as the peer's raw bytes.
  name_ = hello.client_name.empty() ? "unnamed" : sanitize_wire_text(hello.client_name);
  const auto version = negotiate({kVersionMajor, kVersionMinor}, hello.version);
  if (!version)
    return refuse(RejectCode::kIncompatibleVersion,
                  incompatible_version_reason({kVersionMajor, kVersionMinor}, hello.version));
  conn_->set_peer_minor(version->minor);  // a 1.2 peer gets feedback without the 1.3 contact detail
  role_ = hello.role;
  mode_ = hello.mode;
  // Under TDPA the forward channel lets out only what the master says it put in: a controller that cannot
  // say it (before 1.4) would have every demand damped to nothing. Refused, saying why.
  if (role_ == Role::kController && version->minor < 4 &&
      host_.session_settings().demand.passivity == PassivityMode::kTdpa)
    return refuse(RejectCode::kUnsupported,
                  "this slave runs passivity: tdpa, which needs a controller of protocol 1.4 or later (it "
                  "sends its energy with each demand); this one speaks 1." +
                      std::to_string(version->minor));
  if (const auto refusal = host_.admit(*this)) return refuse(refusal->code, refusal->reason);
  const std::uint64_t period_ns = host_.period_ns_for(hello);
  if (role_ == Role::kObserver && hello.requested_rate_hz > 0) {
    // A live view rarely needs 1 kHz: an observer asking for less gets every n-th tick and costs n times
    // less.
    const double slave_rate = 1e9 / static_cast<double>(period_ns);
    observer_every_ = std::clamp<std::uint64_t>(
        saturating_u64(std::floor(slave_rate / hello.requested_rate_hz)), 1, kMaxObserverDecimation);
  }
  Welcome w;
  w.version = *version;
  w.session_id = id_;
  w.control_period_ns = period_ns * (role_ == Role::kObserver ? observer_every_ : 1);  // what this peer gets
  if (role_ == Role::kController && mode_ == Mode::kLockstep) {
    // Each lockstep controller starts a fresh model: a replay is reproducible bit for bit (hardware is
    // borrowed as it stands).
    auto env = host_.lockstep_environment();
    const DemandRules& rules = host_.session_settings().demand;
    w.environment_name = env->name();
    w.parameters = welcome_parameters(*env, rules);
    lockstep_core_.emplace(std::move(env), rules);
    lockstep_dt_ = static_cast<double>(period_ns) * 1e-9;
  } else {
    w.environment_name = host_.running_environment().name;
    w.parameters = host_.running_environment().parameters;
  }
  active_ = true;
  conn_->send_control(w);
  if (lockstep_core_ && host_.session_settings().lockstep_on_own_thread) {
    lockstep_wakeup_.emplace(io_);
    lockstep_wakeup_->wait([weak = weak_from_this()] {
      if (auto s = weak.lock()) s->publish_lockstep();
    });
    conn_->read_on_own_thread([this](const FrameHeader& h, const ForceDemand& d) { on_own_demand(h, d); });
  }
  if (role_ == Role::kController && mode_ == Mode::kRealtime) {
    conn_->enable_direct();  // once the Welcome is written; in the clear only
    host_.direct_controller(conn_);
  }
  log(spdlog::level::info, "joined",
      "session " + std::to_string(id_) + ": '" + name_ + "' joined as " +
          (role_ == Role::kController ? "controller" : "observer") + " (" +
          (mode_ == Mode::kLockstep ? "lockstep" : "realtime") + "), protocol " + to_string(*version) +
          (conn_->reads_on_own_thread() ? ", read on its own thread" : ""));
  timer_.cancel();
  arm_idle_timer();
}

std::optional<std::string> Session::sequence_problem(const FrameHeader& h) {
  // TCP never reorders, so a sequence that does not advance is a broken or replaying peer.
  if (last_sequence_ && static_cast<std::int32_t>(h.sequence - *last_sequence_) <= 0)
    return "ForceDemand sequence went backwards (" + std::to_string(*last_sequence_) + " then " +
           std::to_string(h.sequence) + ")";
  last_sequence_ = h.sequence;
  return std::nullopt;
}

EnvFeedback Session::step_lockstep(const FrameHeader& h, const ForceDemand& d) {
  const EnvFeedback fb = lockstep_core_->step(d, false, h.sequence, h.timestamp_ns, lockstep_dt_);
  fault_log_.see(fb, lockstep_core_->hardware());
  return fb;
}

void Session::on_own_demand(const FrameHeader& h, const ForceDemand& d) {
  if (own_failed_) return;
  if (auto problem = sequence_problem(h)) {
    own_failed_ = true;
    asio::post(io_, [weak = weak_from_this(), what = std::move(*problem)] {
      if (auto s = weak.lock()) s->violation(what);
    });
    return;
  }
  const EnvFeedback fb = step_lockstep(h, d);
  // False only once the io thread has taken the socket back to close it.
  conn_->answer_on_own_thread(fb);
  if (host_.observed()) {
    lockstep_box_.publish(fb);
    lockstep_wakeup_->notify();
  }
}

void Session::publish_lockstep() {
  bool fresh = false;
  const EnvFeedback& fb = lockstep_box_.read(&fresh);
  if (fresh && active_) host_.lockstep_feedback(fb, *this);
}

void Session::on_demand(const FrameHeader& h, const ForceDemand& d) {
  if (role_ != Role::kController) return violation("an observer sent a ForceDemand");
  if (auto problem = sequence_problem(h)) return violation(*problem);
  if (lockstep_core_) {
    const EnvFeedback fb = step_lockstep(h, d);
    conn_->send_answer(fb);  // every demand gets its answer, in order, even when the peer pipelines
    host_.lockstep_feedback(fb, *this);
    return;
  }
  held_demand_ = d;
  host_.realtime_demand(d, h.sequence, h.timestamp_ns,
                        demand_delay_.excess_ns(h.timestamp_ns, conn_->last_frame_ns()));
}

void Session::on_keep_alive(const FrameHeader& h, const KeepAlive& k) {
  // Only a real-time controller that deadbands its demands sends these (1.7): it is alive, and the demand
  // it sent last still holds, brought up to date by the keep-alive (common/codec/deadband_messages.hpp) —
  // since 1.8 the demand the keep-alive itself carries.
  if (role_ != Role::kController || lockstep_core_ || conn_->peer_minor() < 7)
    return violation("a KeepAlive outside a real-time controller's session of 1.7 or later");
  if (auto problem = sequence_problem(h)) return violation(*problem);
  // Nothing held and no sample in the keep-alive (a 1.7 master's): the engine's watchdog keeps it at zero.
  // A 1.8 keep-alive carries the master's last demand, so a first one whose frame was lost is held too.
  if (!hold_keep_alive(held_demand_, k)) return;
  host_.realtime_demand(*held_demand_, h.sequence, h.timestamp_ns,
                        demand_delay_.excess_ns(h.timestamp_ns, conn_->last_frame_ns()));
}

void Session::deliver(const EnvFeedback& fb) {
  // The direct stream is on: the loop writes the controller's frames itself, and one that was handed here
  // before it opened is stale by now (send_stream would also close the direct writer).
  if (conn_->direct_open()) return;
  if (role_ == Role::kObserver && last_delivered_tick_ != 0 &&
      fb.slave_tick - last_delivered_tick_ < observer_every_)
    return;
  last_delivered_tick_ = fb.slave_tick;
  conn_->send_stream(fb);
}

void Session::on_protocol_error(ProtocolError e, const std::string& detail, const FrameHeader& h) {
  if (e == ProtocolError::kIncompatibleMajor)
    return refuse(RejectCode::kIncompatibleVersion,
                  incompatible_version_reason({kVersionMajor, kVersionMinor}, h.version));
  log(spdlog::level::warn, "protocol error", who() + ": protocol error: " + detail + "; closing this session");
  // The stream from the peer has lost its framing; ours has not: say why before closing.
  conn_->send_control(Bye{"protocol error: " + detail});
  conn_->close_after_flush("protocol error: " + detail);
}

void Session::refuse(RejectCode code, const std::string& reason) {
  log(spdlog::level::warn, "refused", who() + ": refused: " + reason);
  conn_->send_control(Reject{code, reason});
  conn_->close_after_flush("refused: " + reason);
}

void Session::violation(const std::string& what) {
  log(spdlog::level::warn, "protocol violation",
      who() + ": protocol violation: " + what + "; closing this session");
  conn_->send_control(Bye{"protocol violation: " + what});
  conn_->close_after_flush("protocol violation");
}

void Session::shutdown(const std::string& why) {
  timer_.cancel();
  if (!active_) return refuse(RejectCode::kShuttingDown, "the slave is shutting down: " + why);
  conn_->send_control(Bye{why});
  conn_->close_after_flush(why);
}

void Session::on_closed(const std::string& why) {
  if (why.rfind("peer does not read", 0) == 0)
    log(spdlog::level::warn, "does not read", who() + ": closed: " + why);
  else if (active_)
    log(spdlog::level::info, "closed",
        who() + ": closed (" + why + ")" +
            (lockstep_core_ && lockstep_core_->passivity_ticks() > 0
                 ? ", TDPA damped " + std::to_string(lockstep_core_->passivity_ticks()) + " ticks here"
                 : ""));
  else  // never joined: its refusal or protocol error said why already
    spdlog::debug("{}: closed ({})", who(), why);
  timer_.cancel();
  if (lockstep_wakeup_) lockstep_wakeup_->close();  // the own reader has ended (the close joined it)
  active_ = false;
  host_.left(*this);  // releases control if this session held it
}

}  // namespace forcelink::slave
