// The reach operators' plan (common/model/reach_plan.hpp): pace, reaching with a dwell, going over what
// blocks it, giving up. Driven by a tip that follows the reference exactly, or one held in place.
#include <gtest/gtest.h>

#include "common/model/reach_plan.hpp"
#include "support/loop_tick.hpp"

using namespace forcelink;

namespace {
using forcelink::testing::kDt;

TaskConfig task_of(std::initializer_list<Vec3> targets) {
  TaskConfig t;
  for (const Vec3& at : targets) t.targets.push_back({at});
  t.target_tolerance_m = 0.01;
  t.target_dwell_s = 0.2;
  return t;
}
}  // namespace

TEST(ReachPlan, AFreeTipReachesEachTargetAtThePaceAndDwells) {
  const TaskConfig task = task_of({{0.3, 0, 0.1}, {0.3, 0.3, 0.1}});
  ReachStyle style;
  style.speed_mps = 0.1;
  ReachPlan plan(task, style);
  Vec3 tip(0.0, 0.0, 0.1);
  double t = 0;
  while (!plan.done() && t < 20) tip = plan.update(tip, t, kDt), t += kDt;  // the tip is where it is told
  ASSERT_TRUE(plan.done());
  ASSERT_EQ(plan.reached_at().size(), 2u);
  // Each leg: (length − tolerance) at the pace, then the dwell; nothing blocks it, so no detour.
  const double leg = (0.3 - 0.01) / 0.1 + 0.2;
  EXPECT_NEAR(plan.reached_at()[0], leg, 0.002);
  EXPECT_NEAR(plan.reached_at()[1], 2 * leg, 0.004);
  EXPECT_EQ(plan.detours(), 0);
  EXPECT_EQ(plan.given_up(), 0u);
}

TEST(ReachPlan, ABlockedTipGoesBackUpAcrossAndDownToTheTarget) {
  const Vec3 target(0.3, 0.2, 0.1);
  ReachStyle style;
  ReachPlan plan(task_of({target}), style);
  const Vec3 stuck(0.3, 0.0, 0.1);  // something it cannot see holds the tip here
  double t = 0;
  for (; t < style.stall_s + 0.1; t += kDt) plan.update(stuck, t, kDt);
  EXPECT_EQ(plan.detours(), 1);
  // The first corner: back off from the target and up by the clearance.
  EXPECT_TRUE(plan.goal().isApprox(stuck + Vec3(0, -style.back_off_m, style.clearance_m)))
      << plan.goal().transpose();
  // Then the tip is free again: it passes the corner, the point above the target, and comes down to it.
  Vec3 tip = stuck;
  std::vector<Vec3> goals;
  while (!plan.done() && t < 20) {
    if (goals.empty() || !goals.back().isApprox(plan.goal())) goals.push_back(plan.goal());
    tip = plan.update(tip, t, kDt), t += kDt;
  }
  ASSERT_TRUE(plan.done());
  ASSERT_EQ(goals.size(), 3u);
  EXPECT_TRUE(goals[1].isApprox(target + Vec3(0, 0, style.clearance_m)));
  EXPECT_TRUE(goals[2].isApprox(target));
  EXPECT_EQ(plan.given_up(), 0u);
}

TEST(ReachPlan, ATipHeldForGoodGivesTheTargetUpAfterItsTriesAndGoesOn) {
  ReachStyle style;
  style.tries = 2;
  ReachPlan plan(task_of({{0.3, 0.2, 0.1}, {0.0, 0.0, 0.0}}), style);
  const Vec3 stuck(0.3, 0.0, 0.1);
  double t = 0;
  while (plan.next_target() == 0 && t < 20) plan.update(stuck, t, kDt), t += kDt;
  EXPECT_EQ(plan.detours(), 2);  // each try higher, none got anywhere
  ASSERT_EQ(plan.reached_at().size(), 1u);
  EXPECT_EQ(plan.reached_at()[0], -1.0);
  EXPECT_EQ(plan.given_up(), 1u);
  EXPECT_FALSE(plan.done());  // the next target is still to do
  EXPECT_NEAR(t, 3 * style.stall_s, 0.01);
}
