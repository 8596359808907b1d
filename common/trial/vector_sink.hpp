#pragma once
#include <vector>

#include "common/trial/trial_row.hpp"

namespace forcelink {

/// Keeps a trial's rows in memory, for studies and tests (lockstep only: it allocates as it grows).
class VectorSink final : public RowSink {
 public:
  std::vector<TrialRow> rows;
  void push(const TrialRow& row) noexcept override { rows.push_back(row); }
};

}  // namespace forcelink
