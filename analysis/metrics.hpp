#pragma once
// The measures of seed 000's user study (section IV.C–D, Tables 1–3), computed from a recording after the
// first contact between scalpel and skin.
//   d: distance of the scalpel's surface position (u2, u3) to the assigned path, minimum over the path's
//   lines.
//      Two versions: to the line *segments* (d, the true distance to the path, which the tables use here) and
//      to the infinite lines of eq. 10 as printed (d_line; it underestimates beyond a corner).
//   x: |depth − desired depth|, depth = −u1 (negative above the surface).
//   errors: excursions of d above the threshold (0.03 m); a contiguous excursion counts once (Fig. 11).
//   in the skin: the share of those rows with the scalpel in contact (the task is to cut, not to trace the
//      path in the air), and x split into its part inside the skin and its part above it.
#include <functional>
#include <vector>

#include "common/model/task.hpp"
#include "common/trial/trial_row.hpp"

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
  double in_skin_share = 0;           ///< of the rows from first contact on, those in contact with the skin
  double mean_x_in_skin_mm = 0;       ///< x over the rows in the skin only
  double mean_x_above_mm = 0;         ///< x over the rows above it only (the height above the skin + depth)
  double x_in_skin_share = 0;         ///< the part of Σx that accrued inside the skin
};

/// One sample of the measures, for plots (forcelink-analyze --series).
struct MeasureSample {
  double t_s, d_m, d_line_m, x_m;
};

/// The measures, row by row: memory does not grow with the trial's length (forcelink-analyze streams a
/// recording through it).
class MetricsAccumulator {
 public:
  /// `on_sample`, when given, receives every sample from the first contact on.
  explicit MetricsAccumulator(const TaskConfig& task,
                              std::function<void(const MeasureSample&)> on_sample = {});
  void add(const TrialRow& row);
  [[nodiscard]] TrialMetrics finish() const;

 private:
  struct MeanStd {
    double sum = 0, sum2 = 0;
    std::size_t n = 0;
    void add(double v) { sum += v, sum2 += v * v, ++n; }
    [[nodiscard]] double mean() const { return n ? sum / static_cast<double>(n) : 0.0; }
    [[nodiscard]] double stdev() const;  ///< population standard deviation
  };
  const TaskConfig& task_;
  std::function<void(const MeasureSample&)> on_sample_;
  TrialMetrics out_;
  double last_t_ = 0;
  MeanStd d_, d_line_, x_, x_in_, x_above_;
  bool above_ = false;  // inside an excursion of d above the threshold
  double peak_ = 0, peak_at_ = 0;
};

/// All of a trial's rows at once (studies, tests).
TrialMetrics compute_metrics(const std::vector<TrialRow>& rows, const TaskConfig& task);

}  // namespace forcelink::analysis
