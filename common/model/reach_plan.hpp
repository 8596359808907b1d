#pragma once
// How a scripted operator does the reach task (common/model/task.hpp) without knowing the obstacles: move a
// reference point toward the next target at a steady pace (people reach at tenths of a metre a second, not
// as fast as the arm can go), which the hand then follows; when the tip stops getting closer (blocked by
// something it cannot see), go over it — back off a little and up by a clearance, across at that height above
// the target, then down to it — and try again higher each time it is blocked; after the last try, give that
// target up and go on. What it sees of the tip is all it knows. Pure: the tip and dt in, the point to head
// for out.
#include <cstddef>
#include <vector>

#include "common/config/schema.hpp"
#include "common/model/task.hpp"
#include "common/types.hpp"

namespace forcelink {

struct ReachStyle {
  double speed_mps = 0.15;    ///< [m/s] the reference's pace
  double stall_s = 0.6;       ///< [s] no progress for this long means blocked
  double progress_m = 0.005;  ///< [m] getting this much closer counts as progress
  double clearance_m = 0.06;  ///< [m] the first detour's height over the blocked point, more each try
  double back_off_m = 0.03;   ///< [m] how far it backs away from the obstacle first
  int tries = 3;              ///< detours before a target is given up

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("speed_mps", speed_mps, positive(10), "pace of the point the hand follows [m/s]");
    v.number("stall_s", stall_s, positive(60), "no progress for this long means blocked [s]");
    v.number("progress_m", progress_m, positive(1), "getting this much closer is progress [m]");
    v.number("clearance_m", clearance_m, positive(10), "first detour's height over the blocked point [m]");
    v.number("back_off_m", back_off_m, non_negative(10), "backing away from the obstacle first [m]");
    v.integer("tries", tries, 0, 100, "detours before a target is given up");
  }
};

/// A target is reached once the tip has been within the tolerance for the dwell, on the trial's clock: the
/// one rule the reach plan and forcelink-analyze reach both apply, so both find the same tick.
class DwellTimer {
 public:
  explicit DwellTimer(double dwell_s) : dwell_(dwell_s) {}
  /// True from the tick the tip has been within for the dwell; `within` false starts it over.
  bool update(bool within, double t) {
    if (!within) return reset(), false;
    if (since_ < 0) since_ = t;
    return t - since_ >= dwell_ - kTimeEpsilon;
  }
  void reset() { since_ = -1.0; }

 private:
  static constexpr double kTimeEpsilon = 1e-9;  // [s] "at least the dwell", for a clock that sums periods
  double dwell_;
  double since_ = -1.0;  // [s] since when the tip is within; −1: it is not
};

class ReachPlan {
 public:
  ReachPlan(const TaskConfig& task, const ReachStyle& style);

  /// The point for the hand to follow, after a tick of dt [s] in which the tip was seen at `tip`: it moves
  /// toward the goal at the pace and waits there. t [s] is the trial's time, recorded when a target is
  /// reached.
  const Vec3& update(const Vec3& tip, double t, double dt);

  [[nodiscard]] bool done() const { return next_ >= targets_.size(); }
  [[nodiscard]] std::size_t next_target() const { return next_; }
  [[nodiscard]] const Vec3& goal() const { return waypoints_.empty() ? targets_[next_] : waypoints_.back(); }
  /// [s] when each target was reached, −1 for one given up; as long as the targets done so far.
  [[nodiscard]] const std::vector<double>& reached_at() const { return reached_at_; }
  [[nodiscard]] std::size_t given_up() const;
  [[nodiscard]] int detours() const { return detours_; }

 private:
  void blocked(const Vec3& tip);
  void advance(double t, bool reached);
  void reset_progress() { best_ = -1.0, stalled_s_ = 0.0; }

  std::vector<Vec3> targets_;
  double tolerance_;
  DwellTimer dwell_;
  ReachStyle rule_;
  Vec3 reference_ = Vec3::Zero();
  bool started_ = false;
  std::size_t next_ = 0;
  std::vector<Vec3> waypoints_;  // the detour still ahead, the nearest last (a stack)
  int tries_ = 0, detours_ = 0;
  double best_ = -1.0, stalled_s_ = 0.0;
  std::vector<double> reached_at_;
};

}  // namespace forcelink
