#pragma once
// What every program knows of an environment kind beside its model (docs/ARCHITECTURE.md, "Adding a kind"):
// the units of each axis, its scene, where its tip is, and what it offers a task — all read from the
// Welcome's parameters, so the master, the view, Foxglove, OpenIGTLink and the analysis need nothing but the
// kind's name and the Welcome. The slave's own registry (slave/environments.cpp) adds the model's factory and
// its config; this table is the part the other programs link. A kind unknown here (a newer slave) gets
// `unknown_environment()`: its axes unnamed, its tip drawn where its position says. Tests may add rows.
#include <array>
#include <deque>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "common/config/numbers.hpp"
#include "common/model/manipulator3.hpp"
#include "common/model/scene.hpp"
#include "common/model/task.hpp"
#include "protocol/messages.hpp"

namespace forcelink {

/// The units of the slave's position and force on each axis, and of its depth ("" : an axis not used).
struct AxisUnits {
  std::array<std::string, 3> position, force;
  std::string depth;
};

/// What a scene is drawn from beside the state: fixed for a view's life.
struct SceneSetup {
  config::NamedValues parameters;  ///< the Welcome's
  TaskConfig task;
  std::vector<Obstacle> obstacles;  ///< the slave config's, when a view is given it
};

/// What a task may ask of the slave's kind.
struct EnvironmentOffers {
  bool skin_cut = false;  ///< the scalpel task: the Welcome's parameters are the scripted operator's model
  bool cartesian_tip = false;  ///< demand and feedback are the tip's force and position in the base frame
  bool arm_joints = false;     ///< demand and feedback are a multi-joint arm's joints (no Cartesian handle)
  bool reach_task = false;     ///< its tip (`EnvironmentKind::tip`) moves among the reach task's targets
};

struct EnvironmentKind {
  std::string name;
  std::function<AxisUnits(const config::NamedValues& welcome)> units;
  std::function<EnvironmentOffers(const config::NamedValues& welcome)> offers;
  /// The slave's tip in the task's frame [m] for a position the slave reports (the reach analysis).
  std::function<Vec3(const Vec3& position, const config::NamedValues& welcome)> tip;
  std::function<Scene(const SceneSetup&)> fixed_scene;
  std::function<Scene(const protocol::EnvFeedback&, const SceneSetup&)> moving_scene;  ///< with the tip
  SceneCamera camera;
  double view_scale = 1.0;     ///< the page's drawing units a metre (its lights and grid are a few units)
  bool traces_contact = false;  ///< the page draws the tip's path while in contact (the scalpel's cut)
};

/// The table of kinds: the shipped ones (common/model/environment_kinds.cpp), and any a test adds.
class EnvironmentKindTable {
 public:
  /// The kind of that name, or `unknown_environment()`.
  [[nodiscard]] const EnvironmentKind& find(std::string_view name) const;
  [[nodiscard]] bool knows(std::string_view name) const;
  /// Adds a kind (tests); a name already taken is a programming error.
  void add(EnvironmentKind kind);

  static EnvironmentKindTable& instance();

 private:
  std::deque<EnvironmentKind> kinds_;  // a deque: adding a kind keeps references to the others valid
};

inline const EnvironmentKind& environment_kind_of(std::string_view name) {
  return EnvironmentKindTable::instance().find(name);
}
inline const EnvironmentKind& environment_kind_of(const protocol::Welcome& w) {
  return environment_kind_of(w.environment_name);
}

/// A kind this build does not know: units "", the tip at the position, a sphere there.
const EnvironmentKind& unknown_environment();

/// Text of a vector with its units per axis: "(0.1 rad, 0.2 rad, 0.05 m)"; unused axes left out.
std::string with_units(const Vec3& v, const std::array<std::string, 3>& units, int digits = 3);

}  // namespace forcelink
