// forcelink-analyze reach (analysis/reach_metrics.hpp) on rows with known answers.
#include <gtest/gtest.h>

#include "analysis/reach_metrics.hpp"

using namespace forcelink;

namespace {
TaskConfig two_targets() {
  TaskConfig task;
  task.targets = {{Vec3(0.1, 0, 0)}, {Vec3(0.1, 0.1, 0)}};
  task.target_tolerance_m = 0.0105;  // off the rows' grid, so no row sits on a boundary
  task.target_dwell_s = 0.095;
  return task;
}

TrialRow at(double t, const Vec3& tip) {
  TrialRow r;
  r.t_s = t;
  r.slave_position_m = r.master_position_m = {tip.x(), tip.y(), tip.z()};
  r.engagement = 2;
  return r;
}
}  // namespace

TEST(ReachMetrics, TimesEachTargetFromItsDwellAndMeasuresThePath) {
  analysis::ReachAccumulator acc(two_targets(), std::nullopt);
  // 0–1 s along x to the first target, 0.2 s there; a brush past the second that does not stay (0.05 s);
  // then 0.15 s at it.
  for (int k = 0; k <= 100; ++k) acc.add(at(0.01 * k, Vec3(0.001 * k, 0, 0)));
  for (int k = 1; k <= 20; ++k) acc.add(at(1.0 + 0.01 * k, Vec3(0.1, 0, 0)));
  for (int k = 1; k <= 5; ++k) acc.add(at(1.2 + 0.01 * k, Vec3(0.1, 0.1, 0)));
  acc.add(at(1.26, Vec3(0.1, 0.05, 0)));
  for (int k = 1; k <= 15; ++k) acc.add(at(1.26 + 0.01 * k, Vec3(0.1, 0.1, 0)));
  const analysis::ReachMetrics m = acc.finish();
  ASSERT_EQ(m.targets.size(), 2u);
  // Within the tolerance from x = 0.09 (t = 0.90 s) on: reached after the dwell, at the next row.
  EXPECT_NEAR(m.targets[0].reached_s, 1.00, 1e-9);
  EXPECT_NEAR(m.targets[1].reached_s, 1.37, 1e-9);  // from 1.27 s, the second visit
  EXPECT_EQ(m.reached, 2u);
  EXPECT_NEAR(m.task_time_s, 1.37, 1e-9);
  EXPECT_NEAR(m.path_length_m, 0.1 + 0.1 + 0.05 + 0.05, 1e-9);
}

TEST(ReachMetrics, ATargetNeverReachedLeavesTheTaskUnfinished) {
  analysis::ReachAccumulator acc(two_targets(), std::nullopt);
  for (int k = 0; k <= 50; ++k) acc.add(at(0.01 * k, Vec3(0.1, 0, 0)));
  const analysis::ReachMetrics m = acc.finish();
  EXPECT_EQ(m.reached, 1u);
  EXPECT_EQ(m.targets[1].reached_s, -1.0);
  EXPECT_EQ(m.task_time_s, -1.0);
  EXPECT_TRUE(analysis::to_json(m).at("task_time_s").is_null());
}

TEST(ReachMetrics, JointRowsAreTurnedIntoTipsWithTheArmsKinematics) {
  const Manipulator3Kinematics kin;
  TaskConfig task;
  const Vec3 q(0.3, 1.2, 0.25);
  task.targets = {{kin.tip(q)}};
  task.target_dwell_s = 0.0;
  analysis::ReachAccumulator acc(task, kin);
  TrialRow r;
  r.slave_position_m = {q.x(), q.y(), q.z()};
  r.master_position_m = {q.x(), q.y(), q.z() + 0.01};  // the master's reach 1 cm longer
  r.engagement = 2;
  acc.add(r);
  const analysis::ReachMetrics m = acc.finish();
  EXPECT_EQ(m.reached, 1u);
  // 1 cm along link 3 is 1 cm at the tip, along the link's direction.
  EXPECT_NEAR(m.tip.tracking_max.norm(), 0.01, 1e-12);
}
