#pragma once
// A lockstep trial run to its end (or `max_s`), its rows kept in memory: what the split and end-to-end
// tests compare.
#include <vector>

#include "common/trial/vector_sink.hpp"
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

}  // namespace forcelink::testing
