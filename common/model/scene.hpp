#pragma once
// A scene: what a view draws of the slave, as plain shapes in one frame, "world" (z up) [m]. An environment
// kind builds it from the model's own constants and the Welcome (common/model/environment_kind.hpp); the
// browser's page and Foxglove's /forcelink/scene both draw this one description, so a kind is drawn once.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/types.hpp"

namespace forcelink {

struct Rgba {
  double r = 1, g = 1, b = 1, a = 1;
};

enum class ShapeKind { kBox, kSphere, kLine, kLoop, kArrow };

/// One shape. Box and sphere: centred at `at`, `size` across [m] (a sphere's x is its diameter), turned by
/// `rotation`. Line and loop: through `points` [m], `thickness` [px]. Arrow: from `at` along `vector` [m].
struct SceneShape {
  ShapeKind kind = ShapeKind::kSphere;
  Vec3 at = Vec3::Zero();
  Vec3 size = Vec3::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  std::vector<Vec3> points;
  Vec3 vector = Vec3::Zero();
  Rgba color;
  double thickness = 3;
};

/// A named group of shapes (Foxglove's entity, the page's group).
struct SceneBody {
  std::string id;
  std::vector<SceneShape> shapes;

  SceneBody& box(const Vec3& at, const Vec3& size, Rgba c,
                 const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
    SceneShape& s = add(ShapeKind::kBox, c);
    s.at = at, s.size = size, s.rotation = q;
    return *this;
  }
  SceneBody& sphere(const Vec3& at, double diameter, Rgba c) {
    SceneShape& s = add(ShapeKind::kSphere, c);
    s.at = at, s.size = Vec3::Constant(diameter);
    return *this;
  }
  SceneBody& line(std::vector<Vec3> points, Rgba c, double thickness = 3, bool loop = false) {
    SceneShape& s = add(loop ? ShapeKind::kLoop : ShapeKind::kLine, c);
    s.points = std::move(points), s.thickness = thickness;
    return *this;
  }
  /// An arrow for a force [N], `m_per_n` long per newton; none for a force too small to see.
  SceneBody& arrow(const Vec3& at, const Vec3& force, double m_per_n, Rgba c) {
    if (force.norm() * m_per_n < 1e-6) return *this;
    SceneShape& s = add(ShapeKind::kArrow, c);
    s.at = at, s.vector = force * m_per_n;
    return *this;
  }

 private:
  SceneShape& add(ShapeKind kind, Rgba color) {
    shapes.emplace_back();
    shapes.back().kind = kind;
    shapes.back().color = color;
    return shapes.back();
  }
};

/// How a viewer first looks at the scene: at `target` from `distance_m` away, `azimuth_rad` about z and
/// `elevation_rad` above the x–y plane.
struct SceneCamera {
  Vec3 target = Vec3::Zero();
  double distance_m = 1.0, azimuth_rad = 0.0, elevation_rad = 0.5;
};

/// The fixed part (drawn once: surfaces, walls, obstacles, targets) or the moving part (each state) of a
/// scene, and where the slave's tip is in it [m].
struct Scene {
  std::vector<SceneBody> bodies;
  Vec3 tip = Vec3::Zero();
  SceneBody& body(std::string id) {
    bodies.push_back({std::move(id), {}});
    return bodies.back();
  }
};

}  // namespace forcelink
