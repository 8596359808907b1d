#include "view/scene_json.hpp"

namespace forcelink::view {

namespace {
using nlohmann::json;

json v3(const Vec3& v) {
  return json::array({v.x(), v.y(), v.z()});
}

const char* kind_name(ShapeKind k) {
  switch (k) {
    case ShapeKind::kBox:
      return "box";
    case ShapeKind::kSphere:
      return "sphere";
    case ShapeKind::kLine:
      return "line";
    case ShapeKind::kLoop:
      return "loop";
    case ShapeKind::kArrow:
      return "arrow";
  }
  return "sphere";
}

json shape_json(const SceneShape& s) {
  json j = {{"kind", kind_name(s.kind)},
            {"color", json::array({s.color.r, s.color.g, s.color.b, s.color.a})}};
  if (s.kind == ShapeKind::kLine || s.kind == ShapeKind::kLoop) {
    json points = json::array();
    for (const Vec3& p : s.points) points.push_back(v3(p));
    j["points"] = std::move(points);
    j["thickness"] = s.thickness;
    return j;
  }
  j["at"] = v3(s.at);
  if (s.kind == ShapeKind::kArrow) {
    j["vector"] = v3(s.vector);
    return j;
  }
  j["size"] = v3(s.size);
  j["rotation"] = json::array({s.rotation.x(), s.rotation.y(), s.rotation.z(), s.rotation.w()});
  return j;
}
}  // namespace

json offers_json(const EnvironmentOffers& o) {
  return {{"skin_cut", o.skin_cut}, {"cartesian_tip", o.cartesian_tip}, {"arm_joints", o.arm_joints},
          {"reach_task", o.reach_task}};
}

json scene_json(const Scene& scene) {
  json bodies = json::array();
  for (const SceneBody& b : scene.bodies) {
    json shapes = json::array();
    for (const SceneShape& s : b.shapes) shapes.push_back(shape_json(s));
    bodies.push_back({{"id", b.id}, {"shapes", std::move(shapes)}});
  }
  return bodies;
}

json units_json(const AxisUnits& u) {
  return {{"position", u.position}, {"force", u.force}, {"depth", u.depth}};
}

json page_scene_json(const ViewScene& scene) {
  const SceneCamera& c = scene.kind->camera;
  return {{"units", units_json(scene.units())},
          {"fixed", scene_json(scene.fixed)},
          {"camera",
           {{"target", v3(c.target)},
            {"distance_m", c.distance_m},
            {"azimuth_rad", c.azimuth_rad},
            {"elevation_rad", c.elevation_rad}}},
          {"scale", scene.kind->view_scale},
          {"offers", offers_json(scene.kind->offers(scene.setup.parameters))},
          {"traces_contact", scene.kind->traces_contact}};
}

}  // namespace forcelink::view
