#pragma once
// The measures of seed 001's reach task (forcelink-analyze reach): when the slave's tip reached each target
// of the task file (within its tolerance for its dwell), the time between targets, how far the tip went,
// and, in the tip's space, the coupling's tracking and the contacts (analysis/coupling_metrics.hpp).
// Streamed, a row at a time. Rows in the joint frame are turned into tips with the arm's kinematics.
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/coupling_metrics.hpp"
#include <functional>

#include "common/model/manipulator3_kinematics.hpp"
#include "common/model/reach_plan.hpp"
#include "common/model/task.hpp"

namespace forcelink::analysis {

struct TargetReached {
  Vec3 at_m = Vec3::Zero();
  double reached_s =
      -1.0;  ///< [s] first time the tip had stayed within the tolerance for the dwell; −1: never
};

struct ReachMetrics {
  std::vector<TargetReached> targets;
  std::size_t reached = 0;
  double task_time_s = -1.0;  ///< [s] when the last target was reached; −1: not every target was
  double path_length_m = 0.0;
  CouplingMetrics tip;  ///< tracking |x_d − x| per axis [m], contact, F_e
};

class ReachAccumulator {
 public:
  /// The tip for a recorded position (the slave kind's, common/model/environment_kind.hpp); none: the
  /// recording has the tips already.
  using TipOf = std::function<Vec3(const Vec3& position)>;
  ReachAccumulator(const TaskConfig& task, TipOf tip) : tip_of_(std::move(tip)), tolerance_(task.target_tolerance_m) {
    for (const ReachTarget& t : task.targets)
      targets_.push_back({t.at_m, -1.0}), dwell_.emplace_back(task.target_dwell_s);
  }
  /// kinematics: the arm's, for a recording in the joint frame; none for one in the Cartesian frame.
  ReachAccumulator(const TaskConfig& task, std::optional<Manipulator3Kinematics> kinematics)
      : ReachAccumulator(task, kinematics ? TipOf([k = *kinematics](const Vec3& q) { return k.tip(q); })
                                          : TipOf()) {}

  void add(TrialRow r) {
    if (tip_of_) {
      r.master_position_m = to_wire(tip_of_(to_vec(r.master_position_m)));
      r.slave_position_m = to_wire(tip_of_(to_vec(r.slave_position_m)));
    }
    const Vec3 tip = to_vec(r.slave_position_m);
    if (rows_++) path_ += (tip - last_).norm();
    last_ = tip;
    for (std::size_t i = 0; i < targets_.size(); ++i) {
      if (targets_[i].reached_s < 0 && dwell_[i].update((tip - targets_[i].at_m).norm() <= tolerance_, r.t_s))
        targets_[i].reached_s = r.t_s;
    }
    tip_.add(r);  // velocities stay in the recording's frame: tracking and contact use positions and F_e
  }

  [[nodiscard]] ReachMetrics finish() const {
    ReachMetrics m;
    m.targets = targets_;
    m.path_length_m = path_;
    m.tip = tip_.finish();
    double last = -1.0;
    for (const TargetReached& t : targets_) {
      if (t.reached_s < 0) continue;
      ++m.reached;
      last = std::max(last, t.reached_s);
    }
    m.task_time_s = m.reached == targets_.size() && !targets_.empty() ? last : -1.0;
    return m;
  }

 private:
  TipOf tip_of_;
  double tolerance_;
  std::vector<TargetReached> targets_;
  std::vector<DwellTimer> dwell_;  // one a target
  CouplingAccumulator tip_;
  std::uint64_t rows_ = 0;
  Vec3 last_ = Vec3::Zero();
  double path_ = 0.0;
};

inline nlohmann::json to_json(const ReachMetrics& m) {
  const auto v = [](const Vec3& x) { return nlohmann::json::array({x.x(), x.y(), x.z()}); };
  const auto time = [](double t) { return t < 0 ? nlohmann::json(nullptr) : nlohmann::json(t); };
  nlohmann::json targets = nlohmann::json::array();
  for (const TargetReached& t : m.targets)
    targets.push_back({{"at_m", v(t.at_m)}, {"reached_s", time(t.reached_s)}});
  return {{"targets", targets},
          {"reached", m.reached},
          {"task_time_s", time(m.task_time_s)},
          {"path_length_m", m.path_length_m},
          {"tip", to_json(m.tip)}};
}

}  // namespace forcelink::analysis
