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

/// A condition's link, averaged over its trials (docs/DATA_REDUCTION.md): frames each way, and the energy
/// its link created (the most of any trial, at the end and at any tick).
struct LinkTraffic {
  double demands_per_s = 0, feedback_per_s = 0, ticks_per_s = 0;
  double energy_created_mean_j = 0, energy_created_max_j = 0, peak_created_max_j = 0;
  [[nodiscard]] double demand_reduction() const {
    return ticks_per_s > 0 ? 1.0 - demands_per_s / ticks_per_s : 0.0;
  }
  [[nodiscard]] double feedback_reduction() const {
    return ticks_per_s > 0 ? 1.0 - feedback_per_s / ticks_per_s : 0.0;
  }
};
LinkTraffic link_of(const ConditionResult& c);
nlohmann::json to_json(const LinkTraffic& l);

/// A study as JSON: per condition its trials and averages, with the keys of to_json.
nlohmann::json to_json(const std::vector<ConditionResult>& study);
/// Tables 1–2 (one per condition), Table 3 (the comparison), and a plain reading of the comparison.
std::string study_tables(const std::vector<ConditionResult>& study);

}  // namespace forcelink::analysis
