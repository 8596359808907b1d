#include "view/view_server.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <optional>

#include <spdlog/spdlog.h>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "common/log/wire_text.hpp"
#include "common/net/endpoint.hpp"
#include "view/foxglove.hpp"
#include "view/peer_limits.hpp"
#include "view/scene_json.hpp"

namespace forcelink::view {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = boost::asio::ip::tcp;

namespace {
constexpr std::size_t kMaxWsMessageBytes = 4096;  // a view only ever says which channels it wants

nlohmann::json vec(const protocol::Vec3& v) {
  return nlohmann::json::array({v[0], v[1], v[2]});
}

/// True when the client's Sec-WebSocket-Protocol list offers Foxglove's subprotocol exactly (a token of the
/// comma-separated list, RFC 6455 §11.3.4), not a name that merely contains it.
bool offers_foxglove(std::string_view protocols) {
  while (!protocols.empty()) {
    const auto comma = protocols.find(',');
    std::string_view token = protocols.substr(0, comma);
    while (!token.empty() && (token.front() == ' ' || token.front() == '\t')) token.remove_prefix(1);
    while (!token.empty() && (token.back() == ' ' || token.back() == '\t')) token.remove_suffix(1);
    if (token == foxglove::kSubprotocol) return true;
    if (comma == std::string_view::npos) break;
    protocols.remove_prefix(comma + 1);
  }
  return false;
}
}  // namespace

/// One WebSocket message to write.
struct Outgoing {
  std::string data;
  bool binary = false;
};

/// The HTTP connections' admission (common/net/admission.hpp: a request not yet complete is pending, the
/// oldest pending connection makes room for a newcomer) and the sessions, to close those it evicts. Shared
/// with the sessions, as one may end after the server (in the io_context's teardown).
struct HttpPeers {
  explicit HttpPeers(AdmissionLimits limits) : admission(limits) {}
  Admission admission;
  std::map<Admission::PeerId, std::function<void()>> close;  // each session's way to close itself
  /// Each address's complete requests, rate-limited (nginx's limit_req): a client that reconnects in a loop
  /// gets 429 instead of a greeting built for it each time. Forgotten all at once past kMaxSources (a flood
  /// from many addresses then starts them afresh, and the table stays bounded).
  std::map<std::string, RequestBucket, std::less<>> rates;
  bool allow(const std::string& source) {
    if (rates.size() >= kMaxSources && !rates.count(source)) rates.clear();
    return rates.try_emplace(source, kHttpRequestsPerSecond, kHttpRequestBurst).first->second.take(monotonic_ns());
  }
  static constexpr std::size_t kMaxSources = 4096;
};

std::filesystem::path resolve_target(const ViewOptions& o, std::string_view target) {
  return PageFiles(o.web_root, o.three_dir).resolve(target);
}

/// One view's WebSocket, the page's own or a Foxglove client's: its greeting first (the Welcome, or
/// Foxglove's serverInfo and advertise), then the newest state at the server's rate. Greetings and errors are
/// queued; states are latest-wins (a batch not yet written is replaced by the next). What waits to be written
/// is capped (kMaxQueuedBytesPerPeer) and the client's requests are rate-limited (kRequestsPerSecond): a
/// client past either is dropped, so a client that sends and never reads costs a bounded amount of memory.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, ViewServer& server, bool foxglove)
      : peer_(source_block(socket)),
        ws_(std::move(socket)),
        server_(server),
        foxglove_(foxglove),
        client_(server.has_master()) {}

