// The OpenIGTLink bridge checked with libopenigtlink's own parser and client: the encoder's messages unpack
// with their CRC-64 checked and carry exactly what was encoded; a live slave's tip reaches a client at the
// view's rate, in millimetres, with the forces beside it; a client announcing a huge message is dropped while
// the others go on.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/slave_fixture.hpp"
#include "view/igtl.hpp"
#include "view/view_server.hpp"

#ifdef FORCELINK_HAVE_OPENIGTLINK
#include <igtlClientSocket.h>
#include <igtlMessageHeader.h>
#include <igtlStringMessage.h>
#include <igtlTransformMessage.h>
#endif

using namespace forcelink;
using namespace std::chrono_literals;

#ifndef FORCELINK_HAVE_OPENIGTLINK
TEST(OpenIgtl, NeedsLibopenigtlink) {
  GTEST_SKIP() << "libopenigtlink-dev is not installed (./scripts/setup installs it): the bridge is untested";
}
#else
namespace {
/// Unpacks one message from `bytes` as an OpenIGTLink receiver does; false when its CRC does not match.
template <class Message>
bool unpack(const std::string& bytes, typename Message::Pointer& m, igtl::MessageHeader::Pointer& header) {
  header = igtl::MessageHeader::New();
  header->InitPack();
  std::memcpy(header->GetPackPointer(), bytes.data(), header->GetPackSize());
  header->Unpack();
  m = Message::New();
  m->SetMessageHeader(header);
  m->AllocatePack();
  std::memcpy(m->GetPackBodyPointer(), bytes.data() + header->GetPackSize(), m->GetPackBodySize());
  return (m->Unpack(1) & igtl::MessageHeader::UNPACK_BODY) != 0;
}

/// Reads one message from a client socket: its header and body bytes ("" on a closed socket).
std::string receive(igtl::ClientSocket* socket) {
  auto header = igtl::MessageHeader::New();
  header->InitPack();
  if (socket->Receive(header->GetPackPointer(), header->GetPackSize()) != header->GetPackSize()) return "";
  // Copied before Unpack(), which turns the header's bytes to the host's order in place.
  std::string bytes(static_cast<const char*>(header->GetPackPointer()), header->GetPackSize());
  header->Unpack();
  std::string body(header->GetBodySizeToRead(), '\0');
  if (!body.empty() && socket->Receive(body.data(), body.size()) != static_cast<int>(body.size())) return "";
  return bytes + body;
}
}  // namespace

TEST(OpenIgtl, ATransformAndAStringUnpackInLibopenigtlinkWithTheirCrcAndCarryWhatWasEncoded) {
  const double a = 0.5, b = 0.2;  // a rotation about z, then about x: every entry differs
  const std::array<std::array<double, 3>, 3> R{
      {{std::cos(a), -std::sin(a) * std::cos(b), std::sin(a) * std::sin(b)},
       {std::sin(a), std::cos(a) * std::cos(b), -std::cos(a) * std::sin(b)},
       {0, std::sin(b), std::cos(b)}}};
  const std::uint64_t ns = 1'765'000'000'250'000'000ULL;  // .25 s past a whole second
  const std::string t = view::igtl::transform("forcelink_tip", ns, R, {12.5, -3.25, 100.0});
  ASSERT_EQ(t.size(), view::igtl::kHeaderBytes + 48);
  igtl::TransformMessage::Pointer tm;
  igtl::MessageHeader::Pointer header;
  ASSERT_TRUE(unpack<igtl::TransformMessage>(t, tm, header));
  EXPECT_STREQ(header->GetDeviceType(), "TRANSFORM");
  EXPECT_STREQ(header->GetDeviceName(), "forcelink_tip");
  unsigned int sec = 0, frac = 0;
  header->GetTimeStamp(&sec, &frac);
  EXPECT_EQ(sec, 1'765'000'000u);
  EXPECT_EQ(frac, 1u << 30);  // 0.25 · 2^32
  igtl::Matrix4x4 m;
  tm->GetMatrix(m);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m[r][c], R[r][c], 1e-7) << r << "," << c;
  EXPECT_FLOAT_EQ(m[0][3], 12.5f);
  EXPECT_FLOAT_EQ(m[1][3], -3.25f);
  EXPECT_FLOAT_EQ(m[2][3], 100.0f);

  const std::string s = view::igtl::string("forcelink_forces", ns, R"({"env_force_n":[1,2,3]})");
  igtl::StringMessage::Pointer sm;
  ASSERT_TRUE(unpack<igtl::StringMessage>(s, sm, header));
  EXPECT_STREQ(header->GetDeviceType(), "STRING");
  EXPECT_STREQ(header->GetDeviceName(), "forcelink_forces");
  EXPECT_STREQ(sm->GetDeviceName(), "forcelink_forces");
  EXPECT_EQ(sm->GetEncoding(), 3);
  EXPECT_STREQ(sm->GetString(), R"({"env_force_n":[1,2,3]})");

  std::string corrupt = t;  // one bit of the body flipped: the receiver's CRC check refuses it
  corrupt[view::igtl::kHeaderBytes + 5] ^= 0x10;
  EXPECT_FALSE(unpack<igtl::TransformMessage>(corrupt, tm, header));
}

