#include "link/link_proxy.hpp"

#include <algorithm>
#include <array>
#include <deque>

#include <spdlog/spdlog.h>

namespace forcelink::link {

using tcp = boost::asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {
constexpr std::size_t kMaxQueued = 16
                                   << 20;  // per direction: beyond it the proxy stops reading (back-pressure)

std::chrono::nanoseconds ms(double v) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(v * 1e6));
}
const char* name_of(bool forward) {
  return forward ? "forward" : "backward";
}
}  // namespace

/// One client's connection and its upstream one, with a pump each way.
class LinkSession : public std::enable_shared_from_this<LinkSession> {
 public:
  LinkSession(tcp::socket client, LinkProxy& proxy, std::uint64_t id)
      : client_(std::move(client)),
        upstream_(client_.get_executor()),
        proxy_(proxy),
        id_(id),
        pumps_{Pump{client_, upstream_, true}, Pump{upstream_, client_, false}} {}

  void start() {
    upstream_.async_connect(
        proxy_.upstream(), [self = shared_from_this()](const boost::system::error_code& ec) {
          if (ec) {
            spdlog::warn("link: session {}: the upstream {}:{} is unreachable ({}): client closed", self->id_,
                         self->proxy_.upstream().address().to_string(), self->proxy_.upstream().port(),
                         ec.message());
            return self->close(false);
          }
          boost::system::error_code ignored;
          self->upstream_.set_option(tcp::no_delay(true), ignored);
          self->client_.set_option(tcp::no_delay(true), ignored);
          spdlog::info("link: session {} open", self->id_);
          for (Pump& p : self->pumps_) self->read(p);
        });
  }

  /// Closes both connections: with `reset`, as an RST (SO_LINGER 0), as a pulled cable with a timeout does.
  void close(bool reset) {
    if (closed_) return;
    closed_ = true;
    boost::system::error_code ignored;
    for (tcp::socket* s : {&client_, &upstream_}) {
      if (reset && s->is_open()) s->set_option(boost::asio::socket_base::linger(true, 0), ignored);
      s->close(ignored);
    }
    for (Pump& p : pumps_) p.timer.cancel();
    spdlog::info("link: session {} {} ({} bytes forward, {} backward)", id_, reset ? "reset" : "closed",
                 pumps_[0].moved, pumps_[1].moved);
    proxy_.leave(shared_from_this());
  }

 private:
  struct Chunk {
    Clock::time_point release;
    std::vector<std::uint8_t> bytes;
  };
  struct Pump {
    Pump(tcp::socket& f, tcp::socket& t, bool fwd) : from(f), to(t), forward(fwd), timer(f.get_executor()) {}
    tcp::socket& from;
    tcp::socket& to;
    bool forward;
    boost::asio::steady_timer timer;
    std::array<std::uint8_t, 16384> buf{};
    std::deque<Chunk> queue;
    std::size_t queued = 0;
    std::uint64_t moved = 0;
    Clock::time_point last_release{};
    bool reading = false, writing = false, eof = false;
  };

  void read(Pump& p) {
    if (closed_ || p.reading || p.eof || p.queued >= kMaxQueued) return;
    p.reading = true;
    p.from.async_read_some(
        boost::asio::buffer(p.buf),
        [self = shared_from_this(), &p](const boost::system::error_code& ec, std::size_t n) {
          p.reading = false;
          if (self->closed_) return;
          if (ec) {
            p.eof = true;  // the peer closed: its end follows the bytes still in flight
            return self->write(p);
          }
          p.last_release = self->proxy_.release_time(p.forward, n, p.last_release);
          p.queue.push_back({p.last_release, {p.buf.begin(), p.buf.begin() + n}});
          p.queued += n;
          self->write(p);
          self->read(p);
        });
  }

  void write(Pump& p) {
    if (closed_ || p.writing) return;
    if (p.queue.empty()) {
      if (p.eof) {
        boost::system::error_code ignored;
        p.to.shutdown(tcp::socket::shutdown_send, ignored);
        if (pumps_[0].eof && pumps_[1].eof && pumps_[0].queue.empty() && pumps_[1].queue.empty())
          close(false);
      }
      return;
    }
    // Held (the cable is out, a retransmission is pending) or not yet due: wait, then look again.
    const Clock::time_point due = std::max(p.queue.front().release, proxy_.held_until(p.forward));
    if (Clock::now() < due) {
      p.writing = true;
      p.timer.expires_at(due);
      p.timer.async_wait([self = shared_from_this(), &p](const boost::system::error_code& ec) {
        p.writing = false;
        if (!ec) self->write(p);
      });
      return;
    }
    p.writing = true;
    boost::asio::async_write(
        p.to, boost::asio::buffer(p.queue.front().bytes),
        [self = shared_from_this(), &p](const boost::system::error_code& ec, std::size_t n) {
          p.writing = false;
          if (self->closed_) return;
          if (ec) return self->close(false);
          p.queued -= n;
          p.moved += n;
          self->proxy_.bytes[p.forward ? 0 : 1] += n;
          p.queue.pop_front();
          self->write(p);
          self->read(p);  // in case the queue had filled
        });
  }

