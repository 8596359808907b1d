// The deadband in lockstep and in process (docs/DATA_REDUCTION.md): a sweep is reproducible bit for bit, the
// default scalpel task loses at least 85 % of its frames each way at k = 10 %, and under a 100 ms round
// trip TDPA keeps the link's energy at or below zero at every tick with the deadband on, where the plain
// link's is reported; the ten operators' d and x at k = 10 % stay within 10 % of k = 0. About 6 s in all.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "analysis/report.hpp"
#include "analysis/study.hpp"
#include "common/config/loader.hpp"
#include "master/trial/master_config.hpp"
#include "slave/slave_config.hpp"
#include "support/error_of.hpp"  // expect_contains
#include "support/process_helpers.hpp"
#include "support/source_dir.hpp"

namespace forcelink::analysis {
namespace {

StudyConfig deadband_study() {
  static const struct Folder {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("forcelink_deadband_" + std::to_string(::getpid()));
    ~Folder() { std::filesystem::remove_all(path); }
  } folder;
  const std::filesystem::path& dir = folder.path;
  std::filesystem::create_directories(dir);
  const std::string src = forcelink::testing::source_file(".");
  std::ofstream(dir / "study.yaml")
      << "slave_config: " << src << "/configs/slave-scalpel.yaml\n"
      << "master_config: " << src << "/configs/master-scalpel.yaml\nrate_hz: 1000\noperators:\n"
      << "  - " << src << "/configs/operators/op01.yaml\n"
      << "conditions:\n"
      << "  - {name: k0, deadband_k: 0}\n"
      << "  - {name: k10, deadband_k: 0.1}\n"
      << "  - {name: d-k10, round_trip_ms: 100, deadband_k: 0.1}\n"
      << "  - {name: d-tdpa-k10, round_trip_ms: 100, passivity: tdpa, deadband_k: 0.1}\n";
  return config::load_file<StudyConfig>(dir / "study.yaml");
}

TEST(DeadbandStudy, ASweepIsReproducibleAndTenPercentSheds85PercentOfTheFramesEachWay) {
  const StudyConfig study = deadband_study();
  const auto first = run_study(study, {false, "", 2});
  EXPECT_EQ(to_json(first).dump(), to_json(run_study(study, {false, "", 1})).dump());
  std::printf("%s\n", study_tables(first).c_str());
  const LinkTraffic full = link_of(first[0]), sparse = link_of(first[1]);
  EXPECT_DOUBLE_EQ(full.demand_reduction(), 0.0);
  EXPECT_DOUBLE_EQ(full.feedback_reduction(), 0.0);
  EXPECT_GE(sparse.demand_reduction(), 0.85);
  EXPECT_GE(sparse.feedback_reduction(), 0.85);
  EXPECT_TRUE(first[1].trials[0].finished) << first[1].trials[0].ended_by;
}

TEST(DeadbandStudy, TenPercentKeepsTheTenOperatorsDAndXWithinTenPercentOfKZero) {
  // The shipped sweep's first and fourth conditions (configs/study/deadband.yaml, the shipped floors): the
  // ten operators' mean d and x at k = 10 % against k = 0, and the frames each way.
  StudyConfig study = config::load_file<StudyConfig>(forcelink::testing::source_file("configs/study/deadband.yaml"));
  std::erase_if(study.conditions, [](const StudyCondition& c) { return c.name != "k 0" && c.name != "k 10%"; });
  ASSERT_EQ(study.conditions.size(), 2u);
  ASSERT_EQ(study.operators.size(), 10u);
  const auto results = run_study(study, {false, "", 2});
  const TrialMetrics& full = results[0].average;
  const TrialMetrics& sparse = results[1].average;
  const LinkTraffic link = link_of(results[1]);
  std::printf("ten operators, k = 0: d %.3f mm, x %.3f mm; k = 10 %%: d %.3f mm, x %.3f mm; %.1f %% and %.1f %% "
              "fewer frames\n",
              full.mean_d_mm, full.mean_x_mm, sparse.mean_d_mm, sparse.mean_x_mm, 100 * link.demand_reduction(),
              100 * link.feedback_reduction());
  EXPECT_NEAR(sparse.mean_d_mm, full.mean_d_mm, 0.10 * full.mean_d_mm);
  EXPECT_NEAR(sparse.mean_x_mm, full.mean_x_mm, 0.10 * full.mean_x_mm);
  EXPECT_GE(link.demand_reduction(), 0.85);
  EXPECT_GE(link.feedback_reduction(), 0.85);
  EXPECT_EQ(results[1].finished, 10);
}

TEST(DeadbandStudy, UnderDelayTdpaKeepsTheLinksEnergyAtOrBelowZeroAtEveryTickWithTheDeadband) {
  const auto results = run_study(deadband_study(), {false, "", 2});
  const StudyTrial& plain = results[2].trials[0];
  const StudyTrial& tdpa = results[3].trials[0];
  std::printf("100 ms, k = 10 %%: the plain link created %.4f J at its peak (%.4f J at the end); with TDPA %.3g J "
              "(%.3g J)\n",
              plain.peak_created_j, plain.energy_created_j, tdpa.peak_created_j, tdpa.energy_created_j);
  EXPECT_LE(tdpa.peak_created_j, 1e-9);  // rounding only
  EXPECT_LE(tdpa.energy_created_j, 1e-9);
}

}  // namespace
}  // namespace forcelink::analysis

namespace forcelink {
namespace {
// A keep-alive not shorter than the watchdog: the master's watchdog waits that much longer with a deadband,
// so a hung slave would be found only after it, and a master's watchdog would trip on a live slave's silence.
TEST(DeadbandConfig, AKeepAliveNotShorterThanTheWatchdogIsRefusedOnEitherSide) {
  const std::string text = "watchdog_ms: 25\ndeadband: {k: 0.1, keepalive_ms: 30}\n";
  const std::string path = testing::temp_text("deadband_keepalive.yaml", text);
  const auto refusal = [&](auto load) {
    try {
      load();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string said =
      "deadband_keepalive.yaml:1: key 'deadband.keepalive_ms': must be shorter than watchdog_ms";
  const std::string m = refusal([&] { (void)config::load_file<master::MasterConfig>(path); });
  testing::expect_contains(m, said);
  const std::string s = refusal([&] { (void)config::load_file<slave::SlaveConfig>(path); });
  testing::expect_contains(s, said);
  const std::string fine = testing::temp_text("deadband_keepalive_fine.yaml",
                                              "watchdog_ms: 25\ndeadband: {k: 0.1, keepalive_ms: 10}\n");
  EXPECT_NO_THROW((void)config::load_file<master::MasterConfig>(fine));
}
}  // namespace
}  // namespace forcelink
