// The shipped environment kinds' descriptions (common/model/environment_kind.hpp): units, what they offer a
// task, their tip and their scene, each from the model's own constants and the Welcome's parameters.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <stdexcept>

#include "common/model/environment_kind.hpp"
#include "common/model/manipulator3_kinematics.hpp"
#include "common/model/manipulator3_welcome.hpp"
#include "common/model/rotary_arm.hpp"

namespace forcelink {

namespace {

const Rgba kContactRed{1.0, 0.23, 0.19};
const Rgba kForceAmber{1.0, 0.77, 0.0};
const Rgba kLinkBlue{0.35, 0.63, 0.9};
const Rgba kSolidRed{0.63, 0.27, 0.24, 0.45};

AxisUnits all_axes(const char* position, const char* force) {
  return {{position, position, position}, {force, force, force}, position};
}
AxisUnits one_angle() {
  return {{"rad", "", ""}, {"N·m", "", ""}, "rad"};
}

// --- seed 000's scalpel: slave (u1 out of the skin, u2, u3) → world (u2, u3, u1), a rotation (det +1) ------
Vec3 scalpel_world(const protocol::Vec3& p) {
  return {p[1], p[2], p[0]};
}

Scene scalpel_fixed(const SceneSetup& setup) {
  Scene s;
  s.body("skin").box({0, 0, -0.015}, {0.22, 0.16, 0.03}, {0.85, 0.64, 0.54, 0.55});
  std::vector<Vec3> surface, at_depth;
  for (const Vec2& c : setup.task.path_m) {
    surface.emplace_back(c.x(), c.y(), 0.0005);
    at_depth.emplace_back(c.x(), c.y(), -setup.task.desired_depth_m);
  }
  s.body("path").line(surface, {0.25, 0.65, 1.0}, 3, true).line(at_depth, {0.56, 0.83, 1.0, 0.7}, 1.5, true);
  return s;
}

Scene scalpel_moving(const protocol::EnvFeedback& fb, const SceneSetup&) {
  Scene s;
  s.tip = scalpel_world(fb.slave_position_m);
  s.body("scalpel")
      .line({s.tip, s.tip + Vec3(0, 0, 0.03)}, fb.in_contact ? kContactRed : Rgba{0.75, 0.78, 0.82}, 4)
      .sphere(s.tip, 0.004, {0.9, 0.9, 0.9})
      .arrow(s.tip, scalpel_world(fb.env_force_n), 0.01, kForceAmber);
  return s;
}

EnvironmentKind scalpel_skin() {
  EnvironmentKind k;
  k.name = "scalpel_skin";
  k.units = [](const config::NamedValues&) { return all_axes("m", "N"); };
  k.offers = [](const config::NamedValues&) { return EnvironmentOffers{.skin_cut = true}; };
  k.tip = [](const Vec3& p, const config::NamedValues&) { return p; };  // the task's frame is the slave's
  k.fixed_scene = scalpel_fixed;
  k.moving_scene = scalpel_moving;
  k.camera = {Vec3::Zero(), 0.32, 0.9, 0.55};
  k.view_scale = 10;
  k.traces_contact = true;
  return k;
}

// --- seed 001's 1-DOF arm: the angle in the vertical x–z plane, a link drawn 1 m long ---------------------
constexpr double kDrawnLinkM = 1.0;  // the model has an angle, not a length: the drawing's

Vec3 link_tip(double angle) {
  return kDrawnLinkM * Vec3(std::cos(angle), 0, std::sin(angle));
}

Scene arm_moving(const protocol::EnvFeedback& fb, const SceneSetup&) {
  Scene s;
  s.tip = link_tip(fb.slave_position_m[0]);
  s.body("link")
      .line({Vec3::Zero(), s.tip}, fb.in_contact ? kContactRed : kLinkBlue, 8)
      .sphere(Vec3::Zero(), 0.08, {0.53, 0.53, 0.53});
  return s;
}

EnvironmentKind rotary_arm(std::string name) {
  EnvironmentKind k;
  k.name = std::move(name);
  k.units = [](const config::NamedValues&) { return one_angle(); };
  k.offers = [](const config::NamedValues&) { return EnvironmentOffers{}; };
  k.tip = [](const Vec3& p, const config::NamedValues&) { return link_tip(p.x()); };
  k.fixed_scene = [](const SceneSetup&) { return Scene{}; };  // a real arm: its surroundings are not modelled
  k.moving_scene = arm_moving;
  k.camera = {Vec3(0.4, 0, 0.2), 3.0, 0.0, 0.15};
  return k;
}

EnvironmentKind arm1dof() {
  EnvironmentKind k = rotary_arm("arm1dof");
  k.fixed_scene = [](const SceneSetup& setup) {
    // The wall where the model has it: the Welcome's angle, or the model's own default.
    const double wall = config::read_numbers<RotaryArmParams>(setup.parameters).wall_angle_rad;
    Scene s;
    s.body("wall").line({Vec3::Zero(), 1.3 * link_tip(wall)}, {0.63, 0.27, 0.24}, 6);
    return s;
  };
  return k;
}

// --- seed 001's 3-DOF arm in its base frame (docs/MODELS.md) ---------------------------------------------
/// The joints for a position: the joints themselves, or from the tip by eq. 9's positive branch (θ1 only:
/// what the drawing needs, the shoulder).
Vec3 joints_or_tip(const Manipulator3Welcome& w, const Vec3& p, Vec3& tip) {
  const Manipulator3Kinematics fk(w.geometry);
  if (!w.cartesian()) {
    tip = fk.tip(p);
    return p;
  }
  tip = p;
  const double l2 = w.geometry.shoulder_offset_m;
  const double t1 = std::atan2(p.y(), p.x()) -
                    std::atan2(l2, std::sqrt(std::max(p.x() * p.x() + p.y() * p.y() - l2 * l2, 0.0)));
  return {t1, 0, 0};
}

Scene manipulator_fixed(const SceneSetup& setup) {
  Scene s;
  SceneBody& obstacles = s.body("obstacles");
  for (const Obstacle& o : setup.obstacles) {
    if (o.shape == ObstacleShape::kSphere)
      obstacles.sphere(o.centre, 2 * o.radius_m, kSolidRed);
    else if (o.shape == ObstacleShape::kBox)
      obstacles.box(o.centre, 2 * o.half_size, kSolidRed);
    else  // a plane: a thin slab on it, 0.6 m across
      obstacles.box(o.centre, {0.6, 0.6, 0.002}, {0.63, 0.27, 0.24, 0.25},
                    Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), o.normal.normalized()));
  }
  SceneBody& targets = s.body("targets");
  for (const ReachTarget& t : setup.task.targets)
    targets.sphere(t.at_m, 2 * std::max(setup.task.target_tolerance_m, 0.005), {0.25, 0.65, 1.0, 0.35});
  return s;
}

