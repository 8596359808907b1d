// The slave server over real loopback TCP, driven by scripted peers step by step.
#include <gtest/gtest.h>

#include "slave/scalpel_skin.hpp"

#include "slave/manipulator3.hpp"

#include <filesystem>
#include <functional>
#include <thread>

#include "common/error.hpp"
#include "common/rt/clock.hpp"
#include "protocol/wire_io.hpp"
#include "support/lockstep_peer.hpp"
#include "support/slave_fixture.hpp"

namespace forcelink::slave {
namespace {

using namespace protocol;
using forcelink::testing::closed_while_sending;
using forcelink::testing::demand_burst;
using forcelink::testing::expect_message;
using forcelink::testing::SlaveFixture;
using forcelink::testing::thread_count;
using forcelink::testing::threads_once;
using std::chrono::milliseconds;

std::vector<EnvFeedback> replay(SlaveFixture& slave, const std::string& name) {
  auto s = slave.join(Role::kController, Mode::kLockstep, name, nullptr, 500.0);
  std::vector<EnvFeedback> out;
  for (int k = 0; k < 300; ++k) {
    const double f = k < 150 ? -1.0 : 0.5;
    s->send(ForceDemand{{f, 0.2 * std::sin(k * 0.05), 0.1}, {}, {}});
    out.push_back(expect_message<EnvFeedback>(*s));
  }
  s->send(Bye{"done"});
  return out;
}

TEST(SlaveServer, WelcomesALockstepControllerWithTheEnvironment) {
  SlaveFixture slave;
  Welcome w;
  auto s = slave.join(Role::kController, Mode::kLockstep, "test", &w, 500.0);
  EXPECT_EQ(w.environment_name, "scalpel_skin");
  EXPECT_EQ(w.control_period_ns, 2'000'000u);  // the requested 500 Hz
  EXPECT_EQ(w.version, (ProtocolVersion{kVersionMajor, kVersionMinor}));
  bool has_mass = false, has_limit = false;
  for (auto& [k, v] : w.parameters) {
    has_mass = has_mass || (k == "mass_kg" && v == 0.05);
    has_limit = has_limit || (k == "max_demand" && v == SlaveConfig{}.max_demand);
  }
  EXPECT_TRUE(has_mass);
  EXPECT_TRUE(has_limit);
}

// A real-time Welcome says how long before its tick the slave steps a demand on arrival (the master's lock
// widens its margin to it, master/trial/phase_lock.hpp); a lockstep one, which has no tick, does not.
TEST(SlaveServer, ARealtimeWelcomeNamesTheDemandWindowAndALockstepOneDoesNot) {
  SlaveFixture slave;
  Welcome realtime, lockstep;
  {
    auto s = slave.join(Role::kController, Mode::kRealtime, "rt", &realtime);
    s->send(Bye{"done"});
  }
  auto l = slave.join(Role::kController, Mode::kLockstep, "ls", &lockstep, 500.0);
  EXPECT_DOUBLE_EQ(welcome_parameter(realtime, "demand_window_s").value_or(-1),
                   SlaveConfig{}.demand_window_us * 1e-6);
  EXPECT_EQ(realtime.parameters.back().first, "max_demand");
  EXPECT_EQ(welcome_parameter(lockstep, "demand_window_s"), std::nullopt);
  SlaveConfig at_the_tick;
  at_the_tick.demand_window_us = 0;
  SlaveFixture plain(at_the_tick);
  Welcome none;
  auto r = plain.join(Role::kController, Mode::kRealtime, "rt0", &none);
  EXPECT_EQ(welcome_parameter(none, "demand_window_s"), std::nullopt);
}

TEST(SlaveServer, LockstepReplaysAreIdenticalBitForBit) {
  SlaveFixture slave;
  auto a = replay(slave, "first");
  auto b = replay(slave, "second");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    // Timestamps echo each run's own clock; every physical field must match exactly.
    a[i].echo_timestamp_ns = b[i].echo_timestamp_ns = 0;
    ASSERT_EQ(a[i], b[i]) << "step " << i;
  }
  EXPECT_TRUE(a[100].in_contact);  // the replay does reach the skin, so the contact path is exercised
}

TEST(SlaveServer, LockstepAnswersEachDemandWithItsSequence) {
  SlaveFixture slave;
  auto s = slave.join(Role::kController, Mode::kLockstep, "seq");
  for (int k = 0; k < 5; ++k) {
    const std::uint32_t seq = s->send(ForceDemand{});
    EXPECT_EQ(expect_message<EnvFeedback>(*s).echo_sequence, seq);
  }
}

TEST(SlaveServer, RefusesASecondControllerNamingTheHolder) {
  SlaveFixture slave;
  auto first = slave.join(Role::kController, Mode::kRealtime, "alice");
  auto second = slave.connect();
  second->send(forcelink::make_hello(Role::kController, Mode::kRealtime, 0, "bob"));
  const Reject r = expect_message<Reject>(*second);
  EXPECT_EQ(r.code, RejectCode::kControllerBusy);
  EXPECT_NE(r.reason.find("'alice'"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("since"), std::string::npos) << r.reason;
}

TEST(SlaveServer, AcceptsANewControllerAfterTheFirstLeaves) {
  SlaveFixture slave;
  {
    auto first = slave.join(Role::kController, Mode::kRealtime, "alice");
    first->send(Bye{"leaving"});
    std::this_thread::sleep_for(milliseconds(50));
  }
  EXPECT_NO_THROW(slave.join(Role::kController, Mode::kRealtime, "bob"));
}

TEST(SlaveServer, ARealtimeControllerThatStopsReadingIsClosedAndFreesTheSlot) {
  // Its feedback goes from the loop straight onto its socket (docs/LATENCY.md): the loop must neither block
  // on a peer that does not read nor keep its slot. On loopback the peer's own demands stop soon after its
  // receive buffer fills (its TCP no longer gets the slave's acknowledgements through), so the slave sees
  // it fall silent and closes it by the idle timeout; with the acknowledgements flowing, the stall timeout
  // (the same idle_timeout_s) closes it instead. Either way: closed, and the next controller is served.
  SlaveConfig config;
  config.idle_timeout_s = 1.0;
  SlaveFixture slave(config);
  auto stuck = slave.connect();
  stuck->set_receive_buffer(16384);  // small enough to fill, large enough for the ACKs of its own demands
  stuck->send(make_hello(Role::kController, Mode::kRealtime, 0, "stuck"));
  EXPECT_TRUE(closed_while_sending([&] {
    stuck->send(ForceDemand{{0.1, 0, 0}, {}, {}});
    std::this_thread::sleep_for(milliseconds(1));
  })) << "a controller that never reads was still connected after 10 s";
  EXPECT_NO_THROW(slave.join(Role::kController, Mode::kRealtime, "next"));
}

TEST(SlaveServer, ObserverReceivesRealtimeFeedback) {
  SlaveFixture slave;
  auto obs = slave.join(Role::kObserver, Mode::kRealtime, "viewer");
  const EnvFeedback a = expect_message<EnvFeedback>(*obs);
  const EnvFeedback b = expect_message<EnvFeedback>(*obs);
  EXPECT_GT(b.slave_tick, a.slave_tick);
  EXPECT_TRUE(a.demand_zeroed);  // no controller: the slave holds zero demand
}

TEST(SlaveServer, ObserverSeesTheControllersDemandTakeEffect) {
  SlaveFixture slave;
  auto ctl = slave.join(Role::kController, Mode::kRealtime, "pilot");
  auto obs = slave.join(Role::kObserver, Mode::kRealtime, "viewer");
  EnvFeedback last;
  for (int k = 0; k < 100; ++k) {
    ctl->send(ForceDemand{{0, 1.0, 0}, {}, {}});
    std::this_thread::sleep_for(milliseconds(1));
    while (auto m = obs->receive(milliseconds(0)))
      if (auto* fb = std::get_if<EnvFeedback>(&m->message)) last = *fb;
  }
  EXPECT_GT(last.slave_velocity_mps[1], 0.0);
  EXPECT_FALSE(last.demand_zeroed);
}

TEST(SlaveServer, WatchdogZeroesTheDemandOfASilentController) {
  SlaveConfig config;
  config.watchdog_ms = 25;
  SlaveFixture slave(config);
  auto ctl = slave.join(Role::kController, Mode::kRealtime, "pilot");
  // Drive it until the feedback shows the demand applied (earlier frames still say "zeroed": no demand yet).
  for (bool applied = false; !applied;) {
    ctl->send(ForceDemand{{0, 1.0, 0}, {}, {}});
    std::this_thread::sleep_for(milliseconds(1));
    while (auto m = ctl->receive(milliseconds(0)))
      if (auto* fb = std::get_if<EnvFeedback>(&m->message)) applied = !fb->demand_zeroed;
  }
  ctl->send(ForceDemand{{0, 1.0, 0}, {}, {}});
  const std::uint64_t silent_from = monotonic_ns();
  // Now silent. The first feedback with demand_zeroed must come within watchdog + one tick (+ scheduling).
  for (;;) {
    const EnvFeedback fb = expect_message<EnvFeedback>(*ctl);
    if (fb.demand_zeroed) break;
    ASSERT_LT(monotonic_ns() - silent_from, 500'000'000u) << "demand never zeroed";
  }
  const double waited_ms = static_cast<double>(monotonic_ns() - silent_from) * 1e-6;
  EXPECT_GE(waited_ms, 20.0);  // not before the watchdog (minus the last demand's own age)
}

TEST(SlaveServer, MalformedFrameClosesOnlyThatSession) {
  SlaveFixture slave;
  auto good = slave.join(Role::kController, Mode::kLockstep, "good");
  auto bad = slave.join(Role::kObserver, Mode::kRealtime, "bad");
  auto frame = encode(ForceDemand{}, {});
  frame[30] ^= 0xFF;  // corrupt the payload: bad CRC
  bad->send_raw(frame);
  EXPECT_THROW(
      {
        for (;;) bad->receive(milliseconds(2000));
      },
      NetworkError);
  for (int k = 0; k < 3; ++k) {
    good->send(ForceDemand{});
    EXPECT_NO_THROW(expect_message<EnvFeedback>(*good));
  }
}

TEST(SlaveServer, RefusesAnotherMajorVersionNamingBothVersions) {
  SlaveFixture slave;
  auto s = slave.connect();
  auto frame = encode(forcelink::make_hello(Role::kController, Mode::kLockstep, 0, "future"), {});
  frame[4] = 2;  // version 2.0
  frame[5] = 0;
  s->send_raw(frame);
  const Reject r = expect_message<Reject>(*s);
  EXPECT_EQ(r.code, RejectCode::kIncompatibleVersion);
  EXPECT_NE(r.reason.find("2.0"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find(to_string(ProtocolVersion{})), std::string::npos) << r.reason;
}

TEST(SlaveServer, RefusesADemandBeforeHello) {
  SlaveFixture slave;
  auto s = slave.connect();
  s->send(ForceDemand{});
  EXPECT_EQ(expect_message<Reject>(*s).code, RejectCode::kBadHandshake);
}

TEST(SlaveServer, ClampsAnOversizedDemand) {
  SlaveConfig config;
  config.max_demand = 1.0;
  auto& scalpel = config.environment.model.params<ScalpelSkinParams>();
  scalpel.free_damping_nspm = 0.0;
  scalpel.initial_position_m = {1.0, 0, 0};
  SlaveFixture slave(config);
  auto s = slave.join(Role::kController, Mode::kLockstep, "strong", nullptr, 1000.0);
  s->send(ForceDemand{{0, 0, 50.0}, {}, {}});
  const EnvFeedback fb = expect_message<EnvFeedback>(*s);
  // Clamped to 1 N on 0.05 kg for 1 ms: Δv = F·dt/m = 0.02 m/s (not 1 m/s).
  EXPECT_NEAR(fb.slave_velocity_mps[2], 1.0 * 0.001 / 0.05, 1e-12);
}

TEST(SlaveServer, IndependentSessionsRunManyLockstepControllersAtOnce) {
  SlaveConfig config;
  config.sessions = Sessions::kIndependent;
  SlaveFixture slave(config);
  auto a = slave.join(Role::kController, Mode::kLockstep, "a");
  auto b = slave.join(Role::kController, Mode::kLockstep, "b");
  a->send(ForceDemand{{0, 1.0, 0}, {}, {}});
  b->send(ForceDemand{{0, -1.0, 0}, {}, {}});
  EXPECT_GT(expect_message<EnvFeedback>(*a).slave_velocity_mps[1], 0.0);
  EXPECT_LT(expect_message<EnvFeedback>(*b).slave_velocity_mps[1], 0.0);
}

}  // namespace
}  // namespace forcelink::slave

namespace forcelink::slave {
namespace {

using forcelink::testing::closed_while_sending;
using forcelink::testing::demand_burst;
using forcelink::testing::expect_message;
using forcelink::testing::SlaveFixture;
using forcelink::testing::thread_count;
using forcelink::testing::threads_once;

TEST(SlaveServer, PipelinedLockstepDemandsAreEachAnsweredInOrder) {
  SlaveFixture slave;
  auto s = slave.join(Role::kController, Mode::kLockstep, "pipeliner");
  // Forty demands in one write (more than the server's answer queue holds): every one gets its answer.
  s->send_raw(demand_burst(1, 40));
  std::uint32_t previous_seq = 0;  // the Welcome's
  for (std::uint32_t k = 1; k <= 40; ++k) {
    FrameHeader h;
    const auto fb = expect_message<EnvFeedback>(*s, std::chrono::milliseconds(2000), &h);
    EXPECT_EQ(fb.echo_sequence, k);
    EXPECT_EQ(fb.slave_tick, k);
    EXPECT_EQ(h.sequence, previous_seq + 1) << "the server's frames are numbered as they go on the wire";
    previous_seq = h.sequence;
  }
}

TEST(SlaveServer, TheSharedSlavesLockstepControllerIsReadOnAThreadOfItsOwnAndItsObserversSeeIt) {
  // docs/LATENCY.md: the one controller of shared sessions is read and answered by a thread of its own,
  // which ends with it; its feedback still reaches the observers through the io thread.
  SlaveFixture slave;
  auto obs = slave.join(Role::kObserver, Mode::kRealtime, "viewer");
  const std::size_t before = thread_count();
  {
    auto ctl = slave.join(Role::kController, Mode::kLockstep, "replay");
    EXPECT_EQ(threads_once(before + 1), before + 1);  // it starts once the Hello has been read
    for (std::uint32_t k = 1; k <= 20; ++k) {
      ctl->send(ForceDemand{{0, 0.01 * k, 0}, {}, {}});
      EXPECT_EQ(expect_message<EnvFeedback>(*ctl).slave_tick, k);
    }
    // The real-time loop publishes nothing while a lockstep controller holds control: what the observer
    // gets now is the controller's steps.
    bool saw_a_step = false;
    for (int i = 0; i < 200 && !saw_a_step; ++i) {
      const EnvFeedback fb = expect_message<EnvFeedback>(*obs);
      saw_a_step = fb.echo_sequence != 0 && fb.slave_tick <= 20 && !fb.demand_zeroed;
    }
    EXPECT_TRUE(saw_a_step) << "the observer never saw a lockstep step";
    ctl->send(Bye{"done"});
  }
  // Its thread ends with it, and the next controller is served at once.
  EXPECT_EQ(threads_once(before), before);
  EXPECT_NO_THROW(slave.join(Role::kController, Mode::kLockstep, "next"));
}

TEST(SlaveServer, ALockstepControllerThatNeverReadsIsClosedAndFreesTheSlot) {
  // Its own thread blocks writing answers the peer does not take, and so stops reading: the io thread closes
  // it by the idle or the stall timeout (both idle_timeout_s), which also ends the thread.
  SlaveConfig config;
  config.idle_timeout_s = 1.0;
  SlaveFixture slave(config);
  auto stuck = slave.join(Role::kController, Mode::kLockstep, "stuck");
  stuck->set_receive_buffer(4096);
  std::uint32_t k = 1;
  EXPECT_TRUE(closed_while_sending([&] {
    stuck->send_raw(demand_burst(k, k + 63));
    k += 64;
  })) << "a lockstep controller that never reads was still connected after 10 s";
  EXPECT_NO_THROW(slave.join(Role::kController, Mode::kLockstep, "next"));
}

TEST(SlaveServer, TheIdleTimeoutCountsFromTheLastFrame) {
  SlaveConfig config;
  config.idle_timeout_s = 1.0;
  SlaveFixture slave(config);
  auto s = slave.join(Role::kObserver, Mode::kRealtime, "quiet");
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  s->send(Heartbeat{});
  const auto last = std::chrono::steady_clock::now();
  // Drain the stream until the Bye; it must come 1 s after the heartbeat, not on a coarse timer.
  for (;;) {
    auto m = s->receive(std::chrono::milliseconds(3000));
    ASSERT_TRUE(m.has_value());
    if (std::holds_alternative<Bye>(m->message)) break;
  }
  const double after = std::chrono::duration<double>(std::chrono::steady_clock::now() - last).count();
  EXPECT_GE(after, 0.99);
  EXPECT_LE(after, 1.10) << "closed late (before: up to a quarter of the timeout late)";
}

TEST(SlaveServer, AnObserverAskingForALowerRateIsToldItsOwnPeriod) {
  SlaveFixture slave;
  Welcome w;
  slave.join(Role::kObserver, Mode::kRealtime, "view", &w, 100.0);
  EXPECT_EQ(w.control_period_ns, 10'000'000u);  // every tenth tick of the 1 kHz loop
  Welcome tiny;
  slave.join(Role::kObserver, Mode::kRealtime, "rare", &tiny, 1e-300);  // no overflow to the full stream
  EXPECT_EQ(tiny.control_period_ns, 1'000'000ull * 1'000'000ull);
}

TEST(SlaveServer, ObserversPastTheCapGetRejectServerFull) {
  SlaveConfig config;
  config.max_observers = 2;
  SlaveFixture slave(config);
  auto a = slave.join(Role::kObserver, Mode::kRealtime, "a");
  auto b = slave.join(Role::kObserver, Mode::kRealtime, "b");
  auto c = slave.connect();
  c->send(make_hello(Role::kObserver, Mode::kRealtime, 0, "c"));
  const Reject r = expect_message<Reject>(*c);
  EXPECT_EQ(r.code, RejectCode::kServerFull);
  EXPECT_NE(r.reason.find("max_observers"), std::string::npos) << r.reason;
  EXPECT_NO_THROW(slave.join(Role::kController, Mode::kLockstep, "master"));  // control is never crowded out
}

TEST(SlaveServer, SaysWhichObstacleAndWhereToA13PeerAndLeavesItOutForA12One) {
  Manipulator3EnvParams arm;
  Obstacle ball;
  ball.shape = ObstacleShape::kSphere;
  ball.centre = Manipulator3Kinematics(arm.geometry).tip(arm.initial_joints);  // the tip starts inside it
  ball.radius_m = 0.03;
  Obstacle far = ball;
  far.centre = {-1, -1, -1};
  arm.obstacles = {far, ball};  // the first far away: the detail names the second
  SlaveFixture slave({}, std::make_unique<Manipulator3Environment>(arm));
  for (const std::uint8_t minor : {std::uint8_t{2}, std::uint8_t{3}, kVersionMinor}) {
    auto s = slave.connect();
    Hello hello = forcelink::make_hello(Role::kController, Mode::kLockstep, 1000, "minor");
    hello.version.minor = minor;
    s->send(hello);
    const Welcome w = expect_message<Welcome>(*s);
    EXPECT_EQ(w.version.minor, minor);
    s->set_peer_minor(minor);  // and the demands in that minor's layout
    s->send(ForceDemand{});
    FrameHeader h;
    const EnvFeedback fb = expect_message<EnvFeedback>(*s, milliseconds(2000), &h);
    ASSERT_TRUE(fb.in_contact);
    if (minor < 3) {
      EXPECT_EQ(h.payload_length, 101u);  // the 1.2 layout, byte for byte
      EXPECT_EQ(fb.contact_obstacle, kNoObstacle);
    } else {
      EXPECT_EQ(h.payload_length, minor < 4 ? 127u : 143u);  // 1.4 adds the two passivity energies
      EXPECT_EQ(fb.contact_obstacle, 1);
      const forcelink::Vec3 point = to_vec(fb.contact_point_m);
      EXPECT_LT((point - ball.centre).norm(), ball.radius_m) << "the contact point is inside the ball";
    }
    s->send(Bye{"done"});
  }
}

}  // namespace
}  // namespace forcelink::slave
