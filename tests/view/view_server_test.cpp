// forcelink-view's server in process against a real slave (an observer session) and real sockets: the page's
// files and nothing else, the Welcome then states, and bad input refused without touching other views.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "support/slave_fixture.hpp"
#include "support/source_dir.hpp"
#include "view/view_server.hpp"

namespace forcelink::view {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = boost::asio::ip::tcp;
using namespace std::chrono_literals;

/// A web folder of the test's own: the page's files and a fake three.js build.
struct WebFolder {
  std::filesystem::path root =
      std::filesystem::temp_directory_path() / ("forcelink_view_" + std::to_string(::getpid()));
  WebFolder() {
    std::filesystem::create_directories(root / "three");
    std::ofstream(root / "index.html") << "<!doctype html><title>view</title>";
    std::ofstream(root / "view.js") << "// the page";
    std::ofstream(root / "three" / "three.module.js") << "// three";
    std::ofstream(root / "package.json") << "{}";  // beside the page, as in view/web: never served
    std::filesystem::create_directories(root / "node_modules" / "three" / "build");
    std::ofstream(root / "node_modules" / "three" / "package.json") << "{}";
    std::ofstream(root / "three" / "three.cjs") << "// three, not the module the page imports";
    std::error_code ec;
    std::filesystem::create_symlink("/etc/hostname", root / "escape.txt", ec);  // a link out of the folder
  }
  ~WebFolder() { std::filesystem::remove_all(root); }
};

struct ViewFixture {
  WebFolder web;
  testing::SlaveFixture slave;
  SlaveWatcher watcher{slave.endpoint(), 60.0, "view test"};
  WatcherSource source{watcher};
  boost::asio::io_context io;
  std::unique_ptr<ViewServer> server;
  std::thread thread;

  /// `states`: where the server reads its states (default: the slave's observer session).
  explicit ViewFixture(ViewOptions o = {}, StateSource* states = nullptr) {
    o.listen = {boost::asio::ip::make_address("127.0.0.1"), 0};
    o.web_root = web.root;
    o.three_dir = web.root / "three";
    server = std::make_unique<ViewServer>(io, o, states ? *states : source);
    server->start();
    thread = std::thread([this] { io.run(); });
  }
  ~ViewFixture() {
    boost::asio::post(io, [this] {
      server->stop();
      io.stop();
    });
    thread.join();
  }
  tcp::endpoint endpoint() const { return {boost::asio::ip::make_address("127.0.0.1"), server->port()}; }

  /// One HTTP request, its status (0: the connection closed without an answer).
  int get(const std::string& target, http::verb verb = http::verb::get) {
    boost::asio::io_context ctx;
    beast::tcp_stream s(ctx);
    s.connect(endpoint());
    http::request<http::empty_body> req{verb, target, 11};
    req.set(http::field::host, "localhost");
    http::write(s, req);
    beast::flat_buffer b;
    http::response<http::string_body> res;
    beast::error_code ec;
    http::read(s, b, res, ec);
    return ec ? 0 : static_cast<int>(res.result_int());
  }
};

/// A view's WebSocket, blocking.
struct Client {
  boost::asio::io_context ctx;
  websocket::stream<tcp::socket> ws{ctx};
  explicit Client(const tcp::endpoint& at) {
    ws.next_layer().connect(at);
    ws.handshake("localhost", "/ws");
  }
  nlohmann::json next() {
    beast::flat_buffer b;
    ws.read(b);
    return nlohmann::json::parse(beast::buffers_to_string(b.data()));
  }
  /// The next state's slave tick (other messages passed over).
  std::int64_t next_state_tick() {
    for (;;)
      if (const auto m = next(); m.at("type") == "state") return m.at("tick");
  }
  /// Reads until the server closes; the close code (0: it did not within the reads allowed).
  int until_closed(int reads = 1000) {
    for (int i = 0; i < reads; ++i) {
      beast::flat_buffer b;
      beast::error_code ec;
      ws.read(b, ec);
      if (ec == websocket::error::closed) return ws.reason().code;
      if (ec) return -1;
    }
    return 0;
  }
};
}  // namespace

