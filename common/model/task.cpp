#include "common/model/task.hpp"

#include <cmath>

namespace forcelink {

double TaskConfig::perimeter() const {
  return TaskPath(path_m).perimeter();
}
Vec2 TaskConfig::point_at(double s) const {
  return TaskPath(path_m).point_at(s);
}
Vec2 TaskConfig::tangent_at(double s) const {
  return TaskPath(path_m).tangent_at(s);
}

TaskPath::TaskPath(const std::vector<Vec2>& corners) : corners_(corners) {
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    length_.push_back((corners_[(i + 1) % corners_.size()] - corners_[i]).norm());
    perimeter_ += length_.back();
  }
}

std::pair<std::size_t, double> TaskPath::locate(double s) const {
  s = std::fmod(s, perimeter_);
  if (s < 0) s += perimeter_;
  for (std::size_t i = 0; i < length_.size(); ++i) {
    if (s <= length_[i] || i + 1 == length_.size()) return {i, std::min(s, length_[i])};
    s -= length_[i];
  }
  return {0, 0.0};
}

Vec2 TaskPath::point_in(std::size_t i, double along) const {
  const Vec2 a = corners_[i], b = corners_[(i + 1) % corners_.size()];
  return length_[i] > 0 ? Vec2(a + (b - a) * (along / length_[i])) : a;
}

Vec2 TaskPath::tangent_of(std::size_t i) const {
  const Vec2 d = corners_[(i + 1) % corners_.size()] - corners_[i];
  return length_[i] > 0 ? Vec2(d.normalized()) : Vec2::Zero();
}

Vec2 TaskPath::point_at(double s) const {
  const auto [i, along] = locate(s);
  return point_in(i, along);
}

Vec2 TaskPath::tangent_at(double s) const { return tangent_of(locate(s).first); }

TaskPath::Place TaskPath::place_at(double s) const {
  const auto [i, along] = locate(s);
  return {point_in(i, along), tangent_of(i)};
}

}  // namespace forcelink
