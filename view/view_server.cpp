#include "view/view_server.hpp"

#include <chrono>
#include <deque>
#include <fstream>
#include <optional>

#include <spdlog/spdlog.h>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "common/net/endpoint.hpp"
#include "view/foxglove.hpp"
#include "view/scene_json.hpp"

namespace forcelink::view {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = boost::asio::ip::tcp;

namespace {
constexpr std::size_t kMaxFileBytes = 8 << 20;    // three.module.js is about 1.3 MB
constexpr std::size_t kMaxWsMessageBytes = 4096;  // a view only ever says which channels it wants

nlohmann::json vec(const protocol::Vec3& v) {
  return nlohmann::json::array({v[0], v[1], v[2]});
}

const char* content_type(const std::filesystem::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js") return "text/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".json") return "application/json";
  return "application/octet-stream";
}
}  // namespace

/// One WebSocket message to write.
struct Outgoing {
  std::string data;
  bool binary = false;
};

std::filesystem::path resolve_target(const ViewOptions& o, std::string_view target) {
  namespace fs = std::filesystem;
  target = target.substr(0, target.find('?'));
  if (target.empty() || target.front() != '/') return {};
  std::string_view rel = target.substr(1);
  fs::path root = o.web_root;
  if (rel.empty()) rel = "index.html";
  if (rel.starts_with("three/")) root = o.three_dir, rel.remove_prefix(6);
  if (rel.empty() || rel.size() > 200 || rel.find("..") != std::string_view::npos ||
      rel.find("//") != std::string_view::npos || rel.front() == '/')
    return {};
  for (char c : rel)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' || c == '/'))
      return {};
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return {};
  const fs::path file = fs::weakly_canonical(base / fs::path(rel), ec);
  if (ec || !fs::is_regular_file(file, ec)) return {};
  // A symbolic link out of the folder is outside it too.
  const auto [b, f] = std::mismatch(base.begin(), base.end(), file.begin(), file.end());
  if (b != base.end()) return {};
  return file;
}

/// One view's WebSocket, the page's own or a Foxglove client's: its greeting first (the Welcome, or
/// Foxglove's serverInfo and advertise), then the newest state at the server's rate. Greetings and errors are
/// queued; states are latest-wins (a batch not yet written is replaced by the next), so a slow view never
/// queues.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, ViewServer& server, bool foxglove)
      : ws_(std::move(socket)), server_(server), foxglove_(foxglove), client_(server.has_master()) {}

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
  [[nodiscard]] const foxglove::Client& client() const { return client_; }

  /// A greeting or an error: always written, in order.
  void queue(std::string text) {
    control_.push_back({std::move(text), false});
    write_next();
  }
  /// This tick's states: replace any not yet written.
  void send_states(std::vector<Outgoing> batch) {
    states_ = std::move(batch);
    next_state_ = 0;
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
          spdlog::warn("view: a message over {} bytes: closed", kMaxWsMessageBytes);
        return self->server_.leave(self);
      }
      const bool binary = self->ws_.got_binary();
      const std::string text = beast::buffers_to_string(self->in_.data());
      self->in_.consume(self->in_.size());
      if (self->foxglove_) {
        // Binary client messages are publishing and service calls: this server advertises neither.
        foxglove::Client::Reply reply =
            binary ? foxglove::Client::Reply{{foxglove::status(2,
                                                               "binary client messages are not accepted "
                                                               "(no clientPublish, no services)")},
                                             true}
                   : self->client_.handle(text);
        for (auto& s : reply.statuses) {
          spdlog::warn("view: a Foxglove client: {}", nlohmann::json::parse(s).value("message", ""));
          self->queue(std::move(s));
        }
        if (reply.close) return self->close("not a Foxglove message");
      } else if (const std::string problem = self->request(text); !problem.empty()) {
        spdlog::warn("view: {}: closed", problem);
        self->queue(nlohmann::json{{"type", "error"}, {"reason", problem}}.dump());
        return self->close(problem);
      }
      self->read();
    });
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

  websocket::stream<beast::tcp_stream> ws_;
  ViewServer& server_;
  bool foxglove_;
  foxglove::Client client_;
  beast::flat_buffer in_;
  Outgoing out_;
  std::deque<Outgoing> control_;
  std::vector<Outgoing> states_;
  std::size_t next_state_ = 0;
  std::string close_reason_;
  bool writing_ = false, closing_ = false, closed_ = false;
};

