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

double MetricsAccumulator::MeanStd::stdev() const {
  if (n == 0) return 0.0;
  const double m = mean();
  return std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - m * m));
}

MetricsAccumulator::MetricsAccumulator(const TaskConfig& task,
                                       std::function<void(const MeasureSample&)> on_sample)
    : task_(task), on_sample_(std::move(on_sample)) {}

void MetricsAccumulator::add(const TrialRow& row) {
  if (!out_.touched_skin) {
    if (row.contact == 0) return;  // the measures start at the first contact
    out_.touched_skin = true;
    out_.first_contact_s = row.t_s;
  }
  last_t_ = row.t_s;
  const Vec2 p(row.slave_position_m[1], row.slave_position_m[2]);
  const double dist = distance_to_path(p, task_.path_m, true);
  const double dist_line = distance_to_path(p, task_.path_m, false);
  const double depth_error = std::fabs(-row.slave_position_m[0] - task_.desired_depth_m);
  d_.add(dist);
  d_line_.add(dist_line);
  x_.add(depth_error);
  (row.contact ? x_in_ : x_above_).add(depth_error);
  if (on_sample_) on_sample_({row.t_s, dist, dist_line, depth_error});
  out_.max_d_mm = std::max(out_.max_d_mm, dist * 1e3);
  if (dist > task_.error_threshold_m) {
    if (!above_ || dist > peak_) peak_ = dist, peak_at_ = row.t_s;
    if (!above_) ++out_.errors;
    above_ = true;
  } else if (above_) {
    out_.error_peaks_s.push_back(peak_at_);
    above_ = false;
  }
}

TrialMetrics MetricsAccumulator::finish() const {
  TrialMetrics out = out_;
  if (!out.touched_skin) return out;
  if (above_) out.error_peaks_s.push_back(peak_at_);
  out.time_s = last_t_ - out.first_contact_s;
  out.samples = d_.n;
  out.mean_d_mm = d_.mean() * 1e3;
  out.std_d_mm = d_.stdev() * 1e3;
  out.mean_d_line_mm = d_line_.mean() * 1e3;
  out.std_d_line_mm = d_line_.stdev() * 1e3;
  out.mean_x_mm = x_.mean() * 1e3;
  out.std_x_mm = x_.stdev() * 1e3;
  out.in_skin_share = d_.n ? static_cast<double>(x_in_.n) / static_cast<double>(d_.n) : 0.0;
  out.mean_x_in_skin_mm = x_in_.mean() * 1e3;
  out.mean_x_above_mm = x_above_.mean() * 1e3;
  out.x_in_skin_share = x_.sum > 0 ? x_in_.sum / x_.sum : 0.0;
  return out;
}

TrialMetrics compute_metrics(const std::vector<TrialRow>& rows, const TaskConfig& task) {
  MetricsAccumulator m(task);
  for (const TrialRow& r : rows) m.add(r);
  return m.finish();
}

}  // namespace forcelink::analysis
