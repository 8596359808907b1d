#include "analysis/study.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "analysis/report.hpp"
#include "common/config/loader.hpp"

namespace forcelink::analysis {
namespace {

/// Two operators, one round of a small path, two conditions: a short study.
StudyConfig short_study() {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("forcelink_study_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string src = FORCELINK_SOURCE_DIR;
  std::ofstream(dir / "task.yaml")
      << "path_m: [[-0.02, -0.01], [0.02, -0.01], [0.02, 0.01], [-0.02, 0.01]]\nrounds: 1\n";
  std::ofstream(dir / "master.yaml") << "task_file: task.yaml\n";
  std::ofstream(dir / "study.yaml") << "slave_config: " << src << "/configs/slave-scalpel.yaml\n"
                                    << "master_config: master.yaml\nrate_hz: 500\noperators:\n"
                                    << "  - " << src << "/configs/operators/op01.yaml\n"
                                    << "  - " << src << "/configs/operators/op02.yaml\n"
                                    << "conditions:\n"
                                    << "  - {name: vf-B2, mapping: velocity_force, free_damping_nspm: 2}\n"
                                    << "  - {name: pf-B2, mapping: position_force, free_damping_nspm: 2}\n";
  return config::load_file<StudyConfig>(dir / "study.yaml");
}

TEST(Study, InProcessAndOverTcpProduceTheSameJson) {
  const StudyConfig study = short_study();
  const auto in_process = to_json(run_study(study, {false, "", 2}));
  const auto over_tcp =
      to_json(run_study(study, {true, std::string(FORCELINK_BINARY_DIR) + "/slave/forcelink-slave", 2}));
  EXPECT_EQ(in_process.dump(), over_tcp.dump());
  ASSERT_EQ(in_process["conditions"].size(), 2u);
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

TEST(Study, ResultsDoNotDependOnTheNumberOfThreads) {
  const StudyConfig study = short_study();
  EXPECT_EQ(to_json(run_study(study, {false, "", 1})).dump(),
            to_json(run_study(study, {false, "", 4})).dump());
}

}  // namespace
}  // namespace forcelink::analysis
