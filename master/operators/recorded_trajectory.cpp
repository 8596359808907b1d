#include "master/operators/recorded_trajectory.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.hpp"

namespace forcelink::master {

Rig RecordedTrajectory::rig(const RecordedTrajectorySettings& settings, const DeviceContext& c) {
  if (settings.trajectory_csv.empty())
    throw ConfigError("device.trajectory_csv: a recorded_trajectory device needs a CSV file");
  return simulated_rig<RecordedTrajectory>(settings.trajectory_csv, c.limits);
}

RecordedTrajectory::RecordedTrajectory(const std::string& csv_path, const DeviceLimits& limits)
    : path_(csv_path), limits_(limits) {
  std::ifstream in(csv_path);
  if (!in) throw DataError(csv_path + ": cannot open trajectory file");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    if (number == 1 && line.find_first_of("0123456789") != 0 && line[0] != '-') continue;  // header row
    std::istringstream row(line);
    double v[4];
    char comma = 0;
    bool ok = static_cast<bool>(row >> v[0]);
    for (int i = 1; ok && i < 4; ++i) ok = static_cast<bool>(row >> comma >> v[i]) && comma == ',';
    if (!ok)
      throw DataError(csv_path + ":" + std::to_string(number) + ": expected 't_s,x_m,y_m,z_m', got '" + line +
                      "'");
    for (double x : v)
      if (!std::isfinite(x)) throw DataError(csv_path + ":" + std::to_string(number) + ": non-finite value");
    if (!times_.empty() && v[0] <= times_.back())
      throw DataError(csv_path + ":" + std::to_string(number) + ": time must increase, got " +
                      std::to_string(v[0]) + " after " + std::to_string(times_.back()));
    times_.push_back(v[0]);
    positions_.emplace_back(v[1], v[2], v[3]);
  }
  if (times_.size() < 2) throw DataError(csv_path + ": a trajectory needs at least two rows");
  t_ = times_.front();
}

HandleState RecordedTrajectory::read() const {
  const std::size_t i = cursor_;
  if (t_ >= times_.back()) return {positions_.back(), Vec3::Zero(), false};
  const double a = (t_ - times_[i]) / (times_[i + 1] - times_[i]);
  return {positions_[i] + a * (positions_[i + 1] - positions_[i]), Vec3::Zero(), false};
}

void RecordedTrajectory::render(const Vec3& /*force*/, double dt) {
  t_ += dt;
  while (cursor_ + 1 < times_.size() - 1 && times_[cursor_ + 1] <= t_) ++cursor_;
}

}  // namespace forcelink::master
