#pragma once
#include <cstring>
#include <vector>

#include "common/trial_row.hpp"

namespace forcelink::testing {

/// Keeps a trial's rows in memory (tests only: it allocates as it grows).
class MemorySink final : public RowSink {
 public:
  std::vector<TrialRow> rows;
  void push(const TrialRow& row) noexcept override { rows.push_back(row); }
};

/// Rows equal in every recorded quantity except the measured round-trip time.
inline bool same_physics(TrialRow a, TrialRow b) {
  a.rtt_us = b.rtt_us = 0;
  return std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace forcelink::testing