  void run(http::request<http::string_body> request) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    if (foxglove_)
      ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
        res.set(http::field::sec_websocket_protocol, foxglove::kSubprotocol);
      }));
    ws_.read_message_max(kMaxWsMessageBytes);
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
      if (ec || !self->server_.admit(self)) return;
      if (self->foxglove_) {
        self->queue(foxglove::server_info(self->server_.server_name(), self->server_.session_id(),
                                          self->server_.scene().units()));
        self->queue(foxglove::advertise(self->server_.has_master()));
      } else {
        self->queue(self->server_.welcome_json());
      }
      self->read();
    });
  }

  [[nodiscard]] bool foxglove() const { return foxglove_; }
  [[nodiscard]] const std::string& peer() const { return peer_; }
  [[nodiscard]] const foxglove::Client& client() const { return client_; }

  /// A greeting or an error: always written, in order (or the client dropped when past its cap).
  void queue(std::string text) {
    if (!fits(text.size())) return;
    queued_bytes_ += text.size();
    control_.push_back({std::move(text), false});
    write_next();
  }
  /// This tick's states: replace any not yet written.
  void send_states(std::vector<Outgoing> batch) {
    for (std::size_t i = next_state_; i < states_.size(); ++i) queued_bytes_ -= states_[i].data.size();
    std::size_t bytes = 0;
    for (const Outgoing& o : batch) bytes += o.data.size();
    states_.clear(), next_state_ = 0;
    if (!fits(bytes)) return;
    queued_bytes_ += bytes;
    states_ = std::move(batch);
    write_next();
  }

  /// Closes after what is queued (an error says why first).
  void close(const std::string& why) {
    if (closing_) return;
    closing_ = true;
    close_reason_ = why;
    write_next();
  }

 private:
  /// False, and the client dropped, when `bytes` more would take it past its cap.
  bool fits(std::size_t bytes) {
    if (closed_) return false;
    if (queued_bytes_ + bytes <= kMaxQueuedBytesPerPeer) return true;
    drop("does not read: more than " + std::to_string(kMaxQueuedBytesPerPeer) + " bytes wait for it",
         "not reading");
    return false;
  }

  /// Closes the socket at once, without the close handshake a client that does not read would never
  /// finish: its pending operations end with operation_aborted.
  void drop(const std::string& why, std::string_view kind) {
    if (closed_) return;
    closed_ = true;
    server_.peer_log().warn(peer_, kind,
                            std::string(foxglove_ ? "a Foxglove client " : "a view ") + why +
                                ": dropped, its address refused for a while");
    server_.cool_down(peer_);
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().close(ignored);
    control_.clear(), states_.clear(), queued_bytes_ = 0;
    server_.leave(shared_from_this());
  }

  void write_next() {
    if (writing_ || closed_) return;
    if (!control_.empty()) {
      out_ = std::move(control_.front());
      control_.pop_front();
    } else if (closing_) {
      closed_ = true;
      return ws_.async_close({websocket::close_code::policy_error, close_reason_},
                             [self = shared_from_this()](beast::error_code) { self->server_.leave(self); });
    } else if (next_state_ < states_.size()) {
      out_ = std::move(states_[next_state_++]);
    } else {
      return;
    }
    writing_ = true;
    ws_.binary(out_.binary);
    ws_.async_write(boost::asio::buffer(out_.data),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      self->writing_ = false;
                      self->queued_bytes_ -= std::min(self->queued_bytes_, self->out_.data.size());
                      self->out_ = {};
                      if (ec) {
                        self->closed_ = true;
                        return self->server_.leave(self);
                      }
                      self->write_next();
                    });
  }

  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {  // closed, or a message over the limit (beast refuses it: message_too_big)
        if (ec == websocket::error::message_too_big)
          self->server_.peer_log().warn(self->peer_, "message too big",
                                        "a message over " + std::to_string(kMaxWsMessageBytes) + " bytes: closed");
        self->closed_ = true;
        return self->server_.leave(self);
      }
      if (self->closed_) return;
      if (!self->bucket_.take(monotonic_ns()))
        return self->drop("sends more than " + std::to_string(static_cast<int>(kRequestsPerSecond)) +
                              " requests a second",
                          "request flood");
      const std::string text = beast::buffers_to_string(self->in_.data());
      self->in_.consume(self->in_.size());
      if (!self->handle(text)) return;
      self->read();
    });
  }

  /// One request; false when it closed the session.
  bool handle(const std::string& text) {
    if (foxglove_) {
      // Binary client messages are publishing and service calls: this server advertises neither.
      foxglove::Client::Reply reply =
          ws_.got_binary()
              ? foxglove::Client::Reply{{foxglove::status(2, "binary client messages are not accepted "
                                                             "(no clientPublish, no services)")},
                                        true}
              : client_.handle(text);
      for (auto& s : reply.statuses) {
        // The status may quote the client's own text (an unknown op): escaped before it reaches the log.
        server_.peer_log().warn(peer_, "foxglove status",
                                "a Foxglove client: " +
                                    sanitize_wire_text(nlohmann::json::parse(s).value("message", ""), 160));
        queue(std::move(s));
      }
      if (reply.close) close("not a Foxglove message");
      return !reply.close && !closed_;
    }
    if (const std::string problem = request(text); !problem.empty()) {
      server_.peer_log().warn(peer_, "bad request", problem + ": closed");
      queue(nlohmann::json{{"type", "error"}, {"reason", problem}}.dump());
      close(problem);
      return false;
    }
    return true;
  }

  /// What the page may ask: {"type": "subscribe", "channels": ["state"]} (the only channel there is, and the
  /// default). Anything else is refused, naming it.
  static std::string request(const std::string& text) {
    const auto j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return "a message that is not a JSON object";
    if (j.value("type", "") != "subscribe") return "an unknown request type";
    const auto channels = j.find("channels");
    if (channels == j.end() || !channels->is_array()) return "subscribe without a channels list";
    for (const auto& c : *channels)
      if (!c.is_string() || c.get<std::string>() != "state") return "an unknown channel";
    return "";
  }

  std::string peer_;
  websocket::stream<beast::tcp_stream> ws_;
  ViewServer& server_;
  bool foxglove_;
  foxglove::Client client_;
  RequestBucket bucket_{kRequestsPerSecond, kRequestBurst};
  beast::flat_buffer in_;
  Outgoing out_;
  std::deque<Outgoing> control_;
  std::vector<Outgoing> states_;
  std::size_t next_state_ = 0;
  std::size_t queued_bytes_ = 0;  // control_, the states not yet written, and out_ while it is written
  std::string close_reason_;
  bool writing_ = false, closing_ = false, closed_ = false;
};

