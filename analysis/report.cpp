#include "analysis/report.hpp"

#include <cstdio>

namespace forcelink::analysis {

nlohmann::json to_json(const TrialMetrics& m) {
  return {{"mean_d_mm", m.mean_d_mm},         {"std_d_mm", m.std_d_mm},
          {"mean_x_mm", m.mean_x_mm},         {"std_x_mm", m.std_x_mm},
          {"time_s", m.time_s},               {"errors", m.errors},
          {"mean_d_line_mm", m.mean_d_line_mm}, {"std_d_line_mm", m.std_d_line_mm},
          {"max_d_mm", m.max_d_mm},           {"samples", m.samples},
          {"touched_skin", m.touched_skin},   {"first_contact_s", m.first_contact_s}};
}

std::string table_header() {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-12s %11s %11s %10s %10s %9s %6s", "trial", "mean d (mm)", "mean x (mm)",
                "std d (mm)", "std x (mm)", "time (s)", "error");
  return buf;
}

std::string table_row(const std::string& label, const TrialMetrics& m) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-12s %11.2f %11.2f %10.2f %10.2f %9.2f %6d", label.c_str(), m.mean_d_mm,
                m.mean_x_mm, m.std_d_mm, m.std_x_mm, m.time_s, m.errors);
  return buf;
}

}  // namespace forcelink::analysis
