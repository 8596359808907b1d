// forcelink-analyze coupling's measures on rows whose answers are known.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/coupling_metrics.hpp"

using namespace forcelink;

TEST(CouplingMetrics, TrackingContactAndEffortOfKnownRows) {
  analysis::CouplingAccumulator acc;
  // Four rows 1 ms apart: errors on x of +0.1, −0.1, +0.3, −0.3 (rms √0.05), on z of 0.02 throughout;
  // the last two in contact with |F_e| = 5 and 13 (3-4-0 and 5-12-0).
  const double ex[4] = {0.1, -0.1, 0.3, -0.3};
  const double fe[4][3] = {{0, 0, 0}, {0, 0, 0}, {3, 4, 0}, {5, 12, 0}};
  for (int k = 0; k < 4; ++k) {
    TrialRow r;
    r.t_s = 0.5 + 0.001 * k;
    r.master_position_m = {1.0 + ex[k], 2.0, 0.30};
    r.slave_position_m = {1.0, 2.0, 0.28};
    r.env_force_n = {fe[k][0], fe[k][1], fe[k][2]};
    r.contact = k >= 2;
    r.engagement = 2;
    acc.add(r);
  }
  TrialRow aligning;  // not engaged: far apart, not counted in the tracking
  aligning.t_s = 0.503;
  aligning.master_position_m = {9, 9, 9};
  acc.add(aligning);
  const analysis::CouplingMetrics m = acc.finish();
  EXPECT_EQ(m.rows, 5u);
  EXPECT_EQ(m.engaged_share, 0.8);
  EXPECT_NEAR(m.duration_s, 0.003, 1e-12);
  EXPECT_NEAR(m.tracking_rms.x(), std::sqrt(0.05), 1e-12);
  EXPECT_EQ(m.tracking_rms.y(), 0.0);
  EXPECT_NEAR(m.tracking_rms.z(), 0.02, 1e-12);
  EXPECT_NEAR(m.tracking_max.x(), 0.3, 1e-12);
  EXPECT_EQ(m.contact_share, 0.4);
  EXPECT_NEAR(m.first_contact_s, 0.502, 1e-12);
  EXPECT_EQ(m.peak_env_effort, 13.0);
  EXPECT_EQ(m.mean_env_effort_in_contact, 9.0);
  EXPECT_EQ(analysis::to_json(m).at("first_contact_s"), 0.502);
}

TEST(CouplingMetrics, ARecordingWithoutContactSaysSo) {
  analysis::CouplingAccumulator acc;
  acc.add(TrialRow{});
  const auto m = acc.finish();
  EXPECT_EQ(m.first_contact_s, -1.0);
  EXPECT_TRUE(analysis::to_json(m).at("first_contact_s").is_null());
  EXPECT_EQ(analysis::CouplingAccumulator{}.finish().rows, 0u);
}