TEST(OpenIgtl, ALiveSlavesTipReachesAClientAndABadClientIsDroppedAlone) {
  forcelink::testing::SlaveFixture slave;
  SlaveWatcher watcher(slave.endpoint(), 120.0, "igtl test");
  view::WatcherSource source(watcher);
  view::ViewOptions o;
  o.listen = {boost::asio::ip::make_address("127.0.0.1"), 0};
  o.igtl_listen = boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0);
  boost::asio::io_context io;
  view::ViewServer server(io, o, source);
  server.start();
  std::thread thread([&] { io.run(); });

  auto client = igtl::ClientSocket::New();
  ASSERT_EQ(client->ConnectToServer("127.0.0.1", server.igtl_port()), 0);
  auto bad = igtl::ClientSocket::New();
  ASSERT_EQ(bad->ConnectToServer("127.0.0.1", server.igtl_port()), 0);
  std::string huge(view::igtl::kHeaderBytes, '\0');
  huge[42] = 0x7f;  // a body of 2^62 bytes announced
  bad->Send(huge.data(), huge.size());

  int transforms = 0, strings = 0, bad_crc = 0;
  double worst_mm = 0;
  while (transforms < 50) {  // counted, not timed: the rate is a benchmark's to measure, not a test's
    const std::string bytes = receive(client);
    ASSERT_FALSE(bytes.empty()) << "the bridge closed a good client";
    igtl::MessageHeader::Pointer header;
    if (std::strncmp(bytes.data() + 2, "TRANSFORM", 12) == 0) {
      igtl::TransformMessage::Pointer tm;
      if (!unpack<igtl::TransformMessage>(bytes, tm, header)) ++bad_crc;
      igtl::Matrix4x4 m;
      tm->GetMatrix(m);
      const auto p = watcher.latest().slave_position_m;  // the slave at rest: its scalpel is where it started
      const double want[3] = {p[1] * 1000, p[2] * 1000, p[0] * 1000};  // (u2, u3, u1), the view's world
      for (int i = 0; i < 3; ++i) worst_mm = std::max(worst_mm, std::abs(m[i][3] - want[i]));
      ++transforms;
    } else {
      igtl::StringMessage::Pointer sm;
      if (!unpack<igtl::StringMessage>(bytes, sm, header)) ++bad_crc;
      EXPECT_STREQ(header->GetDeviceName(), "forcelink_forces");
      const auto j = nlohmann::json::parse(sm->GetString());
      EXPECT_EQ(j["env_force_n"].size(), 3u);
      ++strings;
    }
  }
  EXPECT_EQ(bad_crc, 0);
  EXPECT_NEAR(strings, transforms, 1);  // sent in pairs: the last pair's string may not have been read
  EXPECT_LT(worst_mm, 1e-3);  // float32 millimetres
  // The bridge may have streamed to it before reading its header (seen under TSan); then the stream must
  // end. A client left connected would go on receiving and reach the cap instead.
  bad->SetReceiveTimeout(10000);
  char bytes[4096];
  int n = 0;
  for (long total = 0; total < (1L << 20) && (n = bad->Receive(bytes, sizeof bytes, 0)) > 0;) total += n;
  EXPECT_LE(n, 0) << "the client announcing 2^62 bytes was not dropped";
  client->CloseSocket();
  boost::asio::post(io, [&] {
    server.stop();
    io.stop();
  });
  thread.join();
}
#endif
