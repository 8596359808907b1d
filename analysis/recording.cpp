#include "analysis/recording.hpp"

#include <fstream>
#include <sstream>

#include "common/error.hpp"

namespace forcelink::analysis {

Recording read_recording(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path + ": cannot open recording");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_recording(text, path);
}

Recording parse_recording(std::string_view text, const std::string& path) {
  Recording rec;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const bool terminated = nl != std::string::npos;
    std::string_view line(text.data() + pos, (terminated ? nl : text.size()) - pos);
    pos = terminated ? nl + 1 : text.size();
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);  // CRLF, as an editor may save it
    if (line_no == 1) {
      if (line != kTrialCsvHeader)
        throw DataError(path +
                        ":1: not a forcelink recording (the header row does not name the expected columns)");
      continue;
    }
    if (line.empty()) continue;
    TrialRow row;
    const RowParse r = parse_trial_row(line, row);
    if (r == RowParse::kOk) {
      if (!rec.rows.empty() && !(row.t_s > rec.rows.back().t_s))
        throw DataError(path + ":" + std::to_string(line_no) + ": time t_s = " + std::to_string(row.t_s) +
                        " s does not advance (the row before has " + std::to_string(rec.rows.back().t_s) +
                        " s): rows must be in time order, one per tick");
      rec.rows.push_back(row);
      continue;
    }
    // Only the very last line, without its newline, may be cut short: that is what a crash leaves.
    if (!terminated) {
      rec.truncated_last_row = true;
      break;
    }
    throw DataError(path + ":" + std::to_string(line_no) + ": malformed row (expected " +
                    std::to_string(kTrialCsvColumns) + " numbers separated by commas)");
  }
  if (line_no == 0) throw DataError(path + ": empty file, not a forcelink recording");
  if (rec.rows.empty()) throw DataError(path + ": a header but no rows: the trial recorded nothing");
  return rec;
}

}  // namespace forcelink::analysis
