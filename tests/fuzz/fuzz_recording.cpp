// Arbitrary text as a trial recording (forcelink-analyze's CSV reader): a DataError is the only acceptable
// failure, and every row it accepts holds finite numbers only.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "analysis/recording.hpp"
#include "common/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Half the inputs start with the real header, so the fuzzer spends its time on rows.
  std::string text(reinterpret_cast<const char*>(data), size);
  if (size > 0 && data[0] % 2 == 0) text = std::string(forcelink::kTrialCsvHeader) + "\n" + text.substr(1);
  try {
    const auto rec = forcelink::analysis::parse_recording(text, "fuzz.csv");
    for (const auto& r : rec.rows)
      if (!std::isfinite(r.t_s) || !std::isfinite(r.depth_m)) __builtin_trap();
  } catch (const forcelink::DataError&) {
  }
  return 0;
}