namespace {
/// One HTTP request: a file of the page, or the upgrade to a view's WebSocket. Connection: close after it.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, ViewServer& server)
      : stream_(std::move(socket)), server_(server), connections_(server.connections) {
    ++*connections_;
  }
  ~HttpSession() { --*connections_; }

  void run() {
    parser_.emplace();
    parser_->header_limit(8192);
    parser_->body_limit(1024);
    stream_.expires_after(server_.options().request_timeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (!ec) self->answer(self->parser_->release());
                     });
  }

 private:
  void answer(http::request<http::string_body> req) {
    if (websocket::is_upgrade(req)) {
      // Foxglove asks for its subprotocol (at whatever path the user typed: "/" usually); the page asks for
      // none, at /ws. A client asking only for subprotocols this server does not speak is told so.
      const std::string protocols(req[http::field::sec_websocket_protocol]);
      const bool foxglove = protocols.find(foxglove::kSubprotocol) != std::string::npos;
      if (!foxglove && !protocols.empty())
        return respond(
            req, http::status::bad_request,
            "no such WebSocket subprotocol: this server speaks foxglove.websocket.v1, or none at /ws\n");
      if (!foxglove && req.target() != "/ws")
        return respond(req, http::status::not_found, "no such WebSocket: /ws is the view's\n");
      if (server_.views() >= server_.options().max_views)
        return respond(req, http::status::service_unavailable, "too many views open\n");
      stream_.expires_never();
      return std::make_shared<WsSession>(stream_.release_socket(), server_, foxglove)->run(std::move(req));
    }
    if (req.method() != http::verb::get && req.method() != http::verb::head)
      return respond(req, http::status::method_not_allowed, "GET only\n");
    const auto file =
        resolve_target(server_.options(), std::string_view(req.target().data(), req.target().size()));
    if (file.empty()) return respond(req, http::status::not_found, "not a file of the view\n");
    std::ifstream in(file, std::ios::binary);
    std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) return respond(req, http::status::internal_server_error, "cannot read\n");
    if (body.size() > kMaxFileBytes) return respond(req, http::status::internal_server_error, "too large\n");
    respond(req, http::status::ok, std::move(body), content_type(file));
  }

  void respond(const http::request<http::string_body>& req, http::status status, std::string body,
               const char* type = "text/plain; charset=utf-8") {
    auto res = std::make_shared<http::response<http::string_body>>(status, req.version());
    res->set(http::field::server, "forcelink-view");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(false);
    res->body() = req.method() == http::verb::head ? std::string() : std::move(body);
    res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code, std::size_t) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  beast::tcp_stream stream_;
  ViewServer& server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<std::atomic<std::size_t>> connections_;
};
}  // namespace

ViewServer::ViewServer(boost::asio::io_context& io, ViewOptions options, StateSource& source)
    : io_(io),
      options_(std::move(options)),
      source_(source),
      acceptor_(io, options_.listen),
      timer_(io),
      session_id_(std::to_string(std::chrono::system_clock::now().time_since_epoch().count())) {
  scene_ = ViewScene(source_.welcome(), options_.task, options_.obstacles);
  if (options_.igtl_listen) igtl_ = std::make_unique<IgtlBridge>(io, *options_.igtl_listen);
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
    if (connections->load() >= options_.max_connections) {
      beast::error_code ignored;
      socket.close(ignored);  // a flood: the slots stay with those who have them
    } else {
      std::make_shared<HttpSession>(std::move(socket), *this)->run();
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
  spdlog::info("view: a view opened ({} now)", views_.size());
  return true;
}

void ViewServer::leave(const std::shared_ptr<WsSession>& s) {
  if (views_.erase(s)) spdlog::info("view: a view closed ({} now)", views_.size());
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
    const std::uint64_t updates = source_.updates();
    const bool watched = !views_.empty() || (igtl_ && igtl_->clients() > 0);
    if (watched && updates != last_updates_) {
      last_updates_ = updates;
      send(source_.latest());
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
  for (const auto& v : views_) {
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
