#include "daq/range_choice.hpp"

#include <cmath>
#include <cstdio>

#include "common/error.hpp"

namespace forcelink::daq {

namespace {
std::string volts_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string offered(const std::vector<ConverterRange>& ranges) {
  std::string s;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    if (i > 0) s.append(", ");
    s.append(std::to_string(i)).append(": ").append(range_text(ranges[i]));
  }
  return s;
}

/// The qualifying range with the smallest span (an output: the finest steps) or the largest (an input).
int best(const std::vector<ConverterRange>& ranges, const RangeNeed& need) {
  int chosen = -1;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    if (!unfit(ranges[i], need).empty()) continue;
    const double span = ranges[i].max_v - ranges[i].min_v;
    const double chosen_span = chosen < 0 ? 0 : ranges[chosen].max_v - ranges[chosen].min_v;
    if (chosen < 0 || (need.output ? span < chosen_span : span > chosen_span)) chosen = static_cast<int>(i);
  }
  return chosen;
}

/// What to do when no range serves: lower the limit to the widest bipolar volt range, or wire elsewhere.
std::string remedy(const std::vector<ConverterRange>& ranges, const RangeNeed& need) {
  if (!need.output) return "wire the input to a channel with a volt range (forcelink-daq list shows them)";
  double widest = 0;
  for (const ConverterRange& r : ranges)
    if (unfit(r, {true, 0}).empty()) widest = std::max(widest, std::min(-r.min_v, r.max_v));
  if (widest > 0)
    return "no range covers +-" + volts_text(need.limit_v) + " V: lower output_limit_v to " +
           volts_text(widest) + " (nm_per_volt stays the amplifier's gain), or use a board whose output does";
  return "this output cannot command a torque: wire the amplifier's command input to a bipolar volt output "
         "(+-5 V or +-10 V; another channel or board)";
}
}  // namespace

std::string range_text(const ConverterRange& r) {
  std::string span("[");
  span.append(volts_text(r.min_v)).append(", ").append(volts_text(r.max_v)).append("]");
  if (r.external) return span + " x the external reference";
  switch (r.unit) {
    case RangeUnit::kVolt:
      return span + " V";
    case RangeUnit::kMilliampere:
      return span + " mA";
    default:
      return span + " (no unit)";
  }
}

std::string unfit(const ConverterRange& r, const RangeNeed& need) {
  if (r.external)
    return "is a fraction of an external reference (its volts depend on what is wired to the board)";
  if (r.unit == RangeUnit::kMilliampere) return "is a current range (0 would not be 0 V)";
  if (r.unit != RangeUnit::kVolt) return "has no physical unit";
  if (!need.output) return "";
  if (!(r.min_v < 0 && r.max_v > 0))
    return "is unipolar: a torque has both signs, and every negative one would be put out as " +
           volts_text(r.min_v) + " V";
  if (-r.min_v < need.limit_v || r.max_v < need.limit_v)
    return "does not cover output_limit_v " + volts_text(need.limit_v) +
           " V (beyond it a command is clipped)";
  return "";
}

int choose_range(const std::vector<ConverterRange>& ranges, int asked, const RangeNeed& need,
                 const std::string& where) {
  const int chosen = best(ranges, need);
  const std::string channel_offers = " (the channel's ranges: " + offered(ranges) + ")";
  if (asked < 0) {
    if (chosen >= 0) return chosen;
    throw DeviceError(where + ": no range serves" + channel_offers + ": " + remedy(ranges, need));
  }
  if (asked >= static_cast<int>(ranges.size()))
    throw DeviceError(where + ": range " + std::to_string(asked) + " does not exist" + channel_offers);
  const std::string why = unfit(ranges[static_cast<std::size_t>(asked)], need);
  if (why.empty()) return asked;
  std::string todo = chosen >= 0 ? "use range " + std::to_string(chosen) + " (" +
                                       range_text(ranges[static_cast<std::size_t>(chosen)]) +
                                       "), or range -1 to take the best one"
                                 : remedy(ranges, need);
  throw DeviceError(where + ": range " + std::to_string(asked) + " " +
                    range_text(ranges[static_cast<std::size_t>(asked)]) + " " + why + channel_offers + ": " +
                    todo);
}

}  // namespace forcelink::daq
