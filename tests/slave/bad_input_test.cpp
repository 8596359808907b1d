// Every malformed-input class of docs/PROTOCOL.md ("Errors"), sent over a real socket to a real server: each
// gets its documented outcome, and the server still serves a valid session afterwards.
#include <gtest/gtest.h>

#include <limits>

#include "common/error.hpp"
#include "protocol/wire_io.hpp"
#include "support/slave_fixture.hpp"
#include "support/test_certs.hpp"

namespace forcelink::slave {
namespace {

using namespace protocol;
using forcelink::testing::SlaveFixture;
using std::chrono::milliseconds;

enum class Before { kNothing, kController, kObserver };
enum class Outcome { kReject, kBye, kIgnored };

struct BadInput {
  const char* name;
  Before before;
  std::function<std::vector<std::uint8_t>(std::uint32_t next_sequence)> bytes;
  Outcome outcome;
  std::string reason_contains;  ///< in the Reject's or Bye's text
};

std::vector<std::uint8_t> frame(const Message& m, std::uint32_t seq, std::uint8_t flags = 0) {
  return encode(m, {seq, 1, flags});
}

/// Re-seals a frame after its header or payload was edited, so that only the intended fault remains.
std::vector<std::uint8_t> resealed(std::vector<std::uint8_t> f, std::uint8_t type, std::uint8_t flags) {
  FrameHeader h;
  WireReader r(std::span<const std::uint8_t>(f).subspan(8, 12));
  h.sequence = r.u32();
  h.timestamp_ns = r.u64();
  h.type = type;
  h.flags = flags;
  h.payload_length = static_cast<std::uint32_t>(f.size() - kHeaderSize);
  seal_frame(h, f);
  return f;
}

/// Broken framing: magic, version, CRC, length, types.
std::vector<BadInput> framing_cases() {
  return {
      {"BadMagic", Before::kController,
       [](std::uint32_t) { return std::vector<std::uint8_t>{'G', 'A', 'R', 'B', 'A', 'G', 'E', '!'}; },
       Outcome::kBye, "bad magic"},
      {"UnknownMajorVersion", Before::kNothing,
       [](std::uint32_t s) {
         auto f = frame(Hello{{1, 0}, Role::kController, Mode::kLockstep, 0, "x"}, s);
         f[4] = 3;
         f[5] = 0;  // version 3.0 in the header
         return f;
       },
       Outcome::kReject, "3.0"},
      {"BadCrc", Before::kController,
       [](std::uint32_t s) {
         auto f = frame(ForceDemand{}, s);
         f[50] ^= 1;
         return f;
       },
       Outcome::kBye, "bad CRC"},
      {"OversizeLength", Before::kController,
       [](std::uint32_t s) {
         auto f = frame(ForceDemand{}, s);
         f[20] = 0xFF, f[21] = 0xFF, f[22] = 0xFF, f[23] = 0x7F;
         return f;
       },
       Outcome::kBye, "payload too large"},
      {"TruncatedPayload", Before::kController,
       [](std::uint32_t s) {
         auto f = frame(ForceDemand{}, s);
         f.resize(f.size() - 16);
         return resealed(f, static_cast<std::uint8_t>(MessageType::kForceDemand), 0);
       },
       Outcome::kBye, "truncated payload"},
      {"UnknownTypeWithoutMayIgnore", Before::kController,
       [](std::uint32_t s) { return resealed(frame(Heartbeat{}, s), 99, 0); }, Outcome::kBye,
       "unknown message type"},
      {"UnknownTypeWithMayIgnore", Before::kController,
       [](std::uint32_t s) { return resealed(frame(Heartbeat{}, s), 99, kFlagMayIgnore); }, Outcome::kIgnored,
       ""},
  };
}

/// Well-framed messages that break the rules: values, roles, order, sequences, flags.
std::vector<BadInput> message_cases() {
  return {
      {"ForceDemandFromAnObserver", Before::kObserver,
       [](std::uint32_t s) { return frame(ForceDemand{}, s); }, Outcome::kBye, "observer"},
      {"NaNForce", Before::kController,
       [](std::uint32_t s) {
         return frame(ForceDemand{{std::numeric_limits<double>::quiet_NaN(), 0, 0}, {}, {}}, s);
       },
       Outcome::kBye, "non-finite value"},
      {"InfiniteVelocity", Before::kController,
       [](std::uint32_t s) {
         return frame(ForceDemand{{}, {}, {0, std::numeric_limits<double>::infinity(), 0}}, s);
       },
       Outcome::kBye, "non-finite value"},
      {"HugeForce", Before::kController,
       [](std::uint32_t s) {
         return frame(ForceDemand{{0, 2e6, 0}, {}, {}}, s);
       },
       Outcome::kBye, "value out of range"},
      {"ForceDemandBeforeHello", Before::kNothing, [](std::uint32_t s) { return frame(ForceDemand{}, s); },
       Outcome::kReject, "expected Hello"},
      {"SecondHello", Before::kController,
       [](std::uint32_t s) {
         return frame(Hello{{1, 0}, Role::kController, Mode::kLockstep, 0, "again"}, s);
       },
       Outcome::kBye, "second Hello"},
      {"SequenceGoingBackwards", Before::kController,
       [](std::uint32_t s) {
         auto a = frame(ForceDemand{}, s + 5);
         auto b = frame(ForceDemand{}, s + 2);
         a.insert(a.end(), b.begin(), b.end());
         return a;
       },
       Outcome::kBye, "went backwards"},
      {"AServerMessageFromAClient", Before::kController,
       [](std::uint32_t s) {
         return frame(Welcome{{1, 0}, 1, 1000, "x", {}}, s);
       },
       Outcome::kBye, "may not send"},
      {"UnknownRole", Before::kNothing,
       [](std::uint32_t s) {
         auto f = frame(Hello{{1, 0}, Role::kController, Mode::kLockstep, 0, "x"}, s);
         f[kHeaderSize + 2] = 7;
         return resealed(f, static_cast<std::uint8_t>(MessageType::kHello), 0);
       },
       Outcome::kBye, "invalid enumerator"},
      {"ReservedHeaderFlag", Before::kController,
       [](std::uint32_t s) { return frame(ForceDemand{}, s, 0x80); }, Outcome::kBye,
       "reserved flag bits set"},
      {"ReservedHeaderFlagOnHello", Before::kNothing,
       [](std::uint32_t s) {
         return frame(Hello{{1, 1}, Role::kController, Mode::kLockstep, 0, "x"}, s, 0x02);
       },
       Outcome::kBye, "reserved flag bits set"},
  };
}

const std::vector<BadInput>& cases() {
  static const std::vector<BadInput> all = [] {
    std::vector<BadInput> v = framing_cases();
    for (auto& c : message_cases()) v.push_back(std::move(c));
    return v;
  }();
  return all;
}

/// Each case in the clear and over TLS (docs/SECURITY.md): the frame layer under TLS is the same code.
class BadInputTest : public ::testing::TestWithParam<std::tuple<BadInput, bool>> {};

TEST_P(BadInputTest, GetsItsDocumentedOutcomeAndTheServerGoesOn) {
  const BadInput& c = std::get<0>(GetParam());
  std::optional<testing::TlsLab> lab;
  SlaveConfig config;
  std::shared_ptr<const TlsClient> client;
  if (std::get<1>(GetParam())) {
    lab.emplace();
    config.tls.settings = lab->slave_settings();
    config.tls.roles = {{"ctl", Permission::kControl}, {"obs", Permission::kObserve}};
    client = lab->client(c.before == Before::kObserver ? "obs" : "ctl");
  }
  SlaveFixture slave(config, nullptr, client);
  std::unique_ptr<FrameSocket> s;
  std::uint32_t next_sequence = 0;
  if (c.before == Before::kNothing) {
    s = slave.connect();
  } else {
    s = slave.join(c.before == Before::kController ? Role::kController : Role::kObserver, Mode::kLockstep,
                   "bad");
    next_sequence = 1;  // the Hello was frame 0
  }
  s->send_raw(c.bytes(next_sequence));

  if (c.outcome == Outcome::kIgnored) {
    s->send(ForceDemand{});
    EXPECT_NO_THROW(testing::expect_message<EnvFeedback>(*s)) << "the session should go on";
  } else {
    std::string said;
    bool closed = false;
    try {
      for (;;) {
        auto m = s->receive(milliseconds(2000));
        ASSERT_TRUE(m.has_value()) << "neither an answer nor a close";
        if (auto* r = std::get_if<Reject>(&m->message)) {
          EXPECT_EQ(c.outcome, Outcome::kReject) << "got Reject: " << r->reason;
          said = r->reason;
        } else if (auto* b = std::get_if<Bye>(&m->message)) {
          EXPECT_EQ(c.outcome, Outcome::kBye) << "got Bye: " << b->reason;
          said = b->reason;
        }
      }
    } catch (const NetworkError&) {
      closed = true;
    }
    EXPECT_TRUE(closed) << "the connection must close";
    EXPECT_NE(said.find(c.reason_contains), std::string::npos) << "said: '" << said << "'";
  }
  // The daemon still serves a valid session: a new controller (the bad one's slot is free again) is answered.
  s.reset();
  std::this_thread::sleep_for(milliseconds(20));
  SlaveFixture::Client controller = lab ? lab->client("ctl") : nullptr;
  auto good = slave.join(Role::kController, Mode::kLockstep, "good", nullptr, 0.0, controller);
  good->send(ForceDemand{{0, 0.1, 0}, {}, {}});
  EXPECT_NO_THROW(testing::expect_message<EnvFeedback>(*good));
}

INSTANTIATE_TEST_SUITE_P(EveryClass, BadInputTest,
                         ::testing::Combine(::testing::ValuesIn(cases()), ::testing::Bool()),
                         [](const ::testing::TestParamInfo<std::tuple<BadInput, bool>>& i) {
                           return std::string(std::get<0>(i.param).name) +
                                  (std::get<1>(i.param) ? "OverTls" : "");
                         });

TEST(SlowPeers, AConnectionThatNeverSendsHelloIsDropped) {
  SlaveConfig config;
  config.handshake_timeout_s = 0.2;
  SlaveFixture slave(config);
  auto s = slave.connect();
  EXPECT_EQ(testing::expect_message<Reject>(*s, milliseconds(2000)).code, RejectCode::kBadHandshake);
  EXPECT_THROW(s->receive(milliseconds(2000)), NetworkError);
}

TEST(SlowPeers, APeerTricklingOneByteAtATimeIsTimedOut) {
  SlaveConfig config;
  config.idle_timeout_s = 0.4;
  SlaveFixture slave(config);
  auto s = slave.join(Role::kObserver, Mode::kRealtime, "trickle");
  // Bytes keep coming, but never a whole frame: the idle timeout counts frames, not bytes.
  const auto f = encode(Heartbeat{}, {1, 0, 0});
  bool closed = false;
  for (std::size_t i = 0; i + 1 < f.size() && !closed; ++i) {
    try {
      s->send_raw(std::span<const std::uint8_t>(&f[i], 1));
      while (s->receive(milliseconds(0))) {
      }
    } catch (const NetworkError&) {
      closed = true;
    }
    std::this_thread::sleep_for(milliseconds(100));
  }
  EXPECT_TRUE(closed) << "a trickling peer kept its session alive";
}

}  // namespace
}  // namespace forcelink::slave
