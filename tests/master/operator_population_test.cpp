// The study's participants are a draw, not a cast: configs/operators/op01–op10.yaml are exactly what
// `forcelink-study --draw-operators` writes for the default seed, every drawn value lies in its published
// range, and each file loads back to the operator drawn.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/config/loader.hpp"
#include "master/operators/operator_population.hpp"
#include "support/source_dir.hpp"

namespace forcelink::master {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(OperatorPopulation, TheShippedOperatorsAreTheDrawOfTheDefaultSeed) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  const auto drawn = draw_population(10, kDefaultPopulationSeed);
  ASSERT_EQ(drawn.size(), 10u);
  for (const OperatorParams& op : drawn) {
    const std::string path = testing::source_file("configs/operators/" + op.name + ".yaml");
    EXPECT_EQ(read(path), operator_file_text(op, kDefaultPopulationSeed))
        << path << " is not the draw: run forcelink-study --draw-operators configs/operators";
    const auto loaded = config::load_file<OperatorParams>(path);
    for (const ParameterRange& r : population_ranges()) EXPECT_EQ(loaded.*r.field, op.*r.field) << r.key;
  }
}

TEST(OperatorPopulation, EveryDrawIsInsideItsRangeAndTheSeedDecides) {
  const auto a = draw_population(50, 7), b = draw_population(50, 7), c = draw_population(50, 8);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (const ParameterRange& r : population_ranges()) {
      EXPECT_GE(a[i].*r.field, r.low * 0.999) << r.key;
      EXPECT_LE(a[i].*r.field, r.high * 1.001) << r.key;
      EXPECT_EQ(a[i].*r.field, b[i].*r.field) << r.key;
      differs = differs || a[i].*r.field != c[i].*r.field;
    }
  EXPECT_TRUE(differs);
  for (const ParameterRange& r : population_ranges()) EXPECT_STRNE(r.source, "") << r.key;
}

}  // namespace
}  // namespace forcelink::master
