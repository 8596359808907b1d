#pragma once
// What a view draws, once for the view's life: the slave's kind (from its Welcome, through the kinds' table,
// common/model/environment_kind.hpp), what its scene is drawn from, and the scene's fixed part. The page,
// Foxglove and the OpenIGTLink bridge all draw from this one description.
#include <string>
#include <utility>
#include <vector>

#include "common/model/environment_kind.hpp"
#include "view/state_source.hpp"

namespace forcelink::view {

struct ViewScene {
  std::string environment;  ///< the Welcome's name (a kind this build may not know)
  const EnvironmentKind* kind = &unknown_environment();
  SceneSetup setup;
  Scene fixed;

  ViewScene() = default;
  ViewScene(const protocol::Welcome& w, TaskConfig task, std::vector<Obstacle> obstacles)
      : environment(w.environment_name), kind(&environment_kind_of(w)) {
    setup.parameters = w.parameters;
    setup.task = std::move(task);
    setup.obstacles = std::move(obstacles);
    fixed = kind->fixed_scene(setup);
  }
  /// This state's moving part, with the tip.
  [[nodiscard]] Scene moving(const ViewState& s) const { return kind->moving_scene(s.slave, setup); }
  [[nodiscard]] AxisUnits units() const { return kind->units(setup.parameters); }
};

}  // namespace forcelink::view