namespace {
/// One HTTP request: a file of the page, or the upgrade to a view's WebSocket. Connection: close after it.
/// Pending (its admission's word) until its request is complete: a connection that trickles its request is
/// the first closed when a newcomer needs the slot, and none outlives the request timeout, its response's
/// write included. The response's body is the page's file, shared (view/page_files.hpp), not copied.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, ViewServer& server, std::shared_ptr<HttpPeers> peers, Admission::PeerId id)
      : source_(source_block(socket)), stream_(std::move(socket)), server_(server), peers_(std::move(peers)), id_(id) {}
  ~HttpSession() {
    peers_->admission.left(id_);
    peers_->close.erase(id_);
  }

  void run() {
    peers_->close[id_] = [weak = weak_from_this()] {
      if (const auto self = weak.lock()) self->stream_.close();  // its handlers end with operation_aborted
    };
    parser_.emplace();
    parser_->header_limit(8192);
    parser_->body_limit(1024);
    stream_.expires_after(server_.options().request_timeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec) return;
                       self->peers_->admission.established(self->id_);
                       auto req = self->parser_->release();
                       if (!self->peers_->allow(self->source_)) {
                         self->server_.peer_log().warn(self->source_, "request rate",
                                                       "more than " + std::to_string(static_cast<int>(kHttpRequestsPerSecond)) +
                                                           " requests a second: 429");
                         return self->respond(req, http::status::too_many_requests, "too many requests\n");
                       }
                       self->answer(std::move(req));
                     });
  }

 private:
  void answer(http::request<http::string_body> req) {
    if (websocket::is_upgrade(req)) return upgrade(std::move(req));
    if (req.method() != http::verb::get && req.method() != http::verb::head)
      return respond(req, http::status::method_not_allowed, "GET only\n");
    const PageFile* file = server_.files().find(std::string_view(req.target().data(), req.target().size()));
    if (!file) return respond(req, http::status::not_found, "not a file of the view\n");
    respond(req, http::status::ok, file->body, file->content_type);
  }

  void upgrade(http::request<http::string_body> req) {
    // Foxglove asks for its subprotocol (at whatever path the user typed: "/" usually); the page asks for
    // none, at /ws. A client asking only for subprotocols this server does not speak is told so.
    const std::string protocols(req[http::field::sec_websocket_protocol]);
    const bool foxglove = offers_foxglove(protocols);
    if (!foxglove && !protocols.empty())
      return respond(req, http::status::bad_request,
                     "no such WebSocket subprotocol: this server speaks foxglove.websocket.v1, or none at /ws\n");
    if (!foxglove && req.target() != "/ws")
      return respond(req, http::status::not_found, "no such WebSocket: /ws is the view's\n");
    if (server_.views() >= server_.options().max_views)
      return respond(req, http::status::service_unavailable, "too many views open\n");
    stream_.expires_never();
    std::make_shared<WsSession>(stream_.release_socket(), server_, foxglove)->run(std::move(req));
  }

  void respond(const http::request<http::string_body>& req, http::status status, std::string text) {
    respond(req, status, std::make_shared<const std::string>(std::move(text)), "text/plain; charset=utf-8");
  }
  void respond(const http::request<http::string_body>& req, http::status status,
               std::shared_ptr<const std::string> body, const char* type) {
    auto res = std::make_shared<http::response<http::span_body<const char>>>(status, req.version());
    res->set(http::field::server, "forcelink-view");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(false);
    if (req.method() != http::verb::head) res->body() = {body->data(), body->size()};
    res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res, body](beast::error_code, std::size_t) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  std::string source_;  // its address, for the rate and the log
  beast::tcp_stream stream_;
  ViewServer& server_;
  std::shared_ptr<HttpPeers> peers_;
  Admission::PeerId id_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};
}  // namespace

