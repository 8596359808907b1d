#pragma once
// Which of a channel's ranges a joint may use (docs/DEVICES.md, "Ranges"): one in volts, not a fraction of an
// external reference, and for an output — a torque, which has both signs — bipolar and covering
// ±output_limit_v. A configured index that does not qualify is refused with what the channel offers and what
// to do; range −1 chooses: the smallest qualifying range for an output (the finest steps), the widest for an
// input (the potentiometer's travel fits). Pure: the board's ranges come in, an index or a refusal goes out.
#include <string>
#include <vector>

namespace forcelink::daq {

enum class RangeUnit { kVolt, kMilliampere, kNone };

/// One entry of a channel's range table, as the kernel reports it.
struct ConverterRange {
  double min_v = 0, max_v = 0;  ///< [V] (or mA, or a fraction of the external reference)
  RangeUnit unit = RangeUnit::kVolt;
  bool external = false;  ///< RF_EXTERNAL: min and max are fractions of a voltage wired to the board
};

/// What the channel carries: a torque command out (bipolar, up to limit_v), or a reading in.
struct RangeNeed {
  bool output = false;
  double limit_v = 0;  ///< [V] outputs: the largest |volts| commanded (output_limit_v)
};

/// "[-5, 5] V", "[4, 20] mA", "[0, 1] x the external reference".
std::string range_text(const ConverterRange& r);
/// Why `r` cannot serve `need`, or empty when it can.
std::string unfit(const ConverterRange& r, const RangeNeed& need);
/// The range index to use: `asked` when it serves, or (asked −1) the best that does. Throws DeviceError
/// naming `where` (the board, the key, the subdevice and channel), the ranges offered and what to do.
int choose_range(const std::vector<ConverterRange>& ranges, int asked, const RangeNeed& need,
                 const std::string& where);

}  // namespace forcelink::daq
