#include "analysis/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace forcelink::analysis {

double distance_to_line(const Vec2& p, const Vec2& a, const Vec2& b) {
  // Eq. 10 with (x0, y0) = p, (x1, y1) = a, (x2, y2) = b.
  const double len = (b - a).norm();
  if (len == 0) return (p - a).norm();
  return std::fabs((b.x() - a.x()) * (a.y() - p.y()) - (a.x() - p.x()) * (b.y() - a.y())) / len;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).norm();
}

double distance_to_path(const Vec2& p, const std::vector<Vec2>& path, bool segments) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Vec2& a = path[i];
    const Vec2& b = path[(i + 1) % path.size()];
    best = std::min(best, segments ? distance_to_segment(p, a, b) : distance_to_line(p, a, b));
  }
  return best;
}

namespace {
struct MeanStd {
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  void add(double v) { sum += v, sum2 += v * v, ++n; }
  [[nodiscard]] double mean() const { return n ? sum / static_cast<double>(n) : 0.0; }
  /// Population standard deviation.
  [[nodiscard]] double stdev() const {
    if (n == 0) return 0.0;
    const double m = mean();
    return std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - m * m));
  }
};
}  // namespace

TrialMetrics compute_metrics(const std::vector<TrialRow>& rows, const TaskConfig& task,
                             std::vector<MeasureSample>* series) {
  TrialMetrics out;
  const auto first = std::find_if(rows.begin(), rows.end(), [](const TrialRow& r) { return r.contact != 0; });
  if (first == rows.end()) return out;
  out.touched_skin = true;
  out.first_contact_s = first->t_s;
  out.time_s = rows.back().t_s - first->t_s;
  MeanStd d, d_line, x;
  bool above = false;
  double peak = 0;
  double peak_at = 0;
  for (auto it = first; it != rows.end(); ++it) {
    const Vec2 p(it->slave_position_m[1], it->slave_position_m[2]);
    const double dist = distance_to_path(p, task.path_m, true);
    const double dist_line = distance_to_path(p, task.path_m, false);
    const double depth_error = std::fabs(-it->slave_position_m[0] - task.desired_depth_m);
    d.add(dist);
    d_line.add(dist_line);
    x.add(depth_error);
    if (series) series->push_back({it->t_s, dist, dist_line, depth_error});
    out.max_d_mm = std::max(out.max_d_mm, dist * 1e3);
    if (dist > task.error_threshold_m) {
      if (!above || dist > peak) peak = dist, peak_at = it->t_s;
      if (!above) ++out.errors;
      above = true;
    } else if (above) {
      out.error_peaks_s.push_back(peak_at);
      above = false;
    }
  }
  if (above) out.error_peaks_s.push_back(peak_at);
  out.samples = d.n;
  out.mean_d_mm = d.mean() * 1e3;
  out.std_d_mm = d.stdev() * 1e3;
  out.mean_d_line_mm = d_line.mean() * 1e3;
  out.std_d_line_mm = d_line.stdev() * 1e3;
  out.mean_x_mm = x.mean() * 1e3;
  out.std_x_mm = x.stdev() * 1e3;
  return out;
}

}  // namespace forcelink::analysis
