#pragma once
// A population of scripted operators drawn from the ranges published for people (docs/OPERATOR_MODEL.md):
// each drawn parameter uniformly within its range, from one seed, so the study's participants are a
// sample, not a hand-picked cast. `forcelink-study --draw-operators DIR` writes them as operator files;
// configs/operators/op01–op10.yaml are the draw of the default seed.
#include <string>
#include <vector>

#include "master/operators/operator_params.hpp"

namespace forcelink::master {

struct ParameterRange {
  const char* key;  ///< the operator file's key
  double OperatorParams::*field;
  double low, high;
  const char* source;  ///< where the range comes from, or why it is assumed
};

/// The drawn parameters; the others keep OperatorParams' defaults.
const std::vector<ParameterRange>& population_ranges();

inline constexpr int kDefaultPopulationSeed = 2026;

/// `count` operators, op01, op02, …, from `seed`: the same seed, the same people.
std::vector<OperatorParams> draw_population(int count, int seed);

/// An operator file: the drawn keys, each with its range and source as a comment.
std::string operator_file_text(const OperatorParams& op, int population_seed);

}  // namespace forcelink::master
