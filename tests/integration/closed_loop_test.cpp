// The whole master against the whole slave in lockstep: over real loopback TCP and in process.
#include <gtest/gtest.h>

#include "analysis/metrics.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "master/trial/master_config.hpp"
#include "master/trial/trial.hpp"
#include "slave/in_process_link.hpp"
#include "slave/scalpel_skin.hpp"
#include "slave/slave_config.hpp"
#include "support/lockstep_rows.hpp"
#include "support/slave_fixture.hpp"

namespace forcelink {
namespace {

using master::MasterConfig;

using Trial = testing::LockstepTrial;

Trial run(LockstepLink& link, const MasterConfig& config) { return testing::lockstep_trial(link, config, 120.0); }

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

// docs/MODELS.md, "The impulse budget of velocity-force": integrated over the trial, the slave's equation
// along the skin's normal gives ∫(−F_e,x)dt = m·Δv + B·Δx − ∫F_s,x dt; with F_s = c·v̂_m the demand's impulse
// is c times the handle's net travel. So whatever the operator does, k_e·∫depth dt is at most
// c·(the workspace's side) + B·|Δx| + m·|Δv|: velocity-force cannot hold the scalpel deep for long.
TEST(ClosedLoop, VelocityForcePushesIntoTheSkinOnlyAsLongAsTheHandlesTravelAllows) {
  const MasterConfig config;
  ASSERT_EQ(config.mapping.kind, master::MappingKind::kVelocityForce);
  const slave::SlaveConfig slave_config;
  const auto& p = slave_config.environment.model.params<slave::ScalpelSkinParams>();
  slave::InProcessLink link(slave_config, config.rate_hz);
  const Trial t = run(link, config);
  ASSERT_GT(t.rows.size(), 1000u);
  double skin = 0, demand = 0, depth_time = 0;
  for (std::size_t i = 1; i < t.rows.size(); ++i) {
    const double dt = t.rows[i].t_s - t.rows[i - 1].t_s;
    skin += -t.rows[i].env_force_n[0] * dt;
    demand += t.rows[i - 1].demand_n[0] * dt;  // a tick's demand acts over the step that follows it
    if (t.rows[i].contact) depth_time += -t.rows[i].slave_position_m[0] * dt;
  }
  const TrialRow &first = t.rows.front(), &last = t.rows.back();
  const double dx = last.slave_position_m[0] - first.slave_position_m[0];
  const double dv = last.slave_velocity_mps[0] - first.slave_velocity_mps[0];
  const double dp = last.master_position_m[0] - first.master_position_m[0];
  ASSERT_GT(skin, 0.05) << "the operator never pressed into the skin: nothing is tested";
  EXPECT_NEAR(skin, p.mass_kg * dv + p.free_damping_nspm * dx - demand, 0.02 * skin);
  // ∫c·v̂ dt is c·Δp up to the estimate's lag times its change (5 ms × a few cm/s).
  EXPECT_NEAR(demand, config.mapping.damping_nspm * dp, 0.01);
  const double budget = config.mapping.damping_nspm * 2 * config.device.workspace_half_m +
                        p.free_damping_nspm * std::fabs(dx) + p.mass_kg * std::fabs(dv) +
                        p.skin_damping_nspm * std::max(0.0, -last.slave_position_m[0]);
  EXPECT_LE(p.skin_stiffness_npm * depth_time, budget);
}

}  // namespace
}  // namespace forcelink