Scene manipulator_moving(const protocol::EnvFeedback& fb, const SceneSetup& setup) {
  const auto w = config::read_numbers<Manipulator3Welcome>(setup.parameters);
  Scene s;
  const double t1 = joints_or_tip(w, to_vec(fb.slave_position_m), s.tip).x();
  const double d1 = w.geometry.base_height_m, l2 = w.geometry.shoulder_offset_m;
  const Vec3 shoulder(-std::sin(t1) * l2, std::cos(t1) * l2, d1);
  SceneBody& arm = s.body("arm");
  arm.line({Vec3::Zero(), Vec3(0, 0, d1), shoulder, s.tip}, fb.in_contact ? kContactRed : kLinkBlue, 8)
      .sphere(s.tip, 0.024, {0.91, 0.91, 0.91});
  if (fb.contact_obstacle != protocol::kNoObstacle) arm.sphere(to_vec(fb.contact_point_m), 0.03, kContactRed);
  if (w.cartesian()) arm.arrow(s.tip, to_vec(fb.env_force_n), 0.01, kForceAmber);
  return s;
}

EnvironmentKind manipulator3() {
  EnvironmentKind k;
  k.name = "manipulator3";
  k.units = [](const config::NamedValues& welcome) {
    if (config::read_numbers<Manipulator3Welcome>(welcome).cartesian()) return all_axes("m", "N");
    return AxisUnits{{"rad", "rad", "m"}, {"N·m", "N·m", "N"}, "m"};
  };
  k.offers = [](const config::NamedValues& welcome) {
    const bool cartesian = config::read_numbers<Manipulator3Welcome>(welcome).cartesian();
    return EnvironmentOffers{.cartesian_tip = cartesian, .arm_joints = !cartesian, .reach_task = true};
  };
  k.tip = [](const Vec3& p, const config::NamedValues& welcome) {
    Vec3 tip;
    joints_or_tip(config::read_numbers<Manipulator3Welcome>(welcome), p, tip);
    return tip;
  };
  k.fixed_scene = manipulator_fixed;
  k.moving_scene = manipulator_moving;
  k.camera = {Vec3(0.16, 0, 0.08), 0.9, 0.9, 0.55};
  k.view_scale = 5;
  return k;
}

EnvironmentKind unknown() {
  EnvironmentKind k;
  k.name = "";
  k.units = [](const config::NamedValues&) { return AxisUnits{}; };
  k.offers = [](const config::NamedValues&) { return EnvironmentOffers{}; };
  k.tip = [](const Vec3& p, const config::NamedValues&) { return p; };
  k.fixed_scene = [](const SceneSetup&) { return Scene{}; };
  k.moving_scene = [](const protocol::EnvFeedback& fb, const SceneSetup&) {
    Scene s;
    s.tip = to_vec(fb.slave_position_m);
    s.body("tip").sphere(s.tip, 0.02, fb.in_contact ? kContactRed : kLinkBlue);
    return s;
  };
  return k;
}

}  // namespace

const EnvironmentKind& unknown_environment() {
  static const EnvironmentKind k = unknown();
  return k;
}

EnvironmentKindTable& EnvironmentKindTable::instance() {
  static EnvironmentKindTable table = [] {
    EnvironmentKindTable t;
    for (EnvironmentKind k : {scalpel_skin(), arm1dof(), rotary_arm("analog_arm"), manipulator3()})
      t.add(std::move(k));
    return t;
  }();
  return table;
}

const EnvironmentKind& EnvironmentKindTable::find(std::string_view name) const {
  for (const auto& k : kinds_)
    if (k.name == name) return k;
  return unknown_environment();
}

bool EnvironmentKindTable::knows(std::string_view name) const {
  return &find(name) != &unknown_environment();
}

void EnvironmentKindTable::add(EnvironmentKind kind) {
  if (kind.name.empty() || knows(kind.name))
    throw std::logic_error("environment kind '" + kind.name + "' is unnamed or registered twice");
  kinds_.push_back(std::move(kind));
}

std::string with_units(const Vec3& v, const std::array<std::string, 3>& units, int digits) {
  std::string out;
  for (int i = 0; i < 3; ++i) {
    if (units[i].empty() && !(units[0].empty() && units[1].empty() && units[2].empty())) continue;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f%s%s", digits, v[i], units[i].empty() ? "" : " ", units[i].c_str());
    out += (out.empty() ? "" : ", ") + std::string(buf);
  }
  return "(" + out + ")";
}

}  // namespace forcelink
