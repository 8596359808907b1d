// The ZeroMQ peer (built only when libzmq was found: see bench/CMakeLists.txt).
#include <zmq.h>

#include <atomic>
#include <thread>
#include <vector>

#include "peers.hpp"

namespace forcelink::bench {

json zeromq_ping_pong(std::size_t request, std::size_t reply, double seconds) {
  void* ctx = zmq_ctx_new();
  void* server = zmq_socket(ctx, ZMQ_PAIR);
  zmq_bind(server, "tcp://127.0.0.1:*");
  char endpoint[256];
  std::size_t len = sizeof endpoint;
  zmq_getsockopt(server, ZMQ_LAST_ENDPOINT, endpoint, &len);
  std::atomic<bool> done{false};
  std::thread echo([&] {
    std::vector<std::uint8_t> in(request), out(reply, 0x5A);
    const int timeout_ms = 100;
    zmq_setsockopt(server, ZMQ_RCVTIMEO, &timeout_ms, sizeof timeout_ms);
    while (!done.load()) {
      if (zmq_recv(server, in.data(), in.size(), 0) < 0) continue;
      zmq_send(server, out.data(), out.size(), 0);
    }
  });
  void* client = zmq_socket(ctx, ZMQ_PAIR);
  zmq_connect(client, endpoint);
  std::vector<std::uint8_t> out(request, 0xA5), in(reply);
  LatencyHistogram rtt;
  const std::uint64_t start = monotonic_ns();
  for (Deadline d(seconds); !d.passed();) {
    const std::uint64_t t0 = monotonic_ns();
    zmq_send(client, out.data(), out.size(), 0);
    zmq_recv(client, in.data(), in.size(), 0);
    rtt.add(monotonic_ns() - t0);
  }
  const double elapsed = static_cast<double>(monotonic_ns() - start) * 1e-9;
  done.store(true);
  echo.join();
  const int linger = 0;
  zmq_setsockopt(client, ZMQ_LINGER, &linger, sizeof linger);
  zmq_setsockopt(server, ZMQ_LINGER, &linger, sizeof linger);
  zmq_close(client);
  zmq_close(server);
  zmq_ctx_term(ctx);
  json j = distribution_us(rtt);
  j["round_trips_per_s"] = static_cast<double>(rtt.count()) / elapsed;
  return j;
}

}  // namespace forcelink::bench
