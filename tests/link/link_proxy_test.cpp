// forcelink-link's proxy with real sockets, a real slave and the master's lockstep link through it: the
// delay each way (and jitter that never reorders: every frame arrives whole, its CRC right), the bandwidth
// cap, a hold that keeps the bytes and releases them, a reset that closes every connection while the proxy
// serves the next, and an unreachable upstream that closes only that client.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include "common/error.hpp"
#include "link/link_proxy.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "support/slave_fixture.hpp"

namespace forcelink::link {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Proxy {
  boost::asio::io_context io;
  LinkProxy proxy;
  std::thread thread;
  Proxy(const boost::asio::ip::tcp::endpoint& upstream, LinkConfig c)
      : proxy(io, {boost::asio::ip::make_address("127.0.0.1"), 0}, upstream, std::move(c)) {
    proxy.start();
    thread = std::thread([this] { io.run(); });
  }
  ~Proxy() {
    boost::asio::post(io, [this] {
      proxy.stop();
      io.stop();
    });
    thread.join();
  }
  [[nodiscard]] boost::asio::ip::tcp::endpoint endpoint() const {
    return {boost::asio::ip::make_address("127.0.0.1"), proxy.port()};
  }
};

double seconds_of(const std::function<void()>& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

TEST(LinkProxy, EachRoundTripTakesTheDelayBothWaysAndJitterNeverBreaksAFrame) {
  forcelink::testing::SlaveFixture slave;
  LinkConfig c;
  c.forward_delay_ms = 15;
  c.backward_delay_ms = 25;
  c.jitter_ms = 10;
  Proxy p(slave.endpoint(), c);
  master::TcpLockstepLink link(p.endpoint(), 1000.0, "through the proxy");
  std::vector<double> rt;
  for (int i = 0; i < 20; ++i)
    rt.push_back(seconds_of([&] { link.exchange(protocol::ForceDemand{{0.1, 0, 0}, {}, {}}, 0); }));
  std::sort(rt.begin(), rt.end());
  EXPECT_GE(rt.front(), 0.040);  // 15 + 25 ms at least
  // At most both jitters more, and a margin. A loaded host can stall a round trip or two far longer (one
  // took 131 ms in a full run), so the bound is on the 18th of 20: jitter that broke its bound would push
  // many round trips past it, a host stall only a few.
  EXPECT_LT(rt[17], 0.040 + 0.020 + 0.020) << "the 18th shortest of 20";
  link.close("done");
}

TEST(LinkProxy, TheBandwidthCapSpacesTheBytesByTheirSize) {
  forcelink::testing::SlaveFixture slave;
  LinkConfig c;
  c.bandwidth_kbps = 64;  // a demand (108 bytes) takes 13.5 ms, a feedback (145) 18 ms
  Proxy p(slave.endpoint(), c);
  master::TcpLockstepLink link(p.endpoint(), 1000.0, "capped");
  double shortest = 1e9;
  for (int i = 0; i < 10; ++i)
    shortest = std::min(shortest, seconds_of([&] { link.exchange(protocol::ForceDemand{}, 0); }));
  EXPECT_GE(shortest, 0.030);
  link.close("done");
}

TEST(LinkProxy, AHoldKeepsTheBytesAndReleasesThemWhenItEnds) {
  forcelink::testing::SlaveFixture slave;
  LinkConfig c;
  c.events = {LinkEvent{0.0, EventKind::kHold, 0.5, 0, Direction::kBackward}};
  Proxy p(slave.endpoint(), c);
  // The Hello gets through; the Welcome waits for the hold's end, then arrives whole.
  const double t = seconds_of([&] { master::TcpLockstepLink link(p.endpoint(), 1000.0, "held"); });
  EXPECT_GE(t, 0.45);
  EXPECT_LT(t, 2.0);
}

TEST(LinkProxy, AResetClosesEveryConnectionAndTheProxyServesTheNext) {
  forcelink::testing::SlaveFixture slave;
  LinkConfig c;
  c.events = {LinkEvent{0.3, EventKind::kReset}};
  Proxy p(slave.endpoint(), c);
  master::TcpLockstepLink before(p.endpoint(), 1000.0, "before the reset");
  std::this_thread::sleep_for(500ms);
  EXPECT_THROW(before.exchange(protocol::ForceDemand{}, 0), NetworkError);
  master::TcpLockstepLink after(p.endpoint(), 1000.0, "after the reset");
  EXPECT_NO_THROW(after.exchange(protocol::ForceDemand{}, 0));
  after.close("done");
}

TEST(LinkProxy, AnUnreachableUpstreamClosesThatClientAndTheProxyGoesOn) {
  boost::asio::ip::tcp::endpoint nowhere;
  {
    boost::asio::io_context io;
    boost::asio::ip::tcp::acceptor a(io, {boost::asio::ip::make_address("127.0.0.1"), 0});
    nowhere = a.local_endpoint();  // a port nobody listens on once `a` is gone
  }
  Proxy p(nowhere, {});
  for (int i = 0; i < 3; ++i)  // each is closed, none hangs, the proxy keeps accepting
    EXPECT_THROW(master::TcpLockstepLink(p.endpoint(), 1000.0, "nowhere", 2000ms), NetworkError) << i;
}

}  // namespace
}  // namespace forcelink::link
