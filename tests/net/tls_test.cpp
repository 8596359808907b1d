// TLS on the link (docs/SECURITY.md): mutual authentication, roles from certificates, and every way a
// client can be wrong — each refused with a message that names the problem, and the slave still serving.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include <openssl/err.h>
#include <openssl/ssl.h>

#include "common/error.hpp"
#include "common/net/slave_watcher.hpp"
#include "common/net/tls.hpp"
#include "master/link/realtime_client.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "support/lockstep_peer.hpp"
#include "support/slave_fixture.hpp"
#include "support/test_certs.hpp"

namespace forcelink {
namespace {

using namespace std::chrono_literals;
using protocol::Mode;
using protocol::Role;
using testing::TlsLab;

slave::SlaveConfig tls_slave(const TlsLab& lab) {
  slave::SlaveConfig c;
  c.tls.settings = lab.slave_settings();
  c.tls.roles = {{"ctl", slave::Permission::kControl}, {"obs", slave::Permission::kObserve}};
  c.handshake_timeout_s = 0.5;
  return c;
}

/// What goes wrong when `client` tries a lockstep session: the exception's text ("" if it worked).
std::string failure_of(testing::SlaveFixture& slave, const testing::SlaveFixture::Client& client,
                       Role role = Role::kController) {
  try {
    auto s = slave.join(role, Mode::kLockstep, "probe", nullptr, 0.0, client);
    s->send(protocol::ForceDemand{});
    testing::expect_message<protocol::EnvFeedback>(*s);
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

/// The slave still serves a good controller.
void expect_still_serving(testing::SlaveFixture& slave, TlsLab& lab) {
  EXPECT_EQ(failure_of(slave, lab.client("ctl")), "") << "the slave should still serve";
}

TEST(Tls, AControllerAndAnObserverWorkOverMutualTls) {
  TlsLab lab;
  testing::SlaveFixture slave(tls_slave(lab));
  {  // the real-time loop publishes to observers while no lockstep controller holds the slave
    SlaveWatcher watcher(slave.endpoint(), 100.0, "tls observer", 2s, lab.client("obs"));
    for (int i = 0; i < 100 && watcher.updates() < 3; ++i) std::this_thread::sleep_for(10ms);
    EXPECT_GE(watcher.updates(), 3u);
  }
  const auto ctl = lab.client("ctl");
  master::TcpLockstepLink link(slave.endpoint(), 1000.0, "tls controller", 2000ms, ctl.get());
  const auto fb = link.exchange(protocol::ForceDemand{{0, 0.1, 0}, {}, {}}, 0);
  EXPECT_EQ(fb.slave_tick, 1u);
}

TEST(Tls, TheLockstepControllerIsReadOnAThreadOfItsOwnOverTlsToo) {
  // docs/LATENCY.md, "TLS": the shared slave's lockstep controller over TLS gets the clear one's own reader,
  // which then holds the TLS stream; its answers are right, its observers see them, and it hands the stream
  // back for the Bye and the close (the next controller is served at once).
  TlsLab lab;
  testing::SlaveFixture slave(tls_slave(lab));
  auto obs = slave.join(Role::kObserver, Mode::kRealtime, "viewer", nullptr, 0.0, lab.client("obs"));
  const std::size_t before = testing::thread_count();
  {
    auto ctl = slave.join(Role::kController, Mode::kLockstep, "replay", nullptr, 0.0, lab.client("ctl"));
    EXPECT_EQ(testing::threads_once(before + 1), before + 1) << "no own reader started over TLS";
    for (std::uint32_t k = 1; k <= 20; ++k) {
      const std::uint32_t seq = ctl->send(protocol::ForceDemand{{0, 0.01 * k, 0}, {}, {}});
      const auto fb = testing::expect_message<protocol::EnvFeedback>(*ctl);
      EXPECT_EQ(fb.slave_tick, k);
      EXPECT_EQ(fb.echo_sequence, seq);
    }
    bool saw_a_step = false;
    for (int i = 0; i < 200 && !saw_a_step; ++i) {
      const auto fb = testing::expect_message<protocol::EnvFeedback>(*obs);
      saw_a_step = fb.echo_sequence != 0 && fb.slave_tick <= 20 && !fb.demand_zeroed;
    }
    EXPECT_TRUE(saw_a_step) << "the observer never saw a lockstep step over TLS";
    ctl->send(protocol::Bye{"done"});
  }
  EXPECT_EQ(testing::threads_once(before), before);
  EXPECT_EQ(failure_of(slave, lab.client("ctl")), "") << "the next TLS controller was not served";
}

TEST(Tls, ALockstepControllerThatNeverReadsIsClosedOverTlsToo) {
  // The own reader's TLS answers are blocking sends bounded by SO_SNDTIMEO: a peer that takes nothing still
  // has its connection closed by the idle or stall timeout, which ends the thread, and frees the slot.
  TlsLab lab;
  slave::SlaveConfig config = tls_slave(lab);
  config.idle_timeout_s = 1.0;
  testing::SlaveFixture slave(config);
  const std::size_t before = testing::thread_count();
  auto stuck = slave.join(Role::kController, Mode::kLockstep, "stuck", nullptr, 0.0, lab.client("ctl"));
  stuck->set_receive_buffer(4096);
  ASSERT_EQ(testing::threads_once(before + 1), before + 1) << "no own reader started over TLS";
  std::uint32_t k = 1;
  EXPECT_TRUE(testing::closed_while_sending([&] {
    stuck->send_raw(testing::demand_burst(k, k + 63));
    k += 64;
  })) << "a TLS lockstep controller that never reads was still connected after 10 s";
  // A TLS send of the client's own also ends by its send timeout (5 s), slave or not: that the slave closed
  // is its own reader ended while the stuck client still holds its socket.
  EXPECT_EQ(testing::threads_once(before), before) << "the slave never closed the controller that never reads";
  EXPECT_EQ(failure_of(slave, lab.client("ctl")), "");
}

TEST(Tls, AFailuresTextSaysOpenSslsReasonOnceOrTheSystemsError) {
  // The same reason stacked twice (OpenSSL queues a failure at several levels) is said once; the next one
  // after it; an empty queue leaves the descriptor's errno, or the end without close_notify. (OpenSSL's
  // texts are loaded as a TLS context is made, which every daemon does before its first TLS error.)
  OPENSSL_init_ssl(OPENSSL_INIT_LOAD_SSL_STRINGS | OPENSSL_INIT_LOAD_CRYPTO_STRINGS, nullptr);
  ERR_clear_error();
  ERR_raise(ERR_LIB_SSL, SSL_R_BAD_WRITE_RETRY);
  ERR_raise(ERR_LIB_SSL, SSL_R_BAD_WRITE_RETRY);
  ERR_raise(ERR_LIB_SSL, SSL_R_UNEXPECTED_EOF_WHILE_READING);
  EXPECT_EQ(tls_failure_text(SSL_ERROR_SSL, 0), "bad write retry; unexpected eof while reading");
  EXPECT_EQ(ERR_peek_error(), 0u) << "the queue is read to its end";
  EXPECT_EQ(tls_failure_text(SSL_ERROR_SYSCALL, ECONNRESET), std::strerror(ECONNRESET));
  EXPECT_NE(tls_failure_text(SSL_ERROR_SYSCALL, 0).find("without close_notify"), std::string::npos);
}

TEST(Tls, TheRealtimeClientRunsOverTls) {
  TlsLab lab;
  testing::SlaveFixture slave(tls_slave(lab));
  master::RealtimeClient client(slave.endpoint(), "tls realtime", 1000.0, 0.5, lab.client("ctl"));
  client.start();
  ASSERT_TRUE(client.wait_connected(3s)) << client.error();
  bool fresh = false;
  for (int i = 0; i < 200 && !fresh; ++i) {
    client.send(protocol::ForceDemand{});
    client.feedback(&fresh);
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_TRUE(fresh);
  client.stop("test over");
}

TEST(Tls, ClientsWithoutAValidCertificateAreRefusedAndTheSlaveGoesOn) {
  TlsLab lab;
  testing::SlaveFixture slave(tls_slave(lab));
  testing::TestCa other(lab.dir() / "other", "other");
  struct Case {
    const char* what;
    testing::SlaveFixture::Client client;
    const char* says;  // in the client's error
  };
  auto no_certificate = std::make_shared<TlsClient>();
  no_certificate->context =
      std::make_shared<boost::asio::ssl::context>(boost::asio::ssl::context::tls_client);
  SSL_CTX_load_verify_locations(no_certificate->context->native_handle(), lab.ca().ca_file().c_str(),
                                nullptr);
  SSL_CTX_set_verify(no_certificate->context->native_handle(), SSL_VERIFY_PEER, nullptr);
  no_certificate->server_name = "127.0.0.1";
  auto tls12 = std::make_shared<TlsClient>(*lab.client("ctl"));
  tls12->context = make_tls_context(lab.ca().leaf("ctl12", {"DNS:ctl"}), TlsSide::kClient);
  SSL_CTX_set_min_proto_version(tls12->context->native_handle(), TLS1_2_VERSION);
  SSL_CTX_set_max_proto_version(tls12->context->native_handle(), TLS1_2_VERSION);
  const Case cases[] = {
      {"no certificate", no_certificate, "certificate required"},
      {"another CA's certificate",
       make_tls_client(other.leaf("ctl", {"DNS:ctl"}, -60, 3600, lab.ca().ca_file()), "127.0.0.1"),
       "unknown ca"},
      {"an expired certificate", make_tls_client(lab.ca().leaf("ctl", {}, -7200, -3600), "127.0.0.1"),
       "certificate expired"},
      {"a certificate not yet valid", make_tls_client(lab.ca().leaf("ctl", {}, 3600, 7200), "127.0.0.1"),
       "certificate"},
      {"TLS 1.2", tls12, "protocol version"},
  };
  for (const auto& c : cases) {
    const std::string why = failure_of(slave, c.client);
    std::printf("%s: %s\n", c.what, why.c_str());
    EXPECT_NE(why.find(c.says), std::string::npos) << c.what << ": " << why;
    expect_still_serving(slave, lab);
  }
}

TEST(Tls, TheMasterRefusesASlaveWhoseCertificateIsWrong) {
  TlsLab lab;
  const auto ctl = lab.client("ctl");
  struct Case {
    const char* what;
    TlsSettings slave;
    const char* says;
  };
  testing::TestCa other(lab.dir() / "other", "other");
  const Case cases[] = {
      {"the wrong host", lab.ca().leaf("elsewhere", {"DNS:elsewhere.example"}), "IP address mismatch"},
      {"an expired slave", lab.ca().leaf("old", {"IP:127.0.0.1"}, -7200, -3600), "certificate has expired"},
      {"another CA's slave", other.leaf("impostor", {"IP:127.0.0.1"}, -60, 3600, lab.ca().ca_file()),
       "unable to get local issuer certificate"},
  };
  for (const auto& c : cases) {
    auto config = tls_slave(lab);
    config.tls.settings = c.slave;
    testing::SlaveFixture slave(config);
    const std::string why = failure_of(slave, ctl);
    std::printf("%s: %s\n", c.what, why.c_str());
    EXPECT_NE(why.find(c.says), std::string::npos) << c.what << ": " << why;
  }
}

TEST(Tls, RolesComeFromTheCertificate) {
  TlsLab lab;
  testing::SlaveFixture slave(tls_slave(lab));
  const std::string observer = failure_of(slave, lab.client("obs"), Role::kController);
  EXPECT_NE(observer.find("'obs'"), std::string::npos) << observer;
  EXPECT_NE(observer.find("may only observe, and asked to control"), std::string::npos) << observer;
  EXPECT_EQ(failure_of(slave, lab.client("obs"), Role::kObserver).find("refused"), std::string::npos);
  const std::string nobody = failure_of(slave, lab.client("nobody"), Role::kObserver);
  EXPECT_NE(nobody.find("may do nothing here"), std::string::npos) << nobody;
  expect_still_serving(slave, lab);
}

TEST(Tls, TheClearAndTlsMeetOnlyToBeToldSo) {
  TlsLab lab;
  {
    testing::SlaveFixture tls_only(tls_slave(lab));
    const std::string plain = failure_of(tls_only, nullptr);
    EXPECT_NE(plain.find("accepts TLS connections only"), std::string::npos) << plain;
    expect_still_serving(tls_only, lab);
  }
  testing::SlaveFixture clear;
  const std::string tls = failure_of(clear, lab.client("ctl"));
  EXPECT_NE(tls.find("TLS handshake"), std::string::npos) << tls;
  EXPECT_NE(tls.find("without TLS?"), std::string::npos) << tls;
}

// The real-time master says the same as the lockstep one (issue 35, item 11: it left the hint out).
TEST(Tls, TheRealtimeClientToASlaveInTheClearAsksWhetherItRunsWithoutTls) {
  TlsLab lab;
  testing::SlaveFixture clear;
  master::RealtimeClient client(clear.endpoint(), "tls realtime", 1000.0, 0.5, lab.client("ctl"));
  client.start();
  EXPECT_FALSE(client.wait_connected(3s));
  const std::string error = client.error();
  client.stop("test over");
  EXPECT_NE(error.find("TLS handshake"), std::string::npos) << error;
  EXPECT_NE(error.find("(is the slave running without TLS?)"), std::string::npos) << error;
}

TEST(Tls, GarbageAndAHandshakeThatNeverEndsAreDroppedWhileOthersAreServed) {
  TlsLab lab;
  testing::SlaveFixture slave(tls_slave(lab));
  auto garbage = std::make_unique<FrameSocket>(slave.endpoint(), 1000ms);
  const std::uint8_t bytes[] = {0x16, 0x03, 0x01, 0x00, 0x05, 'h', 'e', 'l', 'l', 'o', 0x99, 0x99};
  garbage->send_raw(bytes);
  // The slave answers with a TLS alert (not a frame) and closes.
  EXPECT_ANY_THROW(while (garbage->receive(2000ms)){}) << "garbage in the handshake is dropped";
  // Slowloris: the record header of a ClientHello, then nothing. Another client is served meanwhile, and
  // the slot goes after handshake_timeout_s (0.5 s).
  auto slow = std::make_unique<FrameSocket>(slave.endpoint(), 1000ms);
  slow->send_raw(std::span<const std::uint8_t>(bytes, 3));
  expect_still_serving(slave, lab);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW((void)slow->receive(5000ms), NetworkError);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s) << "the stalled handshake holds its slot";
}

TEST(Tls, APrivateKeyOthersCanReadIsRefused) {
  TlsLab lab;
  auto s = lab.slave_settings();
  ::chmod(s.key_file.c_str(), 0644);
  try {
    make_tls_context(s, TlsSide::kServer);
    FAIL() << "a world-readable key was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(s.key_file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0644"), std::string::npos) << e.what();
  }
  s.cert_file = (lab.dir() / "missing.pem").string();
  EXPECT_THROW(make_tls_context(s, TlsSide::kServer), ConfigError);
}

}  // namespace
}  // namespace forcelink