TEST(ViewServer, ServesThePagesFilesAndNothingElse) {
  ViewFixture f;
  EXPECT_EQ(f.get("/"), 200);
  EXPECT_EQ(f.get("/view.js"), 200);
  EXPECT_EQ(f.get("/three/three.module.js"), 200);
  EXPECT_EQ(f.get("/view.js?v=2"), 200);
  for (const char* bad :
       {"/../../etc/passwd", "/three/../../../etc/passwd", "/%2e%2e/etc/passwd", "/escape.txt", "/nope.js",
        "//etc/passwd", "/three/", "/view.js%00.html", "/package.json", "/node_modules/three/package.json",
        "/three/three.cjs", "/view.css" /* on the list, but not in this folder */, "/index.html/"})
    EXPECT_EQ(f.get(bad), 404) << bad;
  EXPECT_EQ(f.get("/", http::verb::post), 405);
}

// The stream, counted: 50 states, each of a later slave tick than the one before (latest wins, never a
// repeat). How many arrive per second is the benchmark's to measure (bench/forcelink_cases.cpp, view_load): a
// loaded host may slow it, and no test here asserts a rate.
TEST(ViewServer, AViewGetsTheWelcomeThenAStreamOfEverNewerStates) {
  ViewFixture f;
  Client c(f.endpoint());
  const auto welcome = c.next();
  EXPECT_EQ(welcome.at("type"), "welcome");
  EXPECT_EQ(welcome.at("environment"), "scalpel_skin");
  EXPECT_EQ(welcome.at("parameters").at("mass_kg"), 0.05);
  EXPECT_EQ(welcome.at("task").at("path_m").size(), 4u);
  std::int64_t last_tick = -1;
  for (int states = 0; states < 50; ++states) {
    const std::int64_t tick = c.next_state_tick();
    ASSERT_GT(tick, last_tick) << "state " << states << " is not newer than the one before";
    last_tick = tick;
  }
}

/// A source whose count moves at every look while its state moves at every third: as when a frame lands
/// between the server's reading of the count and of the state, again and again.
class RacingSource final : public StateSource {
 public:
  explicit RacingSource(StateSource& real) : real_(real) {}
  [[nodiscard]] protocol::Welcome welcome() const override { return real_.welcome(); }
  [[nodiscard]] std::uint64_t updates() const override { return ++counted_; }
  [[nodiscard]] ViewState latest() override {
    ViewState s = real_.latest();
    s.slave.slave_tick = ++looks_ / 3;
    return s;
  }
  [[nodiscard]] const char* side() const override { return "observer"; }

 private:
  StateSource& real_;
  mutable std::uint64_t counted_ = 0;
  std::uint64_t looks_ = 0;
};

TEST(ViewServer, AStateIsSentOnceEvenWhenTheCountMovesWithoutIt) {
  ViewFixture base;
  RacingSource racing(base.source);
  ViewFixture f({}, &racing);
  Client view(f.endpoint());
  EXPECT_EQ(view.next().at("type"), "welcome");
  std::int64_t last = -1;
  for (int states = 0; states < 20; ++states) {
    const std::int64_t tick = view.next_state_tick();
    ASSERT_GT(tick, last) << "state " << states << " was sent before";
    last = tick;
  }
}

TEST(ViewServer, ABadRequestClosesOnlyItsOwnView) {
  ViewFixture f;
  Client good(f.endpoint()), unknown(f.endpoint()), oversize(f.endpoint()), garbage(f.endpoint());
  EXPECT_EQ(good.next().at("type"), "welcome");
  unknown.ws.write(boost::asio::buffer(std::string(R"({"type":"subscribe","channels":["secrets"]})")));
  EXPECT_EQ(unknown.until_closed(), websocket::close_code::policy_error);
  garbage.ws.write(boost::asio::buffer(std::string("not json")));
  EXPECT_EQ(garbage.until_closed(), websocket::close_code::policy_error);
  // Over the 4 KiB a view may send: closed (too big). The server may close while the 64 KiB are still being
  // written, and then the write itself fails (broken pipe, reset): that is the close, seen sooner.
  boost::system::error_code written;
  oversize.ws.write(boost::asio::buffer(std::string(64 * 1024, 'x')), written);
  if (!written)
    EXPECT_NE(oversize.until_closed(), 0);
  else
    EXPECT_TRUE(written == boost::asio::error::broken_pipe || written == boost::asio::error::connection_reset)
        << written.message();
  good.ws.write(boost::asio::buffer(std::string(R"({"type":"subscribe","channels":["state"]})")));
  int states = 0;
  for (int i = 0; i < 20; ++i) states += good.next().at("type") == "state";
  EXPECT_EQ(states, 20);
}

