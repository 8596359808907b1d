#include "common/model/reach_plan.hpp"

#include <algorithm>

namespace forcelink {

ReachPlan::ReachPlan(const TaskConfig& task, const ReachStyle& style)
    : tolerance_(task.target_tolerance_m), dwell_(task.target_dwell_s), rule_(style) {
  for (const ReachTarget& target : task.targets) targets_.push_back(target.at_m);
  waypoints_.reserve(2);
  reached_at_.reserve(targets_.size());
}

std::size_t ReachPlan::given_up() const {
  return static_cast<std::size_t>(std::count(reached_at_.begin(), reached_at_.end(), -1.0));
}

const Vec3& ReachPlan::update(const Vec3& tip, double t, double dt) {
  if (!started_) reference_ = tip, started_ = true;
  if (done()) return reference_;
  const double distance = (goal() - tip).norm();
  if (distance <= tolerance_) {
    reset_progress();
    if (!waypoints_.empty()) {
      waypoints_.pop_back();  // a detour's corner: pass it, no dwell
    } else {
      if (dwell_.update(true, t)) advance(t, true);
    }
  } else {
    dwell_.reset();
    // Progress: the best distance so far improved by progress_m within the last stall_s.
    if (best_ < 0 || distance < best_ - rule_.progress_m) {
      best_ = distance;
      stalled_s_ = 0.0;
    } else if ((stalled_s_ += dt) >= rule_.stall_s) {
      blocked(tip);
    }
  }
  if (done()) return reference_;
  const Vec3 ahead = goal() - reference_;
  const double step = rule_.speed_mps * dt;
  reference_ = ahead.norm() <= step ? goal() : Vec3(reference_ + step * ahead.normalized());
  return reference_;
}

void ReachPlan::blocked(const Vec3& tip) {
  reset_progress();
  reference_ = tip;  // stop pushing into what blocks it
  if (tries_ >= rule_.tries) {
    advance(0.0, false);
    return;
  }
  ++tries_, ++detours_;
  const Vec3& target = targets_[next_];
  const Vec3 up = Vec3::UnitZ() * rule_.clearance_m * tries_;
  Vec3 toward = target - tip;
  toward.z() = 0.0;
  const Vec3 back = toward.norm() > 1e-9 ? Vec3(-rule_.back_off_m * toward.normalized()) : Vec3::Zero();
  waypoints_.clear();
  waypoints_.push_back(target + up);      // across, above the target
  waypoints_.push_back(tip + back + up);  // first: back and up
}

void ReachPlan::advance(double t, bool reached) {
  reached_at_.push_back(reached ? t : -1.0);
  ++next_;
  waypoints_.clear();
  tries_ = 0;
  dwell_.reset();
  reset_progress();
}

}  // namespace forcelink
