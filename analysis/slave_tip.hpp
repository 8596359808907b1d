#pragma once
// The analysis hook of a slave's kind: where its tip is for a recorded position, from the slave's config
// (forcelink-analyze reach --slave-config; common/model/environment_kind.hpp).
#include <string>

#include "analysis/reach_metrics.hpp"

namespace forcelink::analysis {

/// The tip of the kind the slave config names, with the Welcome parameters that config gives it; none
/// without a config (the recording has the tips already). Throws ConfigError when the kind offers no reach
/// task.
ReachAccumulator::TipOf slave_tip(const std::string& slave_config);

}  // namespace forcelink::analysis