TEST(ViewServer, ViewsBeyondTheLimitAreRefusedAndTheOthersGoOn) {
  ViewOptions o;
  o.max_views = 2;
  ViewFixture f(o);
  Client a(f.endpoint()), b(f.endpoint());
  a.next(), b.next();
  std::this_thread::sleep_for(100ms);                         // both admitted
  EXPECT_THROW(Client c(f.endpoint()), beast::system_error);  // HTTP 503 instead of the upgrade
  EXPECT_EQ(a.next().at("type"), "state");
}

TEST(ViewServer, AFloodOfSilentConnectionsNeitherStarvesTheViewsNorOutlivesTheRequestTimeout) {
  ViewOptions o;
  o.max_connections = 8;
  o.request_timeout = 300ms;
  ViewFixture f(o);
  Client view(f.endpoint());
  view.next();
  boost::asio::io_context ctx;
  std::vector<std::unique_ptr<tcp::socket>> flood;
  for (int i = 0; i < 30; ++i) {
    flood.push_back(std::make_unique<tcp::socket>(ctx));
    flood.back()->connect(f.endpoint());
    boost::asio::write(*flood.back(), boost::asio::buffer(std::string("GET / HT")));  // and never the rest
  }
  for (int i = 0; i < 20; ++i) EXPECT_EQ(view.next().at("type"), "state");
  // Past the request timeout every silent connection has been dropped: each reads end of file.
  std::this_thread::sleep_for(600ms);
  int closed = 0;
  for (auto& s : flood) {
    char byte;
    boost::system::error_code ec;
    s->read_some(boost::asio::buffer(&byte, 1), ec);
    closed += ec == boost::asio::error::eof || ec == boost::asio::error::connection_reset;
  }
  EXPECT_EQ(closed, 30);
  EXPECT_EQ(f.get("/"), 200);  // and the server serves again
}

TEST(ViewServer, ResolvesOnlyPlainNamesInsideItsFolders) {
  WebFolder web;
  ViewOptions o;
  o.web_root = web.root;
  o.three_dir = web.root / "three";
  EXPECT_EQ(resolve_target(o, "/"), std::filesystem::canonical(web.root / "index.html"));
  EXPECT_TRUE(resolve_target(o, "/escape.txt").empty()) << "a symbolic link out of the folder";
  EXPECT_TRUE(resolve_target(o, "relative").empty());
  EXPECT_TRUE(resolve_target(o, "/a b.js").empty());
}

}  // namespace forcelink::view

// Foxglove's framing and request rules (view/foxglove.hpp), byte for byte and case by case.
TEST(Foxglove, MessageDataIsOpcodeSubscriptionAndTimestampLittleEndianThenThePayload) {
  const std::string m = forcelink::view::foxglove::message_data(0x01020304, 0x1122334455667788ULL, "{}");
  const std::string expected("\x01\x04\x03\x02\x01\x88\x77\x66\x55\x44\x33\x22\x11{}", 15);
  EXPECT_EQ(m, expected);
}

TEST(Foxglove, SubscriptionsNeedAnAdvertisedChannelAndAFreshIdAndTheMastersOnlyFromTheMaster) {
  forcelink::view::foxglove::Client observer(/*with_master=*/false);
  auto r =
      observer.handle(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1},{"id":8,"channelId":3},)"
                      R"({"id":7,"channelId":2},{"id":-1,"channelId":2},{"id":9,"channelId":99}]})");
  EXPECT_FALSE(r.close);
  ASSERT_EQ(r.statuses.size(), 4u);  // the master's channel, a reused id, a negative id, an unknown channel
  EXPECT_NE(r.statuses[0].find("no channel 3"), std::string::npos) << r.statuses[0];
  EXPECT_NE(r.statuses[1].find("already in use"), std::string::npos) << r.statuses[1];
  EXPECT_EQ(observer.subscriptions().size(), 1u);
  EXPECT_EQ(observer.subscriptions().at(7), forcelink::view::foxglove::Channel::kSlave);
  r = observer.handle(R"({"op":"unsubscribe","subscriptionIds":[7, 12]})");
  EXPECT_TRUE(observer.subscriptions().empty());
  ASSERT_EQ(r.statuses.size(), 1u);  // 12 was never made
  EXPECT_TRUE(observer.handle("[1,2]").close);
  EXPECT_TRUE(observer.handle("{\"op\": 5}").close);
  EXPECT_FALSE(observer.handle(R"({"op":"getParameters","parameterNames":[]})").close);
  forcelink::view::foxglove::Client master(/*with_master=*/true);
  master.handle(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":3}]})");
  EXPECT_EQ(master.subscriptions().size(), 1u);
}