ViewServer::ViewServer(boost::asio::io_context& io, ViewOptions options, StateSource& source)
    : io_(io),
      options_(std::move(options)),
      source_(source),
      acceptor_(io, options_.listen),
      files_(options_.web_root, options_.three_dir),
      http_peers_(std::make_shared<HttpPeers>(
          AdmissionLimits{options_.max_connections, options_.max_connections,
                          std::clamp<std::size_t>(options_.max_pending_per_source, 1, options_.max_connections)})),
      timer_(io),
      session_id_(std::to_string(std::chrono::system_clock::now().time_since_epoch().count())) {
  scene_ = ViewScene(source_.welcome(), options_.task, options_.obstacles);
  if (options_.igtl_listen) igtl_ = std::make_unique<IgtlBridge>(io, *options_.igtl_listen, log_);
}

bool ViewServer::has_master() const {
  return std::string_view(source_.side()) == "master";
}

std::string ViewServer::server_name() const {
  return std::string("forcelink-") + (has_master() ? "master" : "view") + " (" + scene_.environment + ")";
}

ViewServer::~ViewServer() = default;

void ViewServer::start() {
  accept();
  if (igtl_) igtl_->start();
  timer_.expires_after(std::chrono::milliseconds(0));
  tick();
}

void ViewServer::stop() {
  stopped_ = true;
  beast::error_code ignored;
  acceptor_.close(ignored);
  timer_.cancel();
  if (igtl_) igtl_->stop();
  for (const auto& v : std::set(views_)) v->close("the view server stops");
}

