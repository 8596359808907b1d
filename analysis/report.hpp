#pragma once
// The paper-style table row and the JSON object of one trial's metrics (keys of forcelink-analyze --json).
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/metrics.hpp"
#include "analysis/study.hpp"

namespace forcelink::analysis {

nlohmann::json to_json(const TrialMetrics& m);
/// "mean d (mm)  mean x (mm)  std d (mm)  std x (mm)  time (s)  error" as in Tables 1–2.
std::string table_header();
std::string table_row(const std::string& label, const TrialMetrics& m);

/// A study as JSON: per condition its trials and averages, with the keys of to_json.
nlohmann::json to_json(const std::vector<ConditionResult>& study);
/// Tables 1–2 (one per condition), Table 3 (the comparison), and a plain reading of the comparison.
std::string study_tables(const std::vector<ConditionResult>& study);

}  // namespace forcelink::analysis
