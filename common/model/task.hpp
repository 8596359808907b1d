#pragma once
// A task as a file (configs/tasks/), shared by the scripted operators, who do it, and by the analysis, which
// measures against it — never constants in code. Two kinds:
// - seed 000's cut (Fig. 7): a closed path of straight lines on the skin (the u2–u3 plane), followed
//   `rounds` times at a desired depth below the surface;
// - seed 001's reach: targets in the 3-DOF arm's base frame, each reached when the tip stays within the
//   tolerance for the dwell, in order, among obstacles the operator is not told of.
#include <utility>
#include <vector>

#include "common/config/schema.hpp"
#include "common/types.hpp"

namespace forcelink {

struct ReachTarget {
  Vec3 at_m = Vec3(0.25, 0.05, 0.10);  ///< [m] in the arm's base frame

  template <class V>
  void visit(V& v) {
    v.vec3("at_m", at_m, config::between(-10, 10), "where the tip should go [m]");
  }
};

struct TaskConfig {
  std::vector<Vec2> path_m{
      {-0.06, -0.04}, {0.06, -0.04}, {0.06, 0.04}, {-0.06, 0.04}};  ///< corners (u2, u3) [m]
  int rounds = 3;
  double desired_depth_m = 0.003;   ///< [m] below the surface
  double error_threshold_m = 0.03;  ///< [m] d above this is an error excursion (seed 000, Fig. 11)
  double max_duration_s = 180.0;    ///< [s] a trial not finished by then is reported as unfinished
  double lost_control_distance_m =
      0.5;                           ///< [m] a scalpel this far from the path ends the trial: control lost
  std::vector<ReachTarget> targets;  ///< the reach task's, in order (empty: not a reach task)
  double target_tolerance_m = 0.01;  ///< [m] a target is reached within this of the tip...
  double target_dwell_s = 0.2;       ///< [s] ...for this long

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.points2("path_m", path_m, 2, "corners of the closed path on the skin, (u2, u3) [m]");
    v.integer("rounds", rounds, 1, 1000, "times the path is followed");
    v.number("desired_depth_m", desired_depth_m, non_negative(0.1), "desired depth below the surface [m]");
    v.number("error_threshold_m", error_threshold_m, positive(1),
             "path distance that counts as an error [m]");
    v.number("max_duration_s", max_duration_s, positive(3600), "time limit of one trial [s]");
    v.number("lost_control_distance_m", lost_control_distance_m, positive(100),
             "distance from the path that ends a trial as lost control [m]");
    v.list("targets", targets, 0, "reach task: the points the arm's tip goes to, in order");
    v.number("target_tolerance_m", target_tolerance_m, positive(1),
             "reach task: distance counted as reached [m]");
    v.number("target_dwell_s", target_dwell_s, non_negative(60), "reach task: time to stay within it [s]");
  }

  /// [m] length of one round.
  [[nodiscard]] double perimeter() const;
  /// The point at arc length s [m] along the path (wrapping every round), and the unit tangent there.
  [[nodiscard]] Vec2 point_at(double s) const;
  [[nodiscard]] Vec2 tangent_at(double s) const;
};

/// A task's path with its segments' lengths worked out once: what an operator asks of it every tick
/// (TaskConfig's point_at and tangent_at measured every segment again on each call, a sixth of an in-process
/// replay's time). The same arithmetic in the same order, so the same bits as TaskConfig's.
class TaskPath {
 public:
  explicit TaskPath(const std::vector<Vec2>& corners);
  [[nodiscard]] double perimeter() const { return perimeter_; }
  [[nodiscard]] Vec2 point_at(double s) const;
  [[nodiscard]] Vec2 tangent_at(double s) const;
  struct Place {
    Vec2 point;    ///< [m] point_at(s)
    Vec2 tangent;  ///< tangent_at(s)
  };
  /// Both at once, the segment found once: the same bits as the two calls.
  [[nodiscard]] Place place_at(double s) const;

 private:
  /// The segment index and the distance into it at arc length s.
  [[nodiscard]] std::pair<std::size_t, double> locate(double s) const;
  [[nodiscard]] Vec2 point_in(std::size_t segment, double along) const;
  [[nodiscard]] Vec2 tangent_of(std::size_t segment) const;
  std::vector<Vec2> corners_;
  std::vector<double> length_;  // [m] of segment i, from corner i to the next
  double perimeter_ = 0.0;      // [m]
};

}  // namespace forcelink
