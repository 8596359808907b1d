// The whole master against the whole slave in lockstep: over real loopback TCP and in process.
#include <gtest/gtest.h>

#include "analysis/metrics.hpp"
#include "common/trial/vector_sink.hpp"
#include "master/master_config.hpp"
#include "master/tcp_lockstep_link.hpp"
#include "master/trial.hpp"
#include "slave/in_process_link.hpp"
#include "support/slave_fixture.hpp"

namespace forcelink {
namespace {

using master::MasterConfig;

struct Trial {
  master::TrialSummary summary;
  std::vector<TrialRow> rows;
};

Trial run(LockstepLink& link, const MasterConfig& config) {
  const double dt = 1.0 / config.rate_hz;
  master::TrialParts parts = master::make_trial_parts(config, link.welcome(), dt);
  VectorSink sink;
  master::TrialOptions options;
  options.dt = dt;
  options.max_duration_s = 120.0;
  options.sink = &sink;
  Trial t;
  t.summary = master::run_lockstep(link, parts, options);
  t.rows = std::move(sink.rows);
  return t;
}

Trial run_over_tcp(testing::SlaveFixture& slave, const MasterConfig& config) {
  master::TcpLockstepLink link(slave.endpoint(), config.rate_hz, "test");
  return run(link, config);
}

TEST(ClosedLoop, ScriptedOperatorCompletesTheThreeRoundTaskOverTcpWithVelocityForce) {
  testing::SlaveFixture slave;  // default slave: scalpel/skin, B = 2
  const MasterConfig config;    // default master: scripted operator, velocity-force
  ASSERT_EQ(config.mapping.kind, master::MappingKind::kVelocityForce);
  const Trial t = run_over_tcp(slave, config);
  EXPECT_EQ(t.summary.ended_by, "task finished");
  EXPECT_TRUE(t.summary.task_finished());
  const auto m = analysis::compute_metrics(t.rows, master::load_task(config));
  EXPECT_TRUE(m.touched_skin);
  // Three rounds of a 0.4 m path at a 3 cm/s pace take at least 40 s; a run that "finished" sooner skipped
  // it.
  EXPECT_GT(m.time_s, 3 * 0.4 / 0.03);
  EXPECT_LT(m.mean_d_mm, 30.0);  // on average inside the red zone
}

TEST(ClosedLoop, ARunIsReproducibleBitForBitFromTheSameSeed) {
  testing::SlaveFixture slave;
  MasterConfig config;
  config.rate_hz = 500.0;  // the paper's rate
  const Trial a = run_over_tcp(slave, config);
  const Trial b = run_over_tcp(slave, config);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i)
    ASSERT_TRUE(same_physics(a.rows[i], b.rows[i])) << "row " << i;
}

TEST(ClosedLoop, InProcessLinkGivesTheSameNumbersAsTcp) {
  testing::SlaveFixture slave;
  const MasterConfig config;
  const Trial tcp = run_over_tcp(slave, config);
  slave::InProcessLink link(slave::SlaveConfig{}, config.rate_hz);
  const Trial mem = run(link, config);
  ASSERT_EQ(tcp.rows.size(), mem.rows.size());
  for (std::size_t i = 0; i < tcp.rows.size(); ++i)
    ASSERT_TRUE(same_physics(tcp.rows[i], mem.rows[i])) << "row " << i;
}

TEST(ClosedLoop, PositionForceRunsTheSameTaskToItsEnd) {
  testing::SlaveFixture slave;
  MasterConfig config;
  config.mapping.kind = master::MappingKind::kPositionForce;
  const Trial t = run_over_tcp(slave, config);
  // Whether the operator finishes is the study's finding, not a requirement; the run must end cleanly.
  EXPECT_TRUE(t.summary.ended_by == "task finished" || t.summary.ended_by == "time limit")
      << t.summary.ended_by;
  EXPECT_EQ(t.rows.size(), t.summary.ticks);
}

}  // namespace
}  // namespace forcelink
