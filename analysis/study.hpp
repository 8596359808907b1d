#pragma once
// Runs a study's trials in parallel on all cores, in process (master and slave joined by the in-memory link)
// or over loopback TCP against forcelink-slave processes in lockstep. Both give the same numbers.
#include <string>
#include <vector>

#include "analysis/coupling_metrics.hpp"
#include "analysis/metrics.hpp"
#include "analysis/study_config.hpp"

namespace forcelink::analysis {

struct StudyTrial {
  std::string
      operator_name;         ///< the operator's name, or the master device's kind (a study without operators)
  TrialMetrics metrics;      ///< seed 000's measures (the scalpel)
  CouplingMetrics coupling;  ///< tracking and contact (the arms)
  bool finished = false;     ///< the operator completed every round before the time limit
  std::string ended_by;
  double energy_created_j = 0;  ///< by the link, both channels (docs/MODELS.md, "Passivity under delay")
  double force_swing_n = 0;     ///< the largest peak-to-peak of |F_e| within 0.25 s [N; N·m on an arm]
  double peak_created_j = 0;    ///< the most energy the link had created at any tick [J] (≤ 0: passive)
  /// Frames per second each way (samples and keep-alives; without a deadband, one a tick), and the ticks'.
  double demands_per_s = 0, feedback_per_s = 0, ticks_per_s = 0;
};

struct ConditionResult {
  StudyCondition condition;
  std::vector<StudyTrial> trials;  ///< in the order of the study's operators (one without operators)
  TrialMetrics average;            ///< means over all trials of each measure
  int finished = 0;
};

struct StudyOptions {
  bool over_tcp = false;
  std::string slave_binary;  ///< forcelink-slave, for over_tcp
  unsigned threads = 0;      ///< 0: every core
};

/// Throws ConfigError / DataError / NetworkError with the trial it concerns.
std::vector<ConditionResult> run_study(const StudyConfig& study, const StudyOptions& options);

}  // namespace forcelink::analysis
