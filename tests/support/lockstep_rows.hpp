#pragma once
// A lockstep trial run to its end (or `max_s`), its rows (and summary) kept in memory: what the split,
// end-to-end and registry tests compare.
#include <vector>

#include "common/trial/vector_sink.hpp"
#include "master/trial/master_config.hpp"
#include "master/trial/trial.hpp"

namespace forcelink::testing {

inline std::vector<TrialRow> lockstep_rows(LockstepLink& link, master::TrialParts& parts, double dt,
                                           double max_s) {
  VectorSink sink;
  master::TrialOptions options;
  options.dt = dt;
  options.max_duration_s = max_s;
  options.sink = &sink;
  master::run_lockstep(link, parts, options);
  return std::move(sink.rows);
}

struct LockstepTrial {
  master::TrialSummary summary;
  std::vector<TrialRow> rows;
};

/// The trial the config describes, at its rate, on a link whose Welcome has come.
inline LockstepTrial lockstep_trial(LockstepLink& link, const master::MasterConfig& config,
                                    double max_s = master::TrialOptions{}.max_duration_s) {
  const double dt = 1.0 / config.rate_hz;
  master::TrialParts parts = master::make_trial_parts(config, link.welcome(), dt);
  VectorSink sink;
  master::TrialOptions options;
  options.dt = dt;
  options.max_duration_s = max_s;
  options.sink = &sink;
  LockstepTrial t;
  t.summary = master::run_lockstep(link, parts, options);
  t.rows = std::move(sink.rows);
  return t;
}

}  // namespace forcelink::testing
