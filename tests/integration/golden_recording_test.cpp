// The shipped lockstep trials — the scripted operator on the scalpel (configs/master-scalpel.yaml against
// configs/slave-scalpel.yaml) and seed 001's arm pair (configs/master-arm1dof.yaml against
// configs/slave-arm1dof.yaml) — must keep producing the very same recording, byte for byte, through any
// refactoring. The recording is hashed without its measured columns (rtt_us, age_us, phase_lock,
// phase_error_us, device_age_us): those are the clock's,
// not the model's. A change of the physics on purpose updates tests/golden/recordings.txt, with the reason in
// the commit (run this test with FORCELINK_PRINT_GOLDEN=1 to print the new lines).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include "common/config/loader.hpp"
#include "common/trial/vector_sink.hpp"
#include "master/trial/master_config.hpp"
#include "master/trial/trial.hpp"
#include "slave/in_process_link.hpp"
#include "slave/slave_config.hpp"
#include "support/source_dir.hpp"

namespace forcelink {
namespace {

/// FNV-1a, 64 bits, of the recording's CSV text with the measured columns zeroed; and its row count.
std::string recording_digest(const std::string& master_config, const std::string& slave_config) {
  const auto master = config::load_file<master::MasterConfig>(testing::source_file(master_config));
  const auto slave = config::load_file<slave::SlaveConfig>(testing::source_file(slave_config));
  slave::InProcessLink link(slave, master.rate_hz);
  const double dt = 1.0 / master.rate_hz;
  master::TrialParts parts = master::make_trial_parts(master, link.welcome(), dt);
  VectorSink sink;
  master::TrialOptions options;
  options.dt = dt;
  options.max_duration_s = master::load_task(master).max_duration_s;
  options.sink = &sink;
  const auto summary = master::run_lockstep(link, parts, options);

  char* text = nullptr;
  std::size_t size = 0;
  std::FILE* out = open_memstream(&text, &size);
  for (const TrialRow& row : sink.rows) write_trial_row(out, without_timing(row));
  std::fclose(out);
  std::uint64_t hash = 14695981039346656037ull;
  for (std::size_t i = 0; i < size; ++i)
    hash = (hash ^ static_cast<unsigned char>(text[i])) * 1099511628211ull;
  std::free(text);
  char line[128];
  std::snprintf(line, sizeof line, "%016llx %zu rows, %s", static_cast<unsigned long long>(hash),
                sink.rows.size(), summary.ended_by.c_str());
  return line;
}

/// tests/golden/recordings.txt: "NAME DIGEST ..." lines.
std::map<std::string, std::string> golden() {
  std::ifstream in(testing::source_file("tests/golden/recordings.txt"));
  std::map<std::string, std::string> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto space = line.find(' ');
    out[line.substr(0, space)] = line.substr(space + 1);
  }
  return out;
}

void expect_golden(const std::string& name, const std::string& master_config,
                   const std::string& slave_config) {
  const std::string digest = recording_digest(master_config, slave_config);
  if (std::getenv("FORCELINK_PRINT_GOLDEN")) std::printf("%s %s\n", name.c_str(), digest.c_str());
  EXPECT_EQ(digest, golden()[name]) << name << ": the recording changed";
}

TEST(GoldenRecording, TheScalpelTrialIsUnchanged) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  expect_golden("scalpel", "configs/master-scalpel.yaml", "configs/slave-scalpel.yaml");
}

TEST(GoldenRecording, TheArmPairIsUnchanged) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  expect_golden("arm1dof", "configs/master-arm1dof.yaml", "configs/slave-arm1dof.yaml");
}

}  // namespace
}  // namespace forcelink
