#pragma once
// forcelink-view's server (docs/VIEW.md): HTTP for the page and its files, WebSocket for the data, on one
// port (Boost.Beast), and the same socket speaks Foxglove's protocol to a client that asks for it
// (view/foxglove.hpp). It reads a StateSource — an observer session of the slave, or the master's own ticks
// through a latest-value slot — so no number of views slows or steers the loop. Every client is bounded:
// request size and time, WebSocket message size, what waits to be written and how fast it may ask
// (view/peer_limits.hpp), how many clients (a connection without a complete request makes room for a
// newcomer), what files (an allow-list: view/page_files.hpp).
#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>

#include <boost/asio.hpp>

#include "common/model/manipulator3.hpp"
#include "common/model/task.hpp"
#include "view/foxglove.hpp"
#include "view/igtl_bridge.hpp"
#include "view/page_files.hpp"
#include "view/peer_limits.hpp"
#include "view/state_source.hpp"

namespace forcelink::view {

struct ViewOptions {
  boost::asio::ip::tcp::endpoint listen;
  std::filesystem::path web_root;   ///< index.html, view.js, view.css
  std::filesystem::path three_dir;  ///< three.js's build folder (node_modules/three/build), served as /three/
  double rate_hz = 60.0;            ///< updates sent to each view [Hz]
  std::size_t max_views = 16;       ///< WebSocket clients at once; more are refused (HTTP 503)
  /// HTTP connections at once. When all are taken, the oldest whose request is not complete is closed for
  /// the newcomer (common/net/admission.hpp); when every one has its request, the newcomer is closed.
  std::size_t max_connections = 64;
  /// Connections from one address whose request is not complete: past it, that address's oldest is closed.
  std::size_t max_pending_per_source = 16;
  /// A request not complete by then is dropped (slowloris), and a response not written by then (a client
  /// that does not read) too.
  std::chrono::milliseconds request_timeout{5000};
  TaskConfig task;  ///< what the page draws: the path to cut, the targets to reach
  /// The 3-DOF arm's obstacles, from the slave's config when the view is given it: the scripted operator
  /// does not know them, but the researcher watching may.
  std::vector<Obstacle> obstacles;
  /// Where the OpenIGTLink bridge listens (view/igtl_bridge.hpp), if at all.
  std::optional<boost::asio::ip::tcp::endpoint> igtl_listen;
};

class WsSession;
struct HttpPeers;

class ViewServer {
 public:
  ViewServer(boost::asio::io_context& io, ViewOptions options, StateSource& source);
  ~ViewServer();
  void start();
  void stop();
  [[nodiscard]] std::uint16_t port() const { return acceptor_.local_endpoint().port(); }
  [[nodiscard]] std::size_t views() const { return views_.size(); }
  /// The OpenIGTLink bridge's port (0: none).
  [[nodiscard]] std::uint16_t igtl_port() const { return igtl_ ? igtl_->port() : 0; }

  // For the sessions (same thread: the io_context's).
  [[nodiscard]] const ViewOptions& options() const { return options_; }
  [[nodiscard]] std::string welcome_json() const;
  [[nodiscard]] bool has_master() const;  ///< served by forcelink-master: the master's state is there too
  [[nodiscard]] std::string server_name() const;
  [[nodiscard]] const std::string& session_id() const { return session_id_; }
  [[nodiscard]] const ViewScene& scene() const { return scene_; }
  bool admit(const std::shared_ptr<WsSession>& s);
  void leave(const std::shared_ptr<WsSession>& s);
  [[nodiscard]] PageFiles& files() { return files_; }
  [[nodiscard]] PeerLog& peer_log() { return log_; }
  /// A peer dropped for flooding or not reading: its address is refused at accept for a while.
  void cool_down(const std::string& peer) { cool_down_.offend(peer, monotonic_ns()); }

 private:
  void accept();
  void tick();
  void send(const ViewState& state);

  boost::asio::io_context& io_;
  ViewOptions options_;
  StateSource& source_;
  boost::asio::ip::tcp::acceptor acceptor_;
  PageFiles files_;
  PeerLog log_{"view"};
  CoolDown cool_down_;
  std::shared_ptr<HttpPeers> http_peers_;
  boost::asio::steady_timer timer_;
  std::set<std::shared_ptr<WsSession>> views_;
  std::uint64_t last_updates_ = 0, sent_ = 0;
  /// What tells one state from the next: the slave's tick, the master's time, the link's state.
  using SentKey = std::tuple<std::uint64_t, double, bool>;
  std::optional<SentKey> last_sent_;
  bool stopped_ = false;
  std::string session_id_;  // Foxglove's: tells a reconnecting client this is another server
  ViewScene scene_;
  std::unique_ptr<IgtlBridge> igtl_;
};

/// Options to serve at `listen` (HOST:PORT, given as `flag`) the page in `web`, with three.js in `three`
/// (default: web/node_modules/three/build). Throws ConfigError, naming the flag or the folder, when the
/// address is not loopback and allow_remote (the flag allow_flag) is false, or the page or three.js is not
/// there.
ViewOptions serve_options(const std::string& listen, const std::string& flag, bool allow_remote,
                          const std::string& allow_flag, const std::filesystem::path& web,
                          const std::filesystem::path& three = {});

/// The page's state message (docs/VIEW.md), with the scene's moving part and the tip.
std::string page_state_json(const ViewState& state, const ViewScene& scene, std::uint64_t seq);

/// The page's file for a request target, or empty when the target is not one of its files (the allow-list
/// of view/page_files.hpp, inside its folder): the server answers 404 without touching the disk beyond them.
std::filesystem::path resolve_target(const ViewOptions& o, std::string_view target);

}  // namespace forcelink::view
