#include "analysis/recording.hpp"

#include <fstream>
#include <sstream>

#include "common/error.hpp"

namespace forcelink::analysis {

namespace {
// A row is under 600 characters; a longer line is not a row, and reading it whole could take any memory.
constexpr std::streamsize kMaxLine = 4096;
}  // namespace

RecordingFacts stream_recording(std::istream& in, const std::string& name,
                                const std::function<void(const TrialRow&)>& on_row) {
  RecordingFacts facts;
  char buffer[kMaxLine];
  int line_no = 0;
  double last_t = 0;
  int columns = kTrialCsvColumns;
  while (in.getline(buffer, kMaxLine) || in.gcount() > 0) {
    ++line_no;
    const bool terminated = !in.eof();
    if (in.fail() && !in.eof())
      throw DataError(name + ":" + std::to_string(line_no) + ": line longer than " +
                      std::to_string(kMaxLine) + " characters: not a forcelink recording row");
    std::string_view line(buffer, static_cast<std::size_t>(in.gcount() - (terminated ? 1 : 0)));
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);  // CRLF, as an editor may save it
    if (line_no == 1) {
      if (line == kTrialCsvHeaderBefore13)
        columns = kTrialCsvColumnsBefore13;  // an older recording: no contact detail
      else if (line == kTrialCsvHeaderBefore14)
        columns = kTrialCsvColumnsBefore14;  // no link energy
      else if (line == kTrialCsvHeaderBefore15)
        columns = kTrialCsvColumnsBefore15;  // no phase lock
      else if (line == kTrialCsvHeaderBefore16)
        columns = kTrialCsvColumnsBefore16;  // no device measurement age
      else if (line == kTrialCsvHeaderBefore17)
        columns = kTrialCsvColumnsBefore17;  // no deadband hold
      else if (line != kTrialCsvHeader)
        throw DataError(name +
                        ":1: not a forcelink recording (the header row does not name the expected columns)");
      continue;
    }
    if (line.empty()) continue;
    if (line.front() == '#') {
      if (line.substr(0, kEndedByPrefix.size()) == kEndedByPrefix)
        facts.ended_by = std::string(line.substr(kEndedByPrefix.size()));
      continue;
    }
    TrialRow row;
    const RowParse r = parse_trial_row(line, row, columns);
    if (r == RowParse::kOk) {
      if (facts.rows > 0 && !(row.t_s > last_t))
        throw DataError(name + ":" + std::to_string(line_no) + ": time t_s = " + std::to_string(row.t_s) +
                        " s does not advance (the row before has " + std::to_string(last_t) +
                        " s): rows must be in time order, one per tick");
      last_t = row.t_s;
      ++facts.rows;
      on_row(row);
      continue;
    }
    // Only the very last line, without its newline, may be cut short: that is what a crash leaves.
    if (!terminated) {
      facts.truncated_last_row = true;
      break;
    }
    throw DataError(name + ":" + std::to_string(line_no) + ": malformed row (expected " +
                    std::to_string(kTrialCsvColumns) + " numbers separated by commas)");
  }
  if (line_no == 0) throw DataError(name + ": empty file, not a forcelink recording");
  if (facts.rows == 0) throw DataError(name + ": a header but no rows: the trial recorded nothing");
  return facts;
}

namespace {
Recording collect(std::istream& in, const std::string& name) {
  Recording rec;
  rec.facts = stream_recording(in, name, [&](const TrialRow& row) { rec.rows.push_back(row); });
  return rec;
}
}  // namespace

Recording read_recording(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path + ": cannot open recording");
  return collect(in, path);
}

Recording parse_recording(std::string_view text, const std::string& name) {
  std::istringstream in{std::string(text)};
  return collect(in, name);
}

}  // namespace forcelink::analysis
