// The TLS lockstep controller's handover (docs/LATENCY.md, "Over TLS too"): the io thread hands the socket
// and OpenSSL to the own reader after the Welcome and takes them back before it writes again. These tests
// fail when that loses a record or answers one twice, when the io thread leaves OpenSSL's input behind in
// Asio's BIO pair, when a write after the handback does not continue OpenSSL's stream, and when the io
// thread writes while the own reader still answers. Every wait is a message's deadline (expect_message's
// 2 s), never the client's own send timeout.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/net/handshake.hpp"
#include "support/lockstep_peer.hpp"
#include "support/slave_fixture.hpp"
#include "support/test_certs.hpp"

namespace forcelink {
namespace {

using protocol::Mode;
using protocol::Role;
using testing::TlsLab;

slave::SlaveConfig handover_slave_config(const TlsLab& lab) {
  slave::SlaveConfig c;
  c.tls.settings = lab.slave_settings();
  c.tls.roles = {{"ctl", slave::Permission::kControl}};
  return c;
}

/// A lockstep controller joined over TLS, once the own reader has taken its connection (the process's thread
/// count rose from `before` by one; an ASSERT fails the test when it did not).
std::unique_ptr<FrameSocket> join_own_reader(testing::SlaveFixture& slave, TlsLab& lab, const std::string& name,
                                             std::size_t before) {
  auto s = slave.join(Role::kController, Mode::kLockstep, name, nullptr, 0.0, lab.client("ctl"));
  EXPECT_EQ(testing::threads_once(before + 1), before + 1) << "no own reader started over TLS";
  return s;
}

/// Demand k's frame (sequence k), as demand_burst() makes it.
std::vector<std::uint8_t> demand_frame(std::uint32_t k) { return testing::demand_burst(k, k); }

/// Reads the answers to demands `first` to `last`: each once, in order (its echo is its demand's sequence,
/// and the slave has stepped once per demand since the session began at `first_tick`).
void expect_answers(FrameSocket& s, std::uint32_t first, std::uint32_t last, std::uint64_t first_tick) {
  for (std::uint32_t k = first; k <= last; ++k) {
    const auto fb = testing::expect_message<protocol::EnvFeedback>(s);
    ASSERT_EQ(fb.echo_sequence, k) << "an answer lost or answered twice";
    ASSERT_EQ(fb.slave_tick, first_tick + (k - first)) << "the slave stepped a demand twice, or skipped one";
  }
}

/// What is wrong after the slave's Bye ("" when nothing is): nothing more may come, and the stream ends (no
/// frame, and no record OpenSSL cannot open; the slave closes without close_notify).
std::string problem_after_bye(FrameSocket& s) {
  try {
    return s.receive(std::chrono::milliseconds(2000)) ? "a frame after the Bye"
                                                      : "the stream stayed open after the Bye";
  } catch (const NetworkError& e) {
    const std::string why = e.what();
    for (const char* broken : {"mac", "decrypt", "record"})
      if (why.find(broken) != std::string::npos) return "after the Bye: " + why;
  }
  return "";
}

/// The slave's next message, which must be its Bye, and then the end (problem_after_bye()): the Bye's reason,
/// or what came instead.
std::string bye_then_nothing(FrameSocket& s) {
  const auto m = s.receive(std::chrono::milliseconds(2000));
  if (!m) return "no Bye within 2 s";
  const auto* bye = std::get_if<protocol::Bye>(&m->message);
  if (!bye)
    return "a message of type " + std::to_string(static_cast<int>(protocol::type_of(m->message))) +
           " where the Bye was due";
  const std::string problem = problem_after_bye(s);
  return problem.empty() ? bye->reason : problem;
}

TEST(TlsHandover, DemandsSentInTheHellosSegmentAreEachAnsweredOnce) {
  // The Hello's record and eight demands' records reach the slave in one TCP segment, so Asio's BIO pair
  // holds the demands when the io thread would hand over: it must not (their bytes would be left behind),
  // and must answer each itself. Several connections, since which thread reads on is the slave's choice.
  TlsLab lab;
  testing::SlaveFixture slave(handover_slave_config(lab));
  for (int connection = 0; connection < 4; ++connection) {
    auto s = slave.connect(lab.client("ctl"));
    s->hold_sends(true);
    s->send(make_hello(Role::kController, Mode::kLockstep, 0.0, "pipelined from the start"));
    for (std::uint32_t k = 1; k <= 8; ++k) s->send_raw(demand_frame(k));  // a record each
    s->hold_sends(false);
    ASSERT_NO_THROW(testing::expect_message<protocol::Welcome>(*s));
    expect_answers(*s, 1, 8, 1);
    for (std::uint32_t k = 9; k <= 12; ++k) {  // and the session goes on, whoever reads it
      s->send_raw(demand_frame(k));
      expect_answers(*s, k, k, k);
    }
    s->send(protocol::Bye{"done"});
  }
}

TEST(TlsHandover, RecordsPipelinedToTheOwnReaderAreEachAnsweredOnceInOrder) {
  // After the Welcome the own reader holds the stream: records in one segment, frames sharing a record,
  // and frames cut across records each get one answer, in order.
  TlsLab lab;
  testing::SlaveFixture slave(handover_slave_config(lab));
  const std::size_t before = testing::thread_count();
  auto s = join_own_reader(slave, lab, "pipeline", before);
  std::uint32_t k = 1;
  s->hold_sends(true);  // sixteen records in one segment
  for (std::uint32_t i = 0; i < 16; ++i) s->send_raw(demand_frame(k + i));
  s->hold_sends(false);
  expect_answers(*s, k, k + 15, k);
  k += 16;
  s->send_raw(testing::demand_burst(k, k + 15));  // sixteen frames in one record
  expect_answers(*s, k, k + 15, k);
  k += 16;
  // Five frames in records of 37 bytes: every frame cut across records, at a different place each time.
  const auto frames = testing::demand_burst(k, k + 4);
  s->hold_sends(true);
  for (std::size_t at = 0; at < frames.size(); at += 37)
    s->send_raw(std::span(frames).subspan(at, std::min<std::size_t>(37, frames.size() - at)));
  s->hold_sends(false);
  expect_answers(*s, k, k + 4, k);
  k += 5;
  // A demand that repeats the last sequence: the own reader hands it to the io thread, which takes the
  // stream back and writes its Bye through Asio's TLS: it must open as the next record of the stream.
  s->send_raw(demand_frame(k - 1));
  const std::string reason = bye_then_nothing(*s);
  EXPECT_NE(reason.find("went backwards"), std::string::npos) << reason;
  EXPECT_EQ(testing::threads_once(before), before) << "the own reader did not end";
}

TEST(TlsHandover, TheIdleTimeoutsByeAfterTheHandbackOpensAsTheNextRecord) {
  // The io thread takes the stream back while the own reader waits in its recv (the idle timer fires), and
  // writes the Bye through Asio's TLS: after the own reader's answers, as the stream's next record.
  TlsLab lab;
  slave::SlaveConfig config = handover_slave_config(lab);
  config.idle_timeout_s = 0.3;
  testing::SlaveFixture slave(config);
  const std::size_t before = testing::thread_count();
  auto s = join_own_reader(slave, lab, "goes quiet", before);
  for (std::uint32_t k = 1; k <= 10; ++k) {
    s->send_raw(demand_frame(k));
    expect_answers(*s, k, k, k);
  }
  const std::string reason = bye_then_nothing(*s);
  EXPECT_NE(reason.find("idle timeout"), std::string::npos) << reason;
  EXPECT_EQ(testing::threads_once(before), before) << "the own reader did not end";
}

TEST(TlsHandover, TheIoThreadWritesOnlyOnceTheOwnReaderHasStopped) {
  // A second Hello after 100 of 250 pipelined demands: the own reader answers the first 100, hands the
  // Hello to the io thread and answers on until that thread stops it; the io thread's Bye comes after every
  // answer, none after it, none torn. Answers past the Hello are the own reader's until it stops, so they
  // are counted, not fixed.
  TlsLab lab;
  testing::SlaveFixture slave(handover_slave_config(lab));
  const std::size_t before = testing::thread_count();
  for (int connection = 0; connection < 5; ++connection) {
    auto s = join_own_reader(slave, lab, "says hello twice", before);
    std::vector<std::uint8_t> stream = testing::demand_burst(1, 100);
    const auto hello = protocol::encode(make_hello(Role::kController, Mode::kLockstep, 0.0, "again"), {101, 0, 0});
    stream.insert(stream.end(), hello.begin(), hello.end());
    const auto rest = testing::demand_burst(102, 250);  // more than the own reader answers before it is stopped
    stream.insert(stream.end(), rest.begin(), rest.end());
    s->hold_sends(true);
    try {
      for (std::size_t at = 0; at < stream.size(); at += 500)  // records of 500 bytes, frames cut across them
        s->send_raw(std::span(stream).subspan(at, std::min<std::size_t>(500, stream.size() - at)));
    } catch (const NetworkError&) {
      // The slave may close once it has written its Bye, before a loaded client has sent the rest: what it
      // wrote before closing is still read below.
    }
    s->hold_sends(false);
    expect_answers(*s, 1, 100, 1);
    std::uint32_t after_hello = 0;
    std::string reason;
    for (;;) {
      const auto m = s->receive(std::chrono::milliseconds(2000));
      ASSERT_TRUE(m) << "neither an answer nor the Bye within 2 s";
      if (const auto* fb = std::get_if<protocol::EnvFeedback>(&m->message)) {
        ASSERT_EQ(fb->echo_sequence, 102 + after_hello) << "an answer past the Hello out of order";
        ASSERT_EQ(fb->slave_tick, 101 + after_hello);
        ++after_hello;
        continue;
      }
      const auto* bye = std::get_if<protocol::Bye>(&m->message);
      ASSERT_NE(bye, nullptr) << "neither an answer nor the Bye";
      reason = bye->reason;
      break;
    }
    EXPECT_NE(reason.find("a second Hello"), std::string::npos) << reason;
    std::printf("connection %d: %u answers after the second Hello, then the Bye\n", connection, after_hello);
    EXPECT_EQ(problem_after_bye(*s), "");
    EXPECT_EQ(testing::threads_once(before), before) << "the own reader did not end";
  }
}

}  // namespace
}  // namespace forcelink
