#pragma once
// The paper-style table row and the JSON object of one trial's metrics (keys of forcelink-analyze --json).
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/metrics.hpp"

namespace forcelink::analysis {

nlohmann::json to_json(const TrialMetrics& m);
/// "mean d (mm)  mean x (mm)  std d (mm)  std x (mm)  time (s)  error" as in Tables 1–2.
std::string table_header();
std::string table_row(const std::string& label, const TrialMetrics& m);

}  // namespace forcelink::analysis
