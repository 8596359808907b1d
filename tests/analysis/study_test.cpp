#include "analysis/study.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "analysis/report.hpp"
#include "common/config/loader.hpp"
#include "support/process_helpers.hpp"
#include "support/source_dir.hpp"

namespace forcelink::analysis {
namespace {

/// Two operators, one round of a small path, three conditions (the last through a delayed link with TDPA):
/// a short study.
StudyConfig short_study() {
  // The files are read while the study runs; the folder goes when the test program ends.
  static const struct Folder {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("forcelink_study_" + std::to_string(::getpid()));
    ~Folder() { std::filesystem::remove_all(path); }
  } folder;
  const std::filesystem::path& dir = folder.path;
  std::filesystem::create_directories(dir);
  const std::string src = forcelink::testing::source_file(".");
  std::ofstream(dir / "task.yaml")
      << "path_m: [[-0.02, -0.01], [0.02, -0.01], [0.02, 0.01], [-0.02, 0.01]]\nrounds: 1\n";
  std::ofstream(dir / "master.yaml") << "task_file: task.yaml\n";
  std::ofstream(dir / "study.yaml") << "slave_config: " << src << "/configs/slave-scalpel.yaml\n"
                                    << "master_config: master.yaml\nrate_hz: 500\noperators:\n"
                                    << "  - " << src << "/configs/operators/op01.yaml\n"
                                    << "  - " << src << "/configs/operators/op02.yaml\n"
                                    << "conditions:\n"
                                    << "  - {name: vf-B2, mapping: velocity_force, free_damping_nspm: 2}\n"
                                    << "  - {name: pf-B2, mapping: position_force, free_damping_nspm: 2}\n"
                                    << "  - {name: vf-100ms, mapping: velocity_force, round_trip_ms: 100, "
                                       "jitter_ms: 10, passivity: tdpa}\n";
  return config::load_file<StudyConfig>(dir / "study.yaml");
}

TEST(Study, InProcessAndOverTcpProduceTheSameJson) {
  const StudyConfig study = short_study();
  const auto in_process = to_json(run_study(study, {false, "", 2}));
  const auto over_tcp =
      to_json(run_study(study, {true, forcelink::testing::binary("slave/forcelink-slave"), 2}));
  EXPECT_EQ(in_process.dump(), over_tcp.dump());
  ASSERT_EQ(in_process["conditions"].size(), 3u);
  EXPECT_EQ(in_process["conditions"][0]["trials"].size(), 2u);
  EXPECT_EQ(in_process["conditions"][0]["trials"][0]["operator"], "op01");
}

TEST(Study, AveragesAreTheMeansOfTheTrials) {
  const auto results = run_study(short_study(), {false, "", 1});
  const auto& c = results[0];
  ASSERT_EQ(c.trials.size(), 2u);
  EXPECT_DOUBLE_EQ(c.average.mean_d_mm, (c.trials[0].metrics.mean_d_mm + c.trials[1].metrics.mean_d_mm) / 2);
  EXPECT_DOUBLE_EQ(c.average.time_s, (c.trials[0].metrics.time_s + c.trials[1].metrics.time_s) / 2);
}

TEST(Study, PrintsThePapersValueAndTheRatioBesideEachMeasureWhenTheStudyNamesThem) {
  ConditionResult c;
  c.condition.name = "vf-B2";
  c.condition.paper = {"seed 000, Table 3", 10.0, 20.0, 8.0, 4.0, 40.0, 2.0};
  c.average.mean_d_mm = 5.0;
  c.average.time_s = 60.0;
  c.average.in_skin_share = 0.25;
  ConditionResult without;
  without.condition.name = "pf-B2";
  const auto j = to_json(std::vector<ConditionResult>{c, without});
  const auto& paper = j["conditions"][0]["paper"];
  EXPECT_EQ(paper["source"], "seed 000, Table 3");
  EXPECT_DOUBLE_EQ(paper["mean_d_mm"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(paper["mean_d_mm_ratio"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(paper["time_s_ratio"].get<double>(), 1.5);
  EXPECT_TRUE(j["conditions"][1]["paper"].is_null());
  EXPECT_DOUBLE_EQ(j["conditions"][0]["average"]["in_skin_share"].get<double>(), 0.25);
  const std::string tables = study_tables({c, without});
  EXPECT_NE(tables.find("5.00 (paper  10.00, x0.50)"), std::string::npos) << tables;
  EXPECT_NE(tables.find("in skin (%)"), std::string::npos);
}

TEST(Study, ResultsDoNotDependOnTheNumberOfThreads) {
  const StudyConfig study = short_study();
  EXPECT_EQ(to_json(run_study(study, {false, "", 1})).dump(),
            to_json(run_study(study, {false, "", 4})).dump());
}

TEST(Study, ADelayedConditionReportsItsLinkAndTdpaKeepsItsEnergyAtOrBelowZero) {
  const auto results = run_study(short_study(), {false, "", 2});
  const auto j = to_json(results);
  EXPECT_EQ(j["conditions"][2]["round_trip_ms"], 100.0);
  EXPECT_EQ(j["conditions"][2]["passivity"], "tdpa");
  for (const auto& t : results[2].trials) EXPECT_LE(t.energy_created_j, 1e-9) << t.operator_name;
  EXPECT_NE(study_tables(results).find("The link under delay"), std::string::npos);
}

TEST(Study, TheShippedDelayStudyHasItsTwentyEightConditions) {
  const auto study =
      config::load_file<StudyConfig>(forcelink::testing::source_file("configs/study/delay.yaml"));
  ASSERT_EQ(study.conditions.size(), 28u);  // 7 round trips × {plain, TDPA} × {VF, PF}
  EXPECT_EQ(study.operators.size(), 10u);
  const auto d = study.conditions[6].delay(study.rate_hz);  // VF 500 ms at 500 Hz: 250 ticks, half each way
  EXPECT_EQ(d.forward_ticks + d.backward_ticks, 250);
  EXPECT_EQ(study.conditions[13].passivity, PassivityMode::kTdpa);
}

TEST(Study, TheArmsStudyRunsTheMastersOwnDeviceOncePerConditionAndReportsItsTracking) {
  const auto study =
      config::load_file<StudyConfig>(forcelink::testing::source_file("configs/study/delay-arms.yaml"));
  ASSERT_EQ(study.conditions.size(), 14u);  // 7 round trips × {plain, TDPA}
  EXPECT_TRUE(study.operators.empty());
  const auto results = run_study(study, {false, "", 2});
  for (const auto& c : results) {
    ASSERT_EQ(c.trials.size(), 1u) << c.condition.name;
    EXPECT_EQ(c.trials[0].operator_name, "arm1dof");
    EXPECT_GT(c.trials[0].coupling.engaged_share, 0.5) << c.condition.name;
    if (c.condition.passivity == PassivityMode::kTdpa) {
      EXPECT_LE(c.trials[0].energy_created_j, 1e-9) << c.condition.name;
    }
  }
  EXPECT_LT(results[0].trials[0].coupling.tracking_max.x(), 0.2);  // no delay: the slave follows
  const std::string tables = study_tables(results);
  EXPECT_NE(tables.find("The arms under delay"), std::string::npos);
  EXPECT_EQ(tables.find("Table 1 analogue"), std::string::npos);  // seed 000's tables are the scalpel's
  EXPECT_TRUE(to_json(results)["conditions"][0]["trials"][0].contains("coupling"));
}

TEST(Study, ScriptedOperatorsNeedTheScalpel) {
  auto study = short_study();
  study.slave_config = forcelink::testing::source_file("configs/slave-arm1dof.yaml");
  EXPECT_THROW(run_study(study, {false, "", 1}), Error);
}

}  // namespace
}  // namespace forcelink::analysis
