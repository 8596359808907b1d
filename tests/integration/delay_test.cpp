// The link under delay, in lockstep (common/trial/delay_line.hpp) with and without TDPA
// (docs/MODELS.md, "Passivity under delay"): the plain force-force link makes energy beyond some delay, and
// with TDPA on both sides the link's energy stays ≤ 0 at every delay and every seed of jitter. The trials are
// the default one (scripted operator, velocity-force, scalpel and skin), cut to 30 s, and seed 001's arms
// (the coupling closed at the slave, its whole link's ports).
#include <gtest/gtest.h>

#include <cstdio>

#include "common/config/loader.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "master/trial/master_config.hpp"
#include "master/trial/trial.hpp"
#include "slave/in_process_link.hpp"
#include "support/slave_fixture.hpp"
#include "support/slave_of_minor.hpp"
#include "support/source_dir.hpp"

namespace forcelink {
namespace {

struct Delayed {
  int round_trip_ms = 0;
  PassivityMode passivity = PassivityMode::kNone;
  int jitter_ticks = 0;
  int seed = 1;
  master::MappingKind mapping = master::MappingKind::kVelocityForce;
};

/// The trial of master config m against slave config s through the delay line d (at 1 kHz), over `over`
/// or in process, for at most 30 s; `master_ticks`: where to put the master's own passivity count.
master::TrialSummary run(master::MasterConfig m, slave::SlaveConfig s, const Delayed& d,
                         LockstepLink* over = nullptr, std::uint64_t* master_ticks = nullptr) {
  m.passivity = s.passivity = d.passivity;
  m.delay = {d.round_trip_ms / 2, d.round_trip_ms - d.round_trip_ms / 2, d.jitter_ticks, d.seed};
  slave::InProcessLink in_process(s, m.rate_hz);
  LockstepLink& link = over ? *over : in_process;
  const double dt = 1.0 / m.rate_hz;
  master::TrialParts parts = master::make_trial_parts(m, link.welcome(), dt);
  master::TrialOptions options;
  options.dt = dt;
  options.max_duration_s = 30.0;
  options.delay = m.delay;
  master::TrialSummary summary = master::run_lockstep(link, parts, options);
  if (master_ticks) *master_ticks = parts.controller.passivity_ticks();
  return summary;
}

/// The default trial (scripted operator, scalpel and skin) with d's mapping.
master::TrialSummary run(const Delayed& d, LockstepLink* over = nullptr) {
  master::MasterConfig m;
  m.mapping.kind = d.mapping;
  return run(m, slave::SlaveConfig{}, d, over);
}

/// Seed 001's arm pair (configs/master-arm1dof.yaml against configs/slave-arm1dof.yaml: the coupling
/// closed at the slave, the operator's torque step toward the wall for 2 s).
master::TrialSummary run_arms(const Delayed& d) {
  return run(config::load_file<master::MasterConfig>(testing::source_file("configs/master-arm1dof.yaml")),
             config::load_file<slave::SlaveConfig>(testing::source_file("configs/slave-arm1dof.yaml")), d);
}

TEST(Delay, ThePlainCouplingOfTheArmsMakesEnergyBeyondSomeDelay) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  double most = -1e9;
  for (const int rt : {0, 10, 20, 50, 100, 200, 500}) {
    const auto s = run_arms({rt});
    std::printf("arms plain, round trip %3d ms: created %+.6f J, %s\n", rt, s.energy.created(),
                s.ended_by.c_str());
    most = std::max(most, s.energy.created());
  }
  EXPECT_GT(most, 1e-4) << "no delay up to 500 ms made the plain coupling create energy";
}

TEST(Delay, WithTdpaTheArmsLinkEnergyStaysAtOrBelowZeroAtEveryDelayAndSeed) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  for (const int rt : {0, 10, 20, 50, 100, 200, 500}) {
    const auto s = run_arms({rt, PassivityMode::kTdpa});
    std::printf("arms TDPA, round trip %3d ms: created %+.6f J%s, %s\n", rt, s.energy.created(),
                s.passivity_text().c_str(), s.ended_by.c_str());
    EXPECT_LE(s.energy.created(), 1e-9) << rt << " ms";
  }
  for (const int seed : {1, 2, 3, 4, 5})
    EXPECT_LE(run_arms({100, PassivityMode::kTdpa, 40, seed}).energy.created(), 1e-9) << "seed " << seed;
}

TEST(Delay, TheSummaryCountsTheTicksBothTdpaControllersDamped) {
  // Velocity-force at a 200 ms round trip with TDPA, in process: the slave's forward controller damps F_s
  // on ticks of its own (issue 38 found 698 at the master against 36 338 at the slave), so the summary's
  // "TDPA damped N ticks" must exceed the master's count alone and say where the rest were.
  master::MasterConfig m;
  m.mapping.kind = master::MappingKind::kVelocityForce;
  std::uint64_t at_master = 0;
  const std::string line = run(m, slave::SlaveConfig{}, {200, PassivityMode::kTdpa}, nullptr, &at_master).line();
  const auto at = line.find("TDPA damped ");
  ASSERT_NE(at, std::string::npos) << line;
  const std::uint64_t total = std::stoull(line.substr(at + 12));
  std::printf("%s\nthe master's controller alone: %llu ticks\n", line.c_str(),
              static_cast<unsigned long long>(at_master));
  EXPECT_GT(total, at_master) << line;
  EXPECT_NE(line.find("at the slave"), std::string::npos) << line;
}

