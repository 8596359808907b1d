#include "analysis/metrics.hpp"

#include <gtest/gtest.h>

#include <random>

namespace forcelink::analysis {
namespace {

// A 0.1 m square: corners (0,0), (0.1,0), (0.1,0.1), (0,0.1); desired depth 3 mm; threshold 0.03 m.
TaskConfig square() {
  TaskConfig t;
  t.path_m = {{0, 0}, {0.1, 0}, {0.1, 0.1}, {0, 0.1}};
  t.desired_depth_m = 0.003;
  t.error_threshold_m = 0.03;
  return t;
}

TrialRow row(double t, double u2, double u3, double u1 = -0.003, bool contact = true) {
  TrialRow r;
  r.t_s = t;
  r.slave_position_m = {u1, u2, u3};
  r.contact = contact ? 1 : 0;
  return r;
}

TEST(Metrics, PointsOnEachSideOfTheSquareHaveZeroDistance) {
  const auto m =
      compute_metrics({row(0, 0.05, 0), row(1, 0.1, 0.05), row(2, 0.05, 0.1), row(3, 0, 0.05)}, square());
  EXPECT_NEAR(m.mean_d_mm, 0.0, 1e-12);
  EXPECT_NEAR(m.mean_x_mm, 0.0, 1e-12);  // all at the desired depth
  EXPECT_EQ(m.errors, 0);
  EXPECT_DOUBLE_EQ(m.time_s, 3.0);
  EXPECT_EQ(m.samples, 4u);
}

TEST(Metrics, MeanAndStdOfDistanceAndDepthAreComputedByHand) {
  // d = 10 mm (10 mm inside the bottom side) and d = 30 mm (30 mm inside the left side... nearest is 30 mm):
  //   mean d = 20 mm, population std = 10 mm.
  // depth 5 mm and 1 mm against the desired 3 mm: x = 2 mm both, mean 2, std 0.
  const auto m = compute_metrics({row(0, 0.05, 0.01, -0.005), row(1, 0.03, 0.05, -0.001)}, square());
  EXPECT_NEAR(m.mean_d_mm, 20.0, 1e-9);
  EXPECT_NEAR(m.std_d_mm, 10.0, 1e-9);
  EXPECT_NEAR(m.mean_x_mm, 2.0, 1e-9);
  EXPECT_NEAR(m.std_x_mm, 0.0, 1e-6);
}

TEST(Metrics, DepthErrorCountsAScalpelAboveTheSurface) {
  // 2 mm above the skin with 3 mm desired below it: x = 5 mm.
  const auto m = compute_metrics({row(0, 0.05, 0, -0.003), row(1, 0.05, 0, 0.002, false)}, square());
  EXPECT_NEAR(m.mean_x_mm, (0.0 + 5.0) / 2, 1e-9);
}

TEST(Metrics, SaysHowMuchOfTheTrialWasInTheSkinAndWhereTheDepthErrorAccrued) {
  // After the first contact: in the skin at 4 mm (x = 1 mm) and at 3 mm (x = 0), then 2 mm above it twice
  // (x = 5 mm each): half the rows in the skin, x 0.5 mm there and 5 mm above, 1 of the 11 mm of x inside.
  const auto m = compute_metrics({row(0, 0.05, 0, -0.004), row(1, 0.05, 0, -0.003),
                                  row(2, 0.05, 0, 0.002, false), row(3, 0.05, 0, 0.002, false)},
                                 square());
  EXPECT_DOUBLE_EQ(m.in_skin_share, 0.5);
  EXPECT_NEAR(m.mean_x_in_skin_mm, 0.5, 1e-9);
  EXPECT_NEAR(m.mean_x_above_mm, 5.0, 1e-9);
  EXPECT_NEAR(m.x_in_skin_share, 1.0 / 11.0, 1e-9);
  // Rows before the first contact are not the trial's.
  const auto late = compute_metrics({row(0, 0.05, 0, 0.01, false), row(1, 0.05, 0, -0.003)}, square());
  EXPECT_DOUBLE_EQ(late.in_skin_share, 1.0);
}

TEST(Metrics, AnExcursionCountsOnceHoweverLong) {
  // Outside the square at 40 mm from the bottom side for three samples: one error.
  const auto m = compute_metrics(
      {row(0, 0.05, 0), row(1, 0.05, -0.04), row(2, 0.05, -0.045), row(3, 0.05, -0.04), row(4, 0.05, 0)},
      square());
  EXPECT_EQ(m.errors, 1);
  ASSERT_EQ(m.error_peaks_s.size(), 1u);
  EXPECT_EQ(m.error_peaks_s[0], 2.0);  // the time of the excursion's highest point
}

TEST(Metrics, TwoSeparateCrossingsAreTwoErrors) {
  const auto m = compute_metrics({row(0, 0.05, 0), row(1, 0.05, -0.035), row(2, 0.05, -0.01),
                                  row(3, 0.05, -0.031), row(4, 0.05, -0.031)},
                                 square());
  EXPECT_EQ(m.errors, 2);  // the second excursion is still open at the end and counts too
  EXPECT_EQ(m.error_peaks_s.size(), 2u);
}

TEST(Metrics, ARunThatNeverTouchesTheSkinHasNothingToMeasure) {
  const auto m = compute_metrics({row(0, 0.05, 0, 0.01, false), row(1, 0.05, 0, 0.01, false)}, square());
  EXPECT_FALSE(m.touched_skin);
  EXPECT_EQ(m.samples, 0u);
  EXPECT_EQ(m.time_s, 0.0);
}

TEST(Metrics, MeasuresStartAtTheFirstContact) {
  const auto m = compute_metrics({row(0, 0.5, 0.5, 0.01, false), row(2, 0.05, 0), row(5, 0.05, 0)}, square());
  EXPECT_DOUBLE_EQ(m.first_contact_s, 2.0);
  EXPECT_DOUBLE_EQ(m.time_s, 3.0);
  EXPECT_NEAR(m.mean_d_mm, 0.0, 1e-12);  // the far-away sample before contact is not counted
}

TEST(Distance, Eq10MatchesAVectorComputationOnRandomPoints) {
  std::mt19937 rng(42);  // seeded: a failure reproduces
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 1000; ++i) {
    const Vec2 a(u(rng), u(rng)), b(u(rng), u(rng)), p(u(rng), u(rng));
    // |cross(b − a, p − a)| / |b − a|: the perpendicular distance to the infinite line.
    const Vec2 ab = b - a, ap = p - a;
    const double expected = std::fabs(ab.x() * ap.y() - ab.y() * ap.x()) / ab.norm();
    ASSERT_NEAR(distance_to_line(p, a, b), expected, 1e-12) << "point " << i << " (seed 42)";
  }
}

TEST(Distance, SegmentDistanceBeyondAnEndIsTheDistanceToThatEnd) {
  const Vec2 a(0, 0), b(1, 0);
  EXPECT_DOUBLE_EQ(distance_to_segment({2, 0}, a, b), 1.0);
  EXPECT_DOUBLE_EQ(distance_to_segment({-3, 4}, a, b), 5.0);
  EXPECT_DOUBLE_EQ(distance_to_segment({0.5, 2}, a, b), 2.0);
  EXPECT_DOUBLE_EQ(distance_to_line({2, 1}, a, b), 1.0);  // the infinite line ignores the end
}

TEST(Distance, InfiniteLinesUnderestimateBeyondACorner) {
  // Diagonally outside corner (0.1, 0.1) by 3 cm in both axes: segments give 3·√2 cm; eq. 10's lines give 3
  // cm.
  const TaskConfig t = square();
  EXPECT_NEAR(distance_to_path({0.13, 0.13}, t.path_m, true), 0.03 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(distance_to_path({0.13, 0.13}, t.path_m, false), 0.03, 1e-12);
}

}  // namespace
}  // namespace forcelink::analysis