TEST(Foxglove, TheAdvertisedChannelsCarryJsonSchemasAndTheMastersOnlyWhenThereIsOne) {
  const auto observer = nlohmann::json::parse(forcelink::view::foxglove::advertise(false));
  const auto master = nlohmann::json::parse(forcelink::view::foxglove::advertise(true));
  EXPECT_EQ(observer["channels"].size(), 4u);
  EXPECT_EQ(master["channels"].size(), 5u);
  for (const auto& c : master["channels"]) {
    EXPECT_EQ(c["encoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
    EXPECT_EQ(nlohmann::json::parse(c["schema"].get<std::string>())["type"], "object") << c["topic"];
  }
}

namespace forcelink::view {
namespace {

/// A Foxglove client's socket, blocking, with the subprotocols it offers; the one the server answered.
struct FoxgloveSocket {
  boost::asio::io_context ctx;
  websocket::stream<tcp::socket> ws{ctx};
  std::string answered;
  /// From `from` (another loopback address stands for another machine), offering `offered`.
  FoxgloveSocket(const tcp::endpoint& at, const std::string& offered, const char* from = "127.0.0.1") {
    ws.next_layer().open(tcp::v4());
    ws.next_layer().bind({boost::asio::ip::make_address(from), 0});
    ws.next_layer().connect(at);
    websocket::response_type res;
    ws.set_option(websocket::stream_base::decorator(
        [offered](websocket::request_type& req) { req.set(http::field::sec_websocket_protocol, offered); }));
    ws.handshake(res, "localhost", "/");
    answered = std::string(res[http::field::sec_websocket_protocol]);
  }
};

TEST(ViewServer, FoxglovesSubprotocolIsAnsweredOnlyWhenOfferedExactly) {
  ViewFixture f;
  EXPECT_EQ(FoxgloveSocket(f.endpoint(), "foxglove.websocket.v1").answered, "foxglove.websocket.v1");
  EXPECT_EQ(FoxgloveSocket(f.endpoint(), "x.v2, foxglove.websocket.v1").answered, "foxglove.websocket.v1");
  for (const char* offered :
       {"foxglove.websocket.v1x", "xfoxglove.websocket.v1", "foxglove.websocket.v10", "foxglove.websocket"})
    EXPECT_THROW(FoxgloveSocket(f.endpoint(), offered), beast::system_error) << offered;  // HTTP 400
}

// {"op":"x"} in a loop, never reading (issue 35: the master's memory grew by 400 MB in 21 s): the client
// is dropped once past its request rate, its address refused for a while, and the other views go on.
// Counted: the flood's own writes fail.
TEST(ViewServer, AFoxgloveClientThatFloodsAndNeverReadsIsDroppedAndTheOthersGoOn) {
  ViewFixture f;
  Client view(f.endpoint());
  view.next();
  FoxgloveSocket flood(f.endpoint(), "foxglove.websocket.v1", "127.0.0.2");
  flood.ws.write(boost::asio::buffer(std::string(
      R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1},{"id":2,"channelId":4},{"id":3,"channelId":5}]})")));
  int sent = 0;
  boost::system::error_code ec;
  for (; sent < 100000 && !ec; ++sent) flood.ws.write(boost::asio::buffer(std::string(R"({"op":"x"})")), ec);
  EXPECT_TRUE(ec) << "never dropped";
  EXPECT_LT(sent, 100000);
  std::printf("the flood was dropped after %d messages: %s\n", sent, ec.message().c_str());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(view.next().at("type"), "state");
  // The flooder's address reconnecting is closed at accept (no handshake, no greeting built for it)...
  EXPECT_THROW(FoxgloveSocket(f.endpoint(), "foxglove.websocket.v1", "127.0.0.2"), beast::system_error);
  FoxgloveSocket next(f.endpoint(), "foxglove.websocket.v1");  // ...and its slot is free for another
  beast::flat_buffer b;
  next.ws.read(b);
  EXPECT_NE(beast::buffers_to_string(b.data()).find("serverInfo"), std::string::npos);
}

TEST(CoolDown, AnAddressDroppedIsRefusedForASecondThenForTwiceAsLongAtEachRepeat) {
  constexpr std::uint64_t s = 1'000'000'000;
  CoolDown c;
  EXPECT_EQ(c.left_ns("10.0.0.1", 5 * s), 0u);
  c.offend("10.0.0.1", 5 * s);
  EXPECT_EQ(c.left_ns("10.0.0.1", 5 * s), s);
  EXPECT_EQ(c.left_ns("10.0.0.1", 6 * s - 1), 1u);
  EXPECT_EQ(c.left_ns("10.0.0.1", 6 * s), 0u);  // served again
  EXPECT_EQ(c.left_ns("10.0.0.2", 5 * s), 0u);  // another address never was refused
  c.offend("10.0.0.1", 6 * s);
  EXPECT_EQ(c.left_ns("10.0.0.1", 6 * s), 2 * s);
  c.offend("10.0.0.1", 8 * s);
  EXPECT_EQ(c.left_ns("10.0.0.1", 8 * s), 4 * s);
  for (int i = 0; i < 10; ++i) c.offend("10.0.0.1", 12 * s);
  EXPECT_EQ(c.left_ns("10.0.0.1", 12 * s), CoolDown::kLongestNs);  // never more than a minute
}

TEST(CoolDown, AnAddressQuietForAMinuteStartsAfreshAndTheTableStaysBounded) {
  constexpr std::uint64_t s = 1'000'000'000;
  CoolDown c;
  for (int i = 0; i < 5; ++i) c.offend("10.0.0.1", 1 * s);
  const std::uint64_t quiet = 1 * s + CoolDown::kLongestNs + CoolDown::kLongestNs + 1;
  c.offend("10.0.0.1", quiet);
  EXPECT_EQ(c.left_ns("10.0.0.1", quiet), s);
  for (std::size_t i = 0; i < 3 * CoolDown::kMaxSources; ++i) c.offend(std::to_string(i) + ".x", quiet);
  EXPECT_LE(c.remembered(), CoolDown::kMaxSources);
}

// More trickling connections than there are slots (issue 35: 64 let through 5 of 26 page loads): each
// newcomer closes the oldest that has not completed its request, so every page request is answered.
TEST(ViewServer, APageLoadsWhileMoreTricklingConnectionsThanSlotsAreHeld) {
  ViewOptions o;
  o.max_connections = 16;
  o.max_pending_per_source = 8;
  ViewFixture f(o);
  boost::asio::io_context ctx;
  std::vector<std::unique_ptr<tcp::socket>> flood;
  for (int round = 0; round < 10; ++round) {
    for (int i = 0; i < 40; ++i) {
      flood.push_back(std::make_unique<tcp::socket>(ctx));
      flood.back()->connect(f.endpoint());
      boost::asio::write(*flood.back(), boost::asio::buffer(std::string("GET / HT")));
    }
    EXPECT_EQ(f.get("/"), 200) << "round " << round;
    EXPECT_EQ(f.get("/view.js"), 200) << "round " << round;
    EXPECT_EQ(f.get("/three/three.module.js"), 200) << "round " << round;
  }
}

TEST(OpenIgtLink, AHeaderIsOneOfVersion1To3WithAPrintableType) {
  std::array<unsigned char, 58> h{};
  h[1] = 1;
  std::memcpy(&h[2], "STATUS", 6);
  EXPECT_TRUE(is_igtl_header(h.data()));
  h[1] = 3;
  EXPECT_TRUE(is_igtl_header(h.data()));
  h[1] = 4;
  EXPECT_FALSE(is_igtl_header(h.data()));
  h[1] = 2, h[4] = '\n';
  EXPECT_FALSE(is_igtl_header(h.data()));
  h[4] = 'A', h[2] = 0;
  EXPECT_FALSE(is_igtl_header(h.data()));  // a type that starts empty
  std::array<unsigned char, 58> http{};
  std::memcpy(http.data(), "GET / HTTP/1.1\r\n", 16);
  EXPECT_FALSE(is_igtl_header(http.data()));
}

}  // namespace
}  // namespace forcelink::view
