#include "view/igtl_bridge.hpp"

#include <algorithm>
#include <array>
#include <map>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "view/igtl.hpp"

namespace forcelink::view {

using tcp = boost::asio::ip::tcp;

namespace {
constexpr std::uint64_t kMaxClientBody = 1 << 20;
}

bool is_igtl_header(const unsigned char* header) {
  const unsigned version = (static_cast<unsigned>(header[0]) << 8) | header[1];
  if (version < 1 || version > 3) return false;
  bool ended = false;
  for (std::size_t i = 2; i < 14; ++i) {  // type: char[12]
    if (header[i] == 0) {
      ended = true;
    } else if (ended || header[i] < 0x20 || header[i] > 0x7E) {
      return false;
    }
  }
  return header[2] != 0;
}

class IgtlClient : public std::enable_shared_from_this<IgtlClient> {
 public:
  IgtlClient(tcp::socket socket, IgtlBridge& bridge, Admission::PeerId id)
      : peer_(source_block(socket)), socket_(std::move(socket)), timer_(socket_.get_executor()), bridge_(bridge), id_(id) {}
  void start() { read_header(); }
  void send(std::string message) {
    if (writing_ || closed_) return;  // still writing the last: this one is skipped, the next is newer anyway
    writing_ = true;
    out_ = std::move(message);
    timer_.expires_after(kIgtlWriteTimeout);
    timer_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
      if (ec || !self->writing_) return;
      self->bridge_.peer_log().warn(self->peer_, "not reading", "an OpenIGTLink client did not read for " +
                                                                    std::to_string(kIgtlWriteTimeout.count()) +
                                                                    " s: closed");
      self->close();
    });
    boost::asio::async_write(socket_, boost::asio::buffer(out_),
                             [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                               self->writing_ = false;
                               self->timer_.cancel();
                               if (ec) self->close();
                             });
  }
  void close() {
    if (closed_) return;
    closed_ = true;
    boost::system::error_code ignored;
    socket_.close(ignored);
    timer_.cancel();
    bridge_.leave(id_, peer_);
  }

 private:
  void read_header() {
    boost::asio::async_read(socket_, boost::asio::buffer(header_),
                            [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                              if (ec) return self->close();
                              std::uint64_t size = 0;
                              for (int i = 42; i < 50; ++i) size = (size << 8) | self->header_[i];
                              if (size > kMaxClientBody) {
                                self->bridge_.peer_log().warn(self->peer_, "too big",
                                                              "an OpenIGTLink client announced a " +
                                                                  std::to_string(size) + "-byte message: closed");
                                return self->close();
                              }
                              if (is_igtl_header(self->header_.data())) self->bridge_.established(self->id_);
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

  std::string peer_;
  tcp::socket socket_;
  boost::asio::steady_timer timer_;  // the write's deadline
  IgtlBridge& bridge_;
  Admission::PeerId id_;
  std::array<unsigned char, igtl::kHeaderBytes> header_{};
  std::vector<unsigned char> body_;
  std::string out_;
  bool writing_ = false, closed_ = false;
};

IgtlBridge::IgtlBridge(boost::asio::io_context& io, const tcp::endpoint& listen, PeerLog& log,
                       std::size_t max_clients)
    : acceptor_(io, listen),
      log_(log),
      admission_(AdmissionLimits{max_clients, max_clients, std::max<std::size_t>(1, max_clients / 2)}) {}

IgtlBridge::~IgtlBridge() = default;

void IgtlBridge::start() {
  accept();
}

void IgtlBridge::stop() {
  stopped_ = true;
  boost::system::error_code ignored;
  acceptor_.close(ignored);
  for (const auto& [id, c] : std::map(clients_)) c->close();
}

void IgtlBridge::leave(Admission::PeerId id, const std::string& peer) {
  admission_.left(id);
  if (clients_.erase(id)) log_.info(peer, "igtl left", "an OpenIGTLink client left (" + std::to_string(clients_.size()) + " now)");
}

void IgtlBridge::accept() {
  acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
    if (ec || stopped_) return;
    const std::string source = source_block(socket);
    const Admission::Decision d = admission_.arrive(source);
    for (const Admission::PeerId evicted : d.evicted) {
      log_.warn(source, "evicted", "the bridge is full: its oldest client that never sent a message closed");
      if (const auto it = clients_.find(evicted); it != clients_.end()) {
        const std::shared_ptr<IgtlClient> client = it->second;  // close() erases it from the map
        client->close();
      }
    }
    if (!d.admitted) {
      log_.warn(source, "server full", "more than " + std::to_string(admission_.limits().max_peers) +
                                           " clients, each established: refused");
      boost::system::error_code ignored;
      socket.close(ignored);
    } else {
      boost::system::error_code ignored;
      socket.set_option(tcp::no_delay(true), ignored);
      socket.set_option(boost::asio::socket_base::send_buffer_size(kIgtlSendBufferBytes), ignored);
      auto c = std::make_shared<IgtlClient>(std::move(socket), *this, *d.admitted);
      clients_.emplace(*d.admitted, c);
      log_.info(source, "igtl connected",
                "an OpenIGTLink client connected (" + std::to_string(clients_.size()) + " now)");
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
  for (const auto& [id, c] : std::map(clients_)) c->send(message);
}

}  // namespace forcelink::view
