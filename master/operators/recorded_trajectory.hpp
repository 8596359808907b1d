#pragma once
// Replays a handle trajectory from a CSV file open loop: rows "t_s,x_m,y_m,z_m" (a header row naming them
// first), times strictly increasing, positions linearly interpolated at the control rate. Rendered forces
// are ignored — a recording cannot react — and the script is over after its last row.
#include <string>
#include <vector>

#include "master/devices/devices.hpp"

namespace forcelink::master {

/// The device kind's parameters (device.kind: recorded_trajectory).
struct RecordedTrajectorySettings {
  std::string trajectory_csv;
  template <class V>
  void visit(V& v) {
    v.path("trajectory_csv", trajectory_csv, "handle trajectory t_s,x_m,y_m,z_m");
  }
};

class RecordedTrajectory final : public Device, public Scenario {
 public:
  static Rig rig(const RecordedTrajectorySettings& settings, const DeviceContext& context);
  /// Throws DataError naming the file and line of a bad row.
  RecordedTrajectory(const std::string& csv_path, const DeviceLimits& limits);

  [[nodiscard]] std::string name() const override { return "recorded:" + path_; }
  [[nodiscard]] DeviceLimits limits() const override { return limits_; }
  [[nodiscard]] HandleState read() const override;
  void render(const Vec3& force, double dt) override;
  [[nodiscard]] bool finished() const override { return t_ > times_.back(); }

 private:
  std::string path_;
  DeviceLimits limits_;
  std::vector<double> times_;
  std::vector<Vec3> positions_;
  double t_ = 0.0;
  std::size_t cursor_ = 0;  // times_[cursor_] ≤ t_ < times_[cursor_ + 1]
};

}  // namespace forcelink::master
