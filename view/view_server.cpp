#include "view/view_server.hpp"

#include <fstream>
#include <optional>

#include <spdlog/spdlog.h>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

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

/// One view's WebSocket: the Welcome first, then the newest state at the server's rate (a state not yet
/// written is replaced by a newer one, so a slow view never queues).
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, ViewServer& server) : ws_(std::move(socket)), server_(server) {}

  void run(http::request<http::string_body> request) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(kMaxWsMessageBytes);
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
      if (ec || !self->server_.admit(self)) return;
      self->send(self->server_.welcome_json());
      self->read();
    });
  }

  void send(std::string message) {
    if (closing_) return;
    if (writing_) {
      pending_ = std::move(message);
      has_pending_ = true;
      return;
    }
    writing_ = true;
    out_ = std::move(message);
    ws_.text(true);
    ws_.async_write(boost::asio::buffer(out_),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      self->writing_ = false;
                      if (ec) return self->server_.leave(self);
                      if (self->has_pending_) {
                        self->has_pending_ = false;
                        self->send(std::move(self->pending_));
                      }
                    });
  }

  void close(const std::string& why) {
    if (closing_) return;
    closing_ = true;
    ws_.async_close({websocket::close_code::policy_error, why},
                    [self = shared_from_this()](beast::error_code) { self->server_.leave(self); });
  }

 private:
  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {  // closed, or a message over the limit (beast refuses it: message_too_big)
        if (ec == websocket::error::message_too_big)
          spdlog::warn("view: a message over {} bytes: closed", kMaxWsMessageBytes);
        return self->server_.leave(self);
      }
      const std::string text = beast::buffers_to_string(self->in_.data());
      self->in_.consume(self->in_.size());
      if (const std::string problem = self->request(text); !problem.empty()) {
        spdlog::warn("view: {}: closed", problem);
        self->send(nlohmann::json{{"type", "error"}, {"reason", problem}}.dump());
        return self->close(problem);
      }
      self->read();
    });
  }

  /// What a view may ask: {"type": "subscribe", "channels": ["state"]} (the only channel there is, and the
  /// default). Anything else is refused, naming it.
  std::string request(const std::string& text) {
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
  beast::flat_buffer in_;
  std::string out_, pending_;
  bool writing_ = false, has_pending_ = false, closing_ = false;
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
      if (req.target() != "/ws")
        return respond(req, http::status::not_found, "no such WebSocket: /ws is the view's\n");
      if (server_.views() >= server_.options().max_views)
        return respond(req, http::status::service_unavailable, "too many views open\n");
      stream_.expires_never();
      return std::make_shared<WsSession>(stream_.release_socket(), server_)->run(std::move(req));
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

ViewServer::ViewServer(boost::asio::io_context& io, ViewOptions options, const SlaveWatcher& watcher)
    : io_(io), options_(std::move(options)), watcher_(watcher), acceptor_(io, options_.listen), timer_(io) {}

ViewServer::~ViewServer() = default;

void ViewServer::start() {
  accept();
  timer_.expires_after(std::chrono::milliseconds(0));
  tick();
}

void ViewServer::stop() {
  stopped_ = true;
  beast::error_code ignored;
  acceptor_.close(ignored);
  timer_.cancel();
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
  const protocol::Welcome w = watcher_.welcome();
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
                        {"obstacles", obstacles},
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
    const std::uint64_t updates = watcher_.updates();
    if (!views_.empty() && updates != last_updates_) {
      last_updates_ = updates;
      const protocol::EnvFeedback fb = watcher_.latest();
      const std::string state = nlohmann::json{
          {"type", "state"},
          {"seq", ++sent_},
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
          {"slave_connected", watcher_.connected()},
          {"feedback_frames",
           updates}}.dump();
      for (const auto& v : views_) v->send(state);
    }
    tick();
  });
}

}  // namespace forcelink::view