namespace forcelink {
namespace {

// Issue 35 item 5: a TLS slave full of peers that said Hello refuses the next one inside TLS, and the master
// (both links) says the slave is full, after retrying for busy_retry_s.
TEST(Tls, AFullSlaveRefusesInsideTlsAndTheMasterSaysItIsFull) {
  TlsLab lab;
  auto config = tls_slave(lab);
  config.max_connections = 1;
  config.max_pending = 1;
  config.max_pending_per_source = 1;
  testing::SlaveFixture slave(config);
  const auto holder = slave.join(Role::kObserver, Mode::kRealtime, "holds the one slot", nullptr, 10.0,
                                 lab.client("obs"));
  const auto ctl = lab.client("ctl");
  try {
    master::TcpLockstepLink link(slave.endpoint(), 1000.0, "lockstep", 2000ms, ctl.get());
    FAIL() << "a full slave took a controller";
  } catch (const BusyError& e) {
    EXPECT_NE(std::string(e.what()).find("server full"), std::string::npos) << e.what();
  }
  master::RealtimeClient client(slave.endpoint(), "realtime", 1000.0, 0.1, ctl);
  client.set_busy_retry(0.5);
  client.start();
  EXPECT_FALSE(client.wait_connected(5s));
  EXPECT_NE(client.error().find("server full"), std::string::npos) << client.error();
  EXPECT_NE(client.error().find("retries"), std::string::npos) << "it retried: " << client.error();
  EXPECT_EQ(client.error().find("wrong version number"), std::string::npos) << client.error();
}

}  // namespace
}  // namespace forcelink
