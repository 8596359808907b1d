#pragma once
// The scene (common/model/scene.hpp) and the units as the page's JSON (docs/VIEW.md): the page draws these
// shapes as they come, so it knows no kind.
#include <nlohmann/json.hpp>

#include "view/view_scene.hpp"

namespace forcelink::view {

/// [{id, shapes: [{kind, at, size, rotation, points, vector, color, thickness}]}] — world frame, z up [m].
nlohmann::json scene_json(const Scene& scene);
/// {position: [...], force: [...], depth}: "" for an axis the kind does not use.
nlohmann::json units_json(const AxisUnits& units);
/// What the kind offers a task (EnvironmentOffers), by name.
nlohmann::json offers_json(const EnvironmentOffers& offers);
/// What the page needs of the kind once: units, the fixed bodies, the camera, its scale, the contact trace.
nlohmann::json page_scene_json(const ViewScene& scene);

}  // namespace forcelink::view
