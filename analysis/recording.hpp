#pragma once
// Reads a trial recording written by forcelink-master --record. Rows are streamed one at a time, so memory
// does not grow with the recording's length. A last row cut short (the master was killed mid-write) is
// tolerated and reported; any other malformed row is a DataError naming file and line. Lines that begin
// with '#' are comments; the master's last line, "# ended_by: REASON", says how the trial ended.
#include <functional>
#include <istream>
#include <string>
#include <vector>

#include "common/trial/trial_row.hpp"

namespace forcelink::analysis {

/// What a recording says beside its rows.
struct RecordingFacts {
  std::size_t rows = 0;
  bool truncated_last_row = false;
  std::string ended_by;  ///< empty: no end line (the master was killed, or the file was cut)
};

/// Hands each row to `on_row` in file order; `name` is what errors call the input.
RecordingFacts stream_recording(std::istream& in, const std::string& name,
                                const std::function<void(const TrialRow&)>& on_row);

struct Recording {
  std::vector<TrialRow> rows;
  RecordingFacts facts;
};

/// Every row in memory (tests, short trials). Throws DataError.
Recording read_recording(const std::string& path);
/// The same, from the file's text.
Recording parse_recording(std::string_view text, const std::string& name);

}  // namespace forcelink::analysis