void ViewServer::accept() {
  acceptor_.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec || stopped_) return;
    const std::string source = source_block(socket);
    if (const std::uint64_t left = cool_down_.left_ns(source, monotonic_ns()); left > 0) {
      log_.warn(source, "cooling down",
                "dropped lately for flooding or not reading: refused for " +
                    std::to_string((left + 999'999'999) / 1'000'000'000) + " s more");
      beast::error_code ignored;
      socket.close(ignored);
      return accept();
    }
    const Admission::Decision d = http_peers_->admission.arrive(source);
    for (const Admission::PeerId evicted : d.evicted)
      if (const auto it = http_peers_->close.find(evicted); it != http_peers_->close.end()) it->second();
    if (!d.evicted.empty())
      log_.warn(source, "evicted", "the server is full: the oldest connection without a complete request closed");
    if (d.admitted) {
      std::make_shared<HttpSession>(std::move(socket), *this, http_peers_, *d.admitted)->run();
    } else {
      log_.warn(source, "server full", "every connection has a request in progress: refused");
      beast::error_code ignored;
      socket.close(ignored);  // full of requests being answered: the slots stay with those who have them
    }
    accept();
  });
}

bool ViewServer::admit(const std::shared_ptr<WsSession>& s) {
  if (stopped_ || views_.size() >= options_.max_views) {
    s->close("too many views open");
    return false;
  }
  views_.insert(s);
  log_.info(s->peer(), "view opened", std::string(s->foxglove() ? "a Foxglove client" : "a view") + " opened (" +
                                          std::to_string(views_.size()) + " now)");
  return true;
}

void ViewServer::leave(const std::shared_ptr<WsSession>& s) {
  if (views_.erase(s))
    log_.info(s->peer(), "view closed", std::string(s->foxglove() ? "a Foxglove client" : "a view") + " closed (" +
                                            std::to_string(views_.size()) + " now)");
}

std::string ViewServer::welcome_json() const {
  const protocol::Welcome w = source_.welcome();
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : w.parameters) params[k] = v;
  nlohmann::json path = nlohmann::json::array(), targets = nlohmann::json::array();
  for (const Vec2& p : options_.task.path_m) path.push_back({p.x(), p.y()});
  for (const ReachTarget& t : options_.task.targets) targets.push_back({t.at_m.x(), t.at_m.y(), t.at_m.z()});
  nlohmann::json obstacles = nlohmann::json::array();
  const auto v3 = [](const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  for (const Obstacle& o : options_.obstacles)
    obstacles.push_back({{"name", o.name},
                         {"shape", config::name_of(o.shape, kObstacleShapeNames)},
                         {"centre", v3(o.centre)},
                         {"normal", v3(o.normal.normalized())},
                         {"radius_m", o.radius_m},
                         {"half_size", v3(o.half_size)}});
  return nlohmann::json{{"type", "welcome"},
                        {"environment", w.environment_name},
                        {"period_ns", w.control_period_ns},
                        {"parameters", params},
                        {"rate_hz", options_.rate_hz},
                        {"side", source_.side()},
                        {"obstacles", obstacles},
                        {"scene", page_scene_json(scene_)},
                        {"task",
                         {{"path_m", path},
                          {"rounds", options_.task.rounds},
                          {"desired_depth_m", options_.task.desired_depth_m},
                          {"error_threshold_m", options_.task.error_threshold_m},
                          {"targets", targets},
                          {"target_tolerance_m", options_.task.target_tolerance_m}}}}
      .dump();
}

void ViewServer::tick() {
  // On a fixed schedule (not "a period after the last send"), so the views get the rate on average.
  timer_.expires_at(timer_.expiry() +
                    std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / options_.rate_hz)));
  timer_.async_wait([this](beast::error_code ec) {
    if (ec || stopped_) return;
    log_.flush();
    const std::uint64_t updates = source_.updates();
    const bool watched = !views_.empty() || (igtl_ && igtl_->clients() > 0);
    if (watched && updates != last_updates_) {
      last_updates_ = updates;
      // The count and the state are read one after the other while the source's thread writes: a count
      // read before a frame and a state read after it would send that state again at the next change of
      // the count (seen beside two busy loops: one of 288 states not newer). So the state says what is new.
      const ViewState s = source_.latest();
      const ViewServer::SentKey key{s.slave.slave_tick, s.master.t_s, s.slave_connected};
      if (key != last_sent_) {
        last_sent_ = key;
        send(s);
      }
    }
    tick();
  });
}