TEST(Delay, ThePlainForceForceLinkMakesEnergyBeyondSomeDelay) {
  double most = -1e9;
  int at = -1;
  for (const int rt : {0, 20, 50, 100, 200, 500}) {
    const auto s = run({rt});
    std::printf("plain, round trip %3d ms: created %+.4f J, %s\n", rt, s.energy.created(),
                s.ended_by.c_str());
    if (s.energy.created() > most) most = s.energy.created(), at = rt;
  }
  EXPECT_GT(most, 1e-3) << "no delay up to 500 ms made the plain link create energy (largest at " << at
                        << " ms)";
}

TEST(Delay, WithTdpaTheLinksEnergyStaysAtOrBelowZeroAtEveryDelay) {
  for (const int rt : {0, 10, 20, 50, 100, 200, 500}) {
    const auto s = run({rt, PassivityMode::kTdpa});
    std::printf("TDPA, round trip %3d ms: created %+.6f J%s, %s\n", rt, s.energy.created(),
                s.passivity_text().c_str(), s.ended_by.c_str());
    EXPECT_LE(s.energy.created(), 1e-9) << rt << " ms";
  }
}

TEST(Delay, WithTdpaTheLinksEnergyStaysAtOrBelowZeroForEverySeedOfJitter) {
  for (const int seed : {1, 2, 3, 4, 5}) {
    const auto s = run({100, PassivityMode::kTdpa, 40, seed});
    EXPECT_LE(s.energy.created(), 1e-9) << "seed " << seed;
  }
}

TEST(Delay, ADelayedTrialReplaysBitForBitOverTcpAndInProcess) {
  forcelink::testing::SlaveFixture slave;  // the default slave, as in process
  master::TcpLockstepLink tcp(slave.endpoint(), 1000.0, "delay test");
  const auto a = run({60, PassivityMode::kNone, 7, 3}, &tcp), b = run({60, PassivityMode::kNone, 7, 3});
  EXPECT_EQ(a.ticks, b.ticks);
  EXPECT_EQ(a.energy.created(), b.energy.created());
}

TEST(Delay, BothSidesMustAgreeOnPassivityAndTheCouplingNeedsClosingAtTheSlave) {
  master::MasterConfig m;
  m.passivity = PassivityMode::kTdpa;
  slave::InProcessLink plain(slave::SlaveConfig{}, 1000.0);
  EXPECT_THROW(master::check_passivity_agrees(m, plain.welcome()), ConfigError);
  slave::SlaveConfig s;
  s.passivity = PassivityMode::kTdpa;
  slave::InProcessLink tdpa(s, 1000.0);
  EXPECT_NO_THROW(master::check_passivity_agrees(m, tdpa.welcome()));
  EXPECT_THROW(master::check_passivity_agrees(master::MasterConfig{}, tdpa.welcome()), ConfigError);
  m.mapping.kind = master::MappingKind::kCoupling;
  EXPECT_THROW(master::check_passivity_agrees(m, tdpa.welcome()), ConfigError);  // closed at the master
  s.coupling.at_slave = true;
  slave::InProcessLink closing(s, 1000.0);
  EXPECT_NO_THROW(master::check_passivity_agrees(m, closing.welcome()));
}

}  // namespace
}  // namespace forcelink

namespace forcelink {
namespace {

TEST(Delay, A14MasterSpeaks13ToA13SlaveAndA13MasterIsAnsweredIn13) {
  {  // this master, an older slave: 72-byte demands, no energies expected
    testing::SlaveOfMinor old(3);
    master::TcpLockstepLink link(old.endpoint(), 1000.0, "new master");
    EXPECT_EQ(link.welcome().version.minor, 3);
    for (int i = 0; i < 3; ++i) link.exchange(protocol::ForceDemand{{1, 0, 0}, {}, {}, 0.5}, 0);
    link.close("done");
    EXPECT_EQ(old.demand_lengths, (std::vector<std::uint32_t>{72, 72, 72}));
  }
  // An older master, this slave: the 1.3 feedback, 101 bytes, no energy bit.
  forcelink::testing::SlaveFixture slave;
  auto s = slave.connect();
  protocol::Hello hello =
      make_hello(protocol::Role::kController, protocol::Mode::kLockstep, 1000, "old master");
  hello.version.minor = 3;
  s->send(hello);
  s->set_peer_minor(3);
  ASSERT_TRUE(s->receive(std::chrono::seconds(2)));
  s->send(protocol::ForceDemand{});
  const auto fb = s->receive(std::chrono::seconds(2));
  ASSERT_TRUE(fb);
  EXPECT_EQ(fb->header.payload_length, 101u);
}

}  // namespace
}  // namespace forcelink

namespace forcelink {
namespace {

TEST(Delay, ATdpaSlaveRefusesAControllerTooOldToSendItsEnergy) {
  slave::SlaveConfig s;
  s.passivity = PassivityMode::kTdpa;
  forcelink::testing::SlaveFixture slave(s);
  auto old = slave.connect();
  protocol::Hello hello = make_hello(protocol::Role::kController, protocol::Mode::kRealtime, 0, "1.3 master");
  hello.version.minor = 3;
  old->send(hello);
  const auto reply = old->receive(std::chrono::seconds(2));
  ASSERT_TRUE(reply);
  const auto* reject = std::get_if<protocol::Reject>(&reply->message);
  ASSERT_NE(reject, nullptr);
  EXPECT_EQ(reject->code, protocol::RejectCode::kUnsupported);
  EXPECT_NE(reject->reason.find("1.4"), std::string::npos) << reject->reason;
  // An observer of 1.3 is still welcome: it sends no demands.
  auto observer = slave.connect();
  hello.role = protocol::Role::kObserver;
  observer->send(hello);
  const auto welcome = observer->receive(std::chrono::seconds(2));
  ASSERT_TRUE(welcome);
  EXPECT_TRUE(std::holds_alternative<protocol::Welcome>(welcome->message));
}

}  // namespace
}  // namespace forcelink
