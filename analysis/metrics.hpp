#pragma once
// The measures of seed 000's user study (section IV.C–D, Tables 1–3), computed from a recording after the
// first contact between scalpel and skin.
//   d: distance of the scalpel's surface position (u2, u3) to the assigned path, minimum over the path's
//   lines.
//      Two versions: to the line *segments* (d, the true distance to the path, which the tables use here) and
//      to the infinite lines of eq. 10 as printed (d_line; it underestimates beyond a corner).
//   x: |depth − desired depth|, depth = −u1 (negative above the surface).
//   errors: excursions of d above the threshold (0.03 m); a contiguous excursion counts once (Fig. 11).
#include <vector>

#include "common/task.hpp"
#include "common/trial_row.hpp"

namespace forcelink::analysis {

/// Eq. 10: distance from p to the infinite line through a and b [m].
double distance_to_line(const Vec2& p, const Vec2& a, const Vec2& b);
/// Distance from p to the segment from a to b [m].
double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b);
/// Minimum over the closed path's lines (segments or infinite lines).
double distance_to_path(const Vec2& p, const std::vector<Vec2>& path, bool segments);

struct TrialMetrics {
  double mean_d_mm = 0, std_d_mm = 0;
  double mean_d_line_mm = 0, std_d_line_mm = 0;
  double mean_x_mm = 0, std_x_mm = 0;
  double time_s = 0;        ///< from first contact to the end of the recording
  double errors = 0;        ///< a count for one trial; the mean count in a study's averages
  std::size_t samples = 0;  ///< rows from first contact on
  bool touched_skin = false;
  double first_contact_s = 0;
  double max_d_mm = 0;
  std::vector<double> error_peaks_s;  ///< [s] time of each excursion's highest d (the red dots of Fig. 11)
};

/// One sample of the measures, for plots (forcelink-analyze --series).
struct MeasureSample {
  double t_s, d_m, d_line_m, x_m;
};

/// `series`, when given, receives every sample from the first contact on.
TrialMetrics compute_metrics(const std::vector<TrialRow>& rows, const TaskConfig& task,
                             std::vector<MeasureSample>* series = nullptr);

}  // namespace forcelink::analysis
