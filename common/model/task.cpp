#include "common/model/task.hpp"

#include <cmath>

namespace forcelink {

double TaskConfig::perimeter() const {
  double total = 0;
  for (std::size_t i = 0; i < path_m.size(); ++i)
    total += (path_m[(i + 1) % path_m.size()] - path_m[i]).norm();
  return total;
}

namespace {
// The segment index and the distance into it at arc length s.
std::pair<std::size_t, double> locate(const std::vector<Vec2>& path, double s, double perimeter) {
  s = std::fmod(s, perimeter);
  if (s < 0) s += perimeter;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double len = (path[(i + 1) % path.size()] - path[i]).norm();
    if (s <= len || i + 1 == path.size()) return {i, std::min(s, len)};
    s -= len;
  }
  return {0, 0.0};
}
}  // namespace

Vec2 TaskConfig::point_at(double s) const {
  const auto [i, along] = locate(path_m, s, perimeter());
  const Vec2 a = path_m[i], b = path_m[(i + 1) % path_m.size()];
  const double len = (b - a).norm();
  return len > 0 ? Vec2(a + (b - a) * (along / len)) : a;
}

Vec2 TaskConfig::tangent_at(double s) const {
  const auto [i, along] = locate(path_m, s, perimeter());
  (void)along;
  const Vec2 d = path_m[(i + 1) % path_m.size()] - path_m[i];
  return d.norm() > 0 ? Vec2(d.normalized()) : Vec2::Zero();
}

}  // namespace forcelink
