#pragma once
// Reads a trial recording written by forcelink-master --record. A last row cut short (the master was killed
// mid-write) is tolerated and reported; any other malformed row is a DataError naming file and line.
#include <string>
#include <vector>

#include "common/trial_row.hpp"

namespace forcelink::analysis {

struct Recording {
  std::vector<TrialRow> rows;
  bool truncated_last_row = false;
};

Recording read_recording(const std::string& path);
/// The same, from the file's text; `name` is what errors call it.
Recording parse_recording(std::string_view text, const std::string& name);

}  // namespace forcelink::analysis
