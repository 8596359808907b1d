#pragma once
// Parameters are declared once, in each config struct's visit(v) member: key, type, default (the member's
// initial value), range, unit and description (the ros2_control shape). The same declaration drives the
// loader (config/loader.hpp), which validates, and the printer (config/printer.hpp) behind --print-config.
#include <limits>
#include <string>
#include <string_view>

namespace forcelink::config {

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;  ///< true: value must be > min (a mass, a rate)

  [[nodiscard]] bool contains(double v) const { return (min_exclusive ? v > min : v >= min) && v <= max; }
  [[nodiscard]] std::string describe() const;
};

inline Range positive(double max = std::numeric_limits<double>::infinity()) {
  return {0.0, max, true};
}
inline Range non_negative(double max = std::numeric_limits<double>::infinity()) {
  return {0.0, max, false};
}
inline Range between(double lo, double hi) {
  return {lo, hi, false};
}
inline Range any() {
  return {};
}

}  // namespace forcelink::config
