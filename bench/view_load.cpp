// What forcelink-view costs the slave's loop: the loop's lateness with five views open (each its own
// observer session and view server, as five forcelink-view processes would be, each with a browser's
// WebSocket reading its 60 Hz states) against none, in the same run.
#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include "common/net/frame_socket.hpp"
#include "common/net/handshake.hpp"
#include "common/rt/clock.hpp"
#include "forcelink_cases.hpp"
#include "slave/server.hpp"
#include "view/view_server.hpp"

namespace forcelink::bench {

json view_load(int views, double seconds) {
  using tcp = boost::asio::ip::tcp;
  namespace websocket = boost::beast::websocket;
  const tcp::endpoint loopback0(boost::asio::ip::make_address("127.0.0.1"), 0);
  boost::asio::io_context slave_io;
  slave::Server server(slave_io, slave::SlaveConfig{}, loopback0);
  server.start();
  std::thread slave_thread([&] { slave_io.run(); });
  const tcp::endpoint slave_at(boost::asio::ip::make_address("127.0.0.1"), server.port());

  // The views: watcher → server → one WebSocket client each.
  boost::asio::io_context view_io;
  auto guard = boost::asio::make_work_guard(view_io);
  std::vector<std::unique_ptr<SlaveWatcher>> watchers;
  std::vector<std::unique_ptr<view::ViewServer>> servers;
  for (int i = 0; i < views; ++i) {
    watchers.push_back(std::make_unique<SlaveWatcher>(slave_at, 120.0, "bench-view"));
    view::ViewOptions o;
    o.listen = loopback0;
    o.web_root = std::filesystem::temp_directory_path();
    servers.push_back(std::make_unique<view::ViewServer>(view_io, o, *watchers.back()));
    servers.back()->start();
  }
  std::thread view_thread([&] { view_io.run(); });
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> messages{0};
  std::vector<std::thread> browsers;
  for (const auto& s : servers)
    browsers.emplace_back([&, port = s->port()] {
      try {
        boost::asio::io_context ctx;
        websocket::stream<tcp::socket> ws(ctx);
        ws.next_layer().connect({boost::asio::ip::make_address("127.0.0.1"), port});
        ws.handshake("localhost", "/ws");
        while (!done.load()) {
          boost::beast::flat_buffer b;
          ws.read(b);
          ++messages;
        }
        ws.close(websocket::close_code::normal);
      } catch (const std::exception&) {
      }
    });

  // A real-time controller at 1 kHz on absolute deadlines, as a master's loop.
  FrameSocket controller(slave_at, std::chrono::milliseconds(2000));
  controller.send(make_hello(protocol::Role::kController, protocol::Mode::kRealtime, 0, "bench-controller"));
  std::thread drain([&] {
    try {
      while (!done.load()) controller.receive(std::chrono::milliseconds(50));
    } catch (const std::exception&) {
    }
  });
  std::uint64_t next = monotonic_ns();
  for (Deadline d(seconds); !d.passed();) {
    controller.send(protocol::ForceDemand{{0.1, 0, 0}, {}, {}});
    next += 1'000'000;
    sleep_until_ns(next);
  }
  done.store(true);
  drain.join();
  for (auto& b : browsers) b.join();  // each read ends with the next state, at most 1/60 s away
  boost::asio::post(view_io, [&] {
    for (auto& s : servers) s->stop();
    guard.reset();
  });
  view_thread.join();
  servers.clear();
  watchers.clear();
  boost::asio::post(slave_io, [&] {
    server.stop("benchmark over");
    slave_io.stop();
  });
  slave_thread.join();
  json j = {{"views", views}, {"slave_loop", distribution_us(server.engine().loop().lateness())}};
  j["view_messages_per_s"] = static_cast<double>(messages.load()) / seconds / std::max(views, 1);
  return j;
}

}  // namespace forcelink::bench
