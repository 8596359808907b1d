#include "view/igtl_bridge.hpp"

#include <array>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "view/igtl.hpp"

namespace forcelink::view {

using tcp = boost::asio::ip::tcp;

namespace {
constexpr std::uint64_t kMaxClientBody = 1 << 20;
}

class IgtlClient : public std::enable_shared_from_this<IgtlClient> {
 public:
  IgtlClient(tcp::socket socket, IgtlBridge& bridge) : socket_(std::move(socket)), bridge_(bridge) {}
  void start() { read_header(); }
  void send(std::string message) {
    if (writing_) return;  // still writing the last: this one is skipped, the next is newer anyway
    writing_ = true;
    out_ = std::move(message);
    boost::asio::async_write(socket_, boost::asio::buffer(out_),
                             [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                               self->writing_ = false;
                               if (ec) self->close();
                             });
  }
  void close() {
    boost::system::error_code ignored;
    socket_.close(ignored);
    bridge_.leave(shared_from_this());
  }

 private:
  void read_header() {
    boost::asio::async_read(socket_, boost::asio::buffer(header_),
                            [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                              if (ec) return self->close();
                              std::uint64_t size = 0;
                              for (int i = 42; i < 50; ++i) size = (size << 8) | self->header_[i];
                              if (size > kMaxClientBody) {
                                spdlog::warn("igtl: a client announced a {}-byte message: closed", size);
                                return self->close();
                              }
                              self->body_.resize(size);
                              self->read_body();
                            });
  }
  void read_body() {
    boost::asio::async_read(socket_, boost::asio::buffer(body_),
                            [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                              if (ec) return self->close();
                              self->read_header();  // read and dropped: the bridge takes no commands
                            });
  }

  tcp::socket socket_;
  IgtlBridge& bridge_;
  std::array<unsigned char, igtl::kHeaderBytes> header_{};
  std::vector<unsigned char> body_;
  std::string out_;
  bool writing_ = false;
};

IgtlBridge::IgtlBridge(boost::asio::io_context& io, const tcp::endpoint& listen, std::size_t max_clients)
    : acceptor_(io, listen), max_clients_(max_clients) {}

IgtlBridge::~IgtlBridge() = default;

void IgtlBridge::start() {
  accept();
}

void IgtlBridge::stop() {
  stopped_ = true;
  boost::system::error_code ignored;
  acceptor_.close(ignored);
  for (const auto& c : std::set(clients_)) c->close();
}

void IgtlBridge::leave(const std::shared_ptr<IgtlClient>& c) {
  if (clients_.erase(c)) spdlog::info("igtl: a client left ({} now)", clients_.size());
}

void IgtlBridge::accept() {
  acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
    if (ec || stopped_) return;
    if (clients_.size() >= max_clients_) {
      spdlog::warn("igtl: more than {} clients: refused", max_clients_);
      boost::system::error_code ignored;
      socket.close(ignored);
    } else {
      socket.set_option(tcp::no_delay(true));
      auto c = std::make_shared<IgtlClient>(std::move(socket), *this);
      clients_.insert(c);
      spdlog::info("igtl: a client connected ({} now)", clients_.size());
      c->start();
    }
    accept();
  });
}

void IgtlBridge::send(const ViewState& s, const ViewScene& scene, std::uint64_t unix_ns) {
  if (clients_.empty()) return;
  const Vec3 tip = foxglove::world_tip(s, scene) * 1000.0;
  const std::array<std::array<double, 3>, 3> identity{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  nlohmann::json forces = {{"env_force_n", s.slave.env_force_n},
                           {"contact", s.slave.in_contact},
                           {"depth_mm", s.slave.depth_m * 1000.0},
                           {"env_force_units", scene.units().force}};
  if (s.has_master)
    forces["demand_n"] = s.master.demand_n, forces["operator_force_n"] = s.master.operator_force_n;
  const std::string message =
      igtl::transform("forcelink_tip", unix_ns, identity, {tip.x(), tip.y(), tip.z()}) +
      igtl::string("forcelink_forces", unix_ns, forces.dump());
  for (const auto& c : std::set(clients_)) c->send(message);
}

}  // namespace forcelink::view