void ViewServer::send(const ViewState& s) {
  bool page = false, foxglove = false;
  for (const auto& v : views_) (v->foxglove() ? foxglove : page) = true;
  const std::uint64_t now_ns =
      static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count());
  std::string state;
  if (page) state = page_state_json(s, scene_, ++sent_);
  std::map<foxglove::Channel, std::string> payloads;
  if (foxglove) payloads = foxglove::payloads(s, scene_, now_ns);
  if (igtl_) igtl_->send(s, scene_, now_ns);
  for (const auto& v : std::set(views_)) {  // a copy: a view past its cap leaves the set as it is sent to
    std::vector<Outgoing> batch;
    if (!v->foxglove()) {
      batch.push_back({state, false});
    } else {
      for (const auto& [id, channel] : v->client().subscriptions())
        if (const auto p = payloads.find(channel); p != payloads.end())
          batch.push_back({foxglove::message_data(id, now_ns, p->second), true});
    }
    if (!batch.empty()) v->send_states(std::move(batch));
  }
}

ViewOptions serve_options(const std::string& listen, const std::string& flag, bool allow_remote,
                          const std::string& allow_flag, const std::filesystem::path& web,
                          const std::filesystem::path& three) {
  ViewOptions o;
  o.web_root = web;
  // An installed page carries three.js's build beside it (web/three); a checkout has it from npm.
  const bool three_beside = std::filesystem::is_regular_file(web / "three/three.module.js");
  o.three_dir = !three.empty() ? three : three_beside ? web / "three" : web / "node_modules/three/build";
  if (!std::filesystem::is_regular_file(o.web_root / "index.html"))
    throw ConfigError("the view's page is not at " + web.string() +
                      " (no index.html: it is view/web in the source tree)");
  if (!std::filesystem::is_regular_file(o.three_dir / "three.module.js"))
    throw ConfigError("three.js is not installed at " + o.three_dir.string() +
                      " (./scripts/setup-web installs it from the lock file)");
  o.listen = resolve(parse_host_port(listen, flag), flag);
  if (!o.listen.address().is_loopback() && !allow_remote)
    throw ConfigError(flag + " " + listen + " is not a loopback address; pass " + allow_flag +
                      " to serve the page to other machines");
  return o;
}

std::string page_state_json(const ViewState& s, const ViewScene& scene, std::uint64_t seq) {
  const protocol::EnvFeedback& fb = s.slave;
  const Scene moving = scene.moving(s);
  nlohmann::json j = {{"type", "state"},
                      {"seq", seq},
                      {"tick", fb.slave_tick},
                      {"position", vec(fb.slave_position_m)},
                      {"velocity", vec(fb.slave_velocity_mps)},
                      {"env_force", vec(fb.env_force_n)},
                      {"contact", fb.in_contact},
                      {"depth_m", fb.depth_m},
                      {"demand_zeroed", fb.demand_zeroed},
                      {"model_fault", fb.model_fault},
                      {"obstacle", fb.contact_obstacle == protocol::kNoObstacle ? -1 : fb.contact_obstacle},
                      {"contact_point", vec(fb.contact_point_m)},
                      {"slave_connected", s.slave_connected},
                      {"feedback_frames", s.updates},
                      {"tip", nlohmann::json::array({moving.tip.x(), moving.tip.y(), moving.tip.z()})},
                      {"bodies", scene_json(moving)}};
  if (s.has_master) {
    const TrialRow& m = s.master;
    j["master"] = {{"t_s", m.t_s},
                   {"handle", vec(m.master_position_m)},
                   {"demand", vec(m.demand_n)},
                   {"operator_force", vec(m.operator_force_n)},
                   {"engagement", engagement_name(m.engagement)},
                   {"saturated", m.saturated != 0},
                   {"link_ok", m.link_ok != 0},
                   {"rtt_us", m.rtt_us},
                   {"age_us", m.age_us}};
  }
  return j.dump();
}

}  // namespace forcelink::view