  tcp::socket client_, upstream_;
  LinkProxy& proxy_;
  std::uint64_t id_;
  std::array<Pump, 2> pumps_;
  bool closed_ = false;
};

LinkProxy::LinkProxy(boost::asio::io_context& io, const tcp::endpoint& listen, const tcp::endpoint& upstream,
                     LinkConfig config)
    : acceptor_(io, listen),
      upstream_(upstream),
      config_(std::move(config)),
      start_(Clock::now()),
      rng_(static_cast<std::uint64_t>(config_.seed)),
      delay_ms_{config_.forward_delay_ms, config_.backward_delay_ms},
      timeline_(io) {
  std::stable_sort(config_.events.begin(), config_.events.end(),
                   [](const LinkEvent& a, const LinkEvent& b) { return a.at_s < b.at_s; });
}

LinkProxy::~LinkProxy() = default;

void LinkProxy::start() {
  start_ = Clock::now();
  accept();
  schedule(0);
}

void LinkProxy::stop() {
  stopped_ = true;
  boost::system::error_code ignored;
  acceptor_.close(ignored);
  timeline_.cancel();
  for (const auto& s : std::set(sessions_)) s->close(false);
}

void LinkProxy::leave(const std::shared_ptr<LinkSession>& s) {
  sessions_.erase(s);
}

Clock::time_point LinkProxy::held_until(bool forward) const {
  return held_until_[forward ? 0 : 1];
}

Clock::time_point LinkProxy::release_time(bool forward, std::size_t n, Clock::time_point after) {
  const int d = forward ? 0 : 1;
  const double jitter =
      config_.jitter_ms > 0 ? std::uniform_real_distribution<double>(0, config_.jitter_ms)(rng_) : 0.0;
  Clock::time_point t = Clock::now() + ms(delay_ms_[d] + jitter);
  if (config_.bandwidth_kbps > 0) {  // the chunk occupies the wire for its bits' time
    const Clock::time_point begin = std::max(t, wire_free_[d]);
    wire_free_[d] = begin + ms(static_cast<double>(n) * 8.0 / config_.bandwidth_kbps);
    t = wire_free_[d];
  }
  return std::max(t, after);  // never before the bytes read before it: TCP does not reorder
}

void LinkProxy::accept() {
  acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
    if (ec || stopped_) return;
    auto s = std::make_shared<LinkSession>(std::move(socket), *this, ++sessions_opened_);
    sessions_.insert(s);
    s->start();
    accept();
  });
}

void LinkProxy::schedule(std::size_t next) {
  if (next >= config_.events.size()) return;
  const LinkEvent& e = config_.events[next];
  timeline_.expires_at(start_ + ms(e.at_s * 1000.0));
  timeline_.async_wait([this, next](const boost::system::error_code& ec) {
    if (ec || stopped_) return;
    const LinkEvent& e = config_.events[next];
    const bool fwd = e.direction != Direction::kBackward, back = e.direction != Direction::kForward;
    const char* which = e.direction == Direction::kBoth ? "both ways" : name_of(fwd);
    switch (e.kind) {
      case EventKind::kHold:
        for (int d = 0; d < 2; ++d)
          if (d == 0 ? fwd : back) held_until_[d] = Clock::now() + ms(e.for_s * 1000.0);
        spdlog::info("link: t = {:.3f} s: bytes held {} for {} s", e.at_s, which, e.for_s);
        break;
      case EventKind::kReset:
        spdlog::info("link: t = {:.3f} s: every connection reset ({} open)", e.at_s, sessions_.size());
        for (const auto& s : std::set(sessions_)) s->close(true);
        break;
      case EventKind::kDelay:
        for (int d = 0; d < 2; ++d)
          if (d == 0 ? fwd : back) delay_ms_[d] = e.delay_ms;
        spdlog::info("link: t = {:.3f} s: delay {} now {} ms", e.at_s, which, e.delay_ms);
        break;
    }
    schedule(next + 1);
  });
}

}  // namespace forcelink::link
