#include "view/foxglove.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

namespace forcelink::view::foxglove {

using nlohmann::json;

namespace {

// --- JSON Schema, as compact as the messages ------------------------------------------------------------
json number() {
  return {{"type", "number"}};
}
json integer() {
  return {{"type", "integer"}};
}
json boolean() {
  return {{"type", "boolean"}};
}
json text() {
  return {{"type", "string"}};
}
json object(json properties) {
  json required = json::array();
  for (const auto& [k, v] : properties.items()) required.push_back(k);
  return {{"type", "object"}, {"properties", std::move(properties)}, {"required", std::move(required)}};
}
json array_of(json items) {
  return {{"type", "array"}, {"items", std::move(items)}};
}
json vector3_schema() {
  return object({{"x", number()}, {"y", number()}, {"z", number()}});
}
json time_schema() {
  return object({{"sec", integer()}, {"nsec", integer()}});
}
json pose_schema() {
  return object(
      {{"position", vector3_schema()},
       {"orientation", object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}})}});
}
json color_schema() {
  return object({{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}});
}

json slave_schema() {
  return object({{"tick", integer()},
                 {"position", vector3_schema()},
                 {"velocity", vector3_schema()},
                 {"env_force", vector3_schema()},
                 {"contact", boolean()},
                 {"depth_m", number()},
                 {"demand_zeroed", boolean()},
                 {"model_fault", boolean()},
                 {"obstacle", integer()},
                 {"contact_point", vector3_schema()},
                 {"connected", boolean()}});
}
json forces_schema(bool with_master) {
  json p = {{"env", vector3_schema()}, {"env_norm", number()}};
  if (with_master) p["demand"] = vector3_schema(), p["operator"] = vector3_schema();
  return object(p);
}
json master_schema() {
  return object({{"t_s", number()},
                 {"handle_position", vector3_schema()},
                 {"handle_velocity", vector3_schema()},
                 {"demand", vector3_schema()},
                 {"operator_force", vector3_schema()},
                 {"engagement", text()},
                 {"saturated", boolean()},
                 {"link_ok", boolean()},
                 {"rtt_us", number()},
                 {"age_us", number()},
                 {"missed", integer()}});
}
/// foxglove.SceneUpdate, the part forcelink fills (the standard schema's fields by their standard names).
json scene_schema() {
  const json line = object({{"type", integer()},
                            {"pose", pose_schema()},
                            {"thickness", number()},
                            {"scale_invariant", boolean()},
                            {"points", array_of(vector3_schema())},
                            {"color", color_schema()},
                            {"colors", array_of(color_schema())},
                            {"indices", array_of(integer())}});
  const json shape = object({{"pose", pose_schema()}, {"size", vector3_schema()}, {"color", color_schema()}});
  const json arrow = object({{"pose", pose_schema()},
                             {"shaft_length", number()},
                             {"shaft_diameter", number()},
                             {"head_length", number()},
                             {"head_diameter", number()},
                             {"color", color_schema()}});
  json entity = object({{"timestamp", time_schema()},
                        {"frame_id", text()},
                        {"id", text()},
                        {"lifetime", time_schema()},
                        {"frame_locked", boolean()},
                        {"metadata", array_of(object({{"key", text()}, {"value", text()}}))},
                        {"arrows", array_of(arrow)},
                        {"cubes", array_of(shape)},
                        {"spheres", array_of(shape)},
                        {"cylinders", array_of(json::object())},
                        {"lines", array_of(line)},
                        {"triangles", array_of(json::object())},
                        {"texts", array_of(json::object())},
                        {"models", array_of(json::object())}});
  return object(
      {{"deletions", array_of(object({{"timestamp", time_schema()}, {"type", integer()}, {"id", text()}}))},
       {"entities", array_of(entity)}});
}
json transform_schema() {
  return object({{"timestamp", time_schema()},
                 {"parent_frame_id", text()},
                 {"child_frame_id", text()},
                 {"translation", vector3_schema()},
                 {"rotation", object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}})}});
}

// --- message parts -------------------------------------------------------------------------------------
json v3(const Vec3& v) {
  return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}};
}
json v3(const protocol::Vec3& v) {
  return {{"x", v[0]}, {"y", v[1]}, {"z", v[2]}};
}
json time_of(std::uint64_t ns) {
  return {{"sec", ns / 1'000'000'000}, {"nsec", ns % 1'000'000'000}};
}
json quat(const Eigen::Quaterniond& q) {
  return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}};
}
json pose(const Vec3& at, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return {{"position", v3(at)}, {"orientation", quat(q)}};
}
json rgba(double r, double g, double b, double a = 1.0) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}

struct Entity {
  json j;
  Entity(const std::string& id, std::uint64_t ns)
      : j({{"timestamp", time_of(ns)},
           {"frame_id", "world"},
           {"id", id},
           {"lifetime", time_of(0)},
           {"frame_locked", false},
           {"metadata", json::array()},
           {"arrows", json::array()},
           {"cubes", json::array()},
           {"spheres", json::array()},
           {"cylinders", json::array()},
           {"lines", json::array()},
           {"triangles", json::array()},
           {"texts", json::array()},
           {"models", json::array()}}) {}
  Entity& line(const std::vector<Vec3>& points, const json& color, bool loop = false, double thickness = 3) {
    json pts = json::array();
    for (const Vec3& p : points) pts.push_back(v3(p));
    j["lines"].push_back({{"type", loop ? 1 : 0},
                          {"pose", pose(Vec3::Zero())},
                          {"thickness", thickness},
                          {"scale_invariant", true},
                          {"points", pts},
                          {"color", color},
                          {"colors", json::array()},
                          {"indices", json::array()}});
    return *this;
  }
  Entity& shape(const char* kind, const Vec3& at, const Vec3& size, const json& color,
                const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
    j[kind].push_back({{"pose", pose(at, q)}, {"size", v3(size)}, {"color", color}});
    return *this;
  }
  /// An arrow from `at` along `force` [N], `m_per_n` long per newton (none for a zero force).
  Entity& arrow(const Vec3& at, const Vec3& force, double m_per_n, const json& color) {
    const double length = force.norm() * m_per_n;
    if (length < 1e-6) return *this;
    const auto q = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitX(), force.normalized());
    j["arrows"].push_back({{"pose", pose(at, q)},
                           {"shaft_length", 0.8 * length},
                           {"shaft_diameter", 0.004},
                           {"head_length", 0.2 * length},
                           {"head_diameter", 0.01},
                           {"color", color}});
    return *this;
  }
};

/// A shape of the scene (common/model/scene.hpp) into the entity's list of its kind.
void add_shape(Entity& e, const SceneShape& shape) {
  const json color = rgba(shape.color.r, shape.color.g, shape.color.b, shape.color.a);
  switch (shape.kind) {
    case ShapeKind::kBox:
      e.shape("cubes", shape.at, shape.size, color, shape.rotation);
      break;
    case ShapeKind::kSphere:
      e.shape("spheres", shape.at, shape.size, color, shape.rotation);
      break;
    case ShapeKind::kLine:
    case ShapeKind::kLoop:
      e.line(shape.points, color, shape.kind == ShapeKind::kLoop, shape.thickness);
      break;
    case ShapeKind::kArrow:
      e.arrow(shape.at, shape.vector, 1.0, color);
      break;
  }
}

void add_bodies(json& entities, const Scene& scene, std::uint64_t ns) {
  for (const SceneBody& body : scene.bodies) {
    Entity e(body.id, ns);
    for (const SceneShape& shape : body.shapes) add_shape(e, shape);
    entities.push_back(std::move(e.j));
  }
}

struct ChannelInfo {
  Channel id;
  const char* topic;
  const char* schema_name;
};
constexpr ChannelInfo kChannels[] = {
    {Channel::kSlave, "/forcelink/slave", "forcelink.SlaveState"},
    {Channel::kForces, "/forcelink/forces", "forcelink.Forces"},
    {Channel::kMaster, "/forcelink/master", "forcelink.MasterState"},
    {Channel::kScene, "/forcelink/scene", "foxglove.SceneUpdate"},
    {Channel::kTransform, "/tf", "foxglove.FrameTransform"},
};

}  // namespace

std::string server_info(const std::string& name, const std::string& session_id, const AxisUnits& units) {
  const auto joined = [](const std::array<std::string, 3>& axes) {
    return axes[0] + "," + axes[1] + "," + axes[2];
  };
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"metadata",
               {{"forcelink", "docs/VIEW.md"},
                {"position_units", joined(units.position)},
                {"force_units", joined(units.force)},
                {"depth_unit", units.depth}}},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise(bool with_master) {
  json channels = json::array();
  for (const ChannelInfo& c : kChannels) {
    if (c.id == Channel::kMaster && !with_master) continue;
    const json schema = c.id == Channel::kSlave    ? slave_schema()
                        : c.id == Channel::kForces ? forces_schema(with_master)
                        : c.id == Channel::kMaster ? master_schema()
                        : c.id == Channel::kScene  ? scene_schema()
                                                   : transform_schema();
    channels.push_back({{"id", static_cast<std::uint32_t>(c.id)},
                        {"topic", c.topic},
                        {"encoding", "json"},
                        {"schemaName", c.schema_name},
                        {"schema", schema.dump()},
                        {"schemaEncoding", "jsonschema"}});
  }
  return json{{"op", "advertise"}, {"channels", channels}}.dump();
}

std::string status(int level, const std::string& message) {
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump();
}

std::map<Channel, std::string> payloads(const ViewState& s, const ViewScene& setup, std::uint64_t ns) {
  std::map<Channel, std::string> out;
  const protocol::EnvFeedback& fb = s.slave;
  out[Channel::kSlave] = json{
      {"tick", fb.slave_tick},
      {"position", v3(fb.slave_position_m)},
      {"velocity", v3(fb.slave_velocity_mps)},
      {"env_force", v3(fb.env_force_n)},
      {"contact", fb.in_contact},
      {"depth_m", fb.depth_m},
      {"demand_zeroed", fb.demand_zeroed},
      {"model_fault", fb.model_fault},
      {"obstacle", fb.contact_obstacle == protocol::kNoObstacle ? -1 : fb.contact_obstacle},
      {"contact_point", v3(fb.contact_point_m)},
      {"connected",
       s.slave_connected}}.dump();
  json forces = {{"env", v3(fb.env_force_n)}, {"env_norm", to_vec(fb.env_force_n).norm()}};
  if (s.has_master) {
    const TrialRow& m = s.master;
    forces["demand"] = v3(m.demand_n);
    forces["operator"] = v3(m.operator_force_n);
    out[Channel::kMaster] = json{
        {"t_s", m.t_s},
        {"handle_position", v3(m.master_position_m)},
        {"handle_velocity", v3(m.master_velocity_mps)},
        {"demand", v3(m.demand_n)},
        {"operator_force", v3(m.operator_force_n)},
        {"engagement", engagement_name(m.engagement)},
        {"saturated", m.saturated != 0},
        {"link_ok", m.link_ok != 0},
        {"rtt_us", m.rtt_us},
        {"age_us", m.age_us},
        {"missed", m.missed}}.dump();
  }
  out[Channel::kForces] = forces.dump();
  const Scene moving = setup.moving(s);
  json entities = json::array();
  add_bodies(entities, setup.fixed, ns);
  add_bodies(entities, moving, ns);
  out[Channel::kScene] = json{{"deletions", json::array()}, {"entities", entities}}.dump();
  out[Channel::kTransform] = json{{"timestamp", time_of(ns)},
                                  {"parent_frame_id", "world"},
                                  {"child_frame_id", "slave_tip"},
                                  {"translation", v3(moving.tip)},
                                  {"rotation", quat(Eigen::Quaterniond::Identity())}}
                                 .dump();
  return out;
}

Vec3 world_tip(const ViewState& state, const ViewScene& scene) {
  return scene.moving(state).tip;
}

std::string message_data(std::uint32_t subscription, std::uint64_t time_ns, const std::string& payload) {
  std::string out(13 + payload.size(), '\0');
  out[0] = 0x01;
  for (int i = 0; i < 4; ++i) out[1 + i] = static_cast<char>((subscription >> (8 * i)) & 0xFF);
  for (int i = 0; i < 8; ++i) out[5 + i] = static_cast<char>((time_ns >> (8 * i)) & 0xFF);
  out.replace(13, payload.size(), payload);
  return out;
}

Client::Reply Client::handle(const std::string& text) {
  Reply r;
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string()) {
    r.statuses.push_back(status(2, "not a Foxglove message (a JSON object with an \"op\")"));
    r.close = true;
    return r;
  }
  const std::string op = j["op"];
  const auto id_of = [](const json& v, std::uint32_t& out) {
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() > UINT32_MAX) return false;
    out = static_cast<std::uint32_t>(v.get<std::uint64_t>());
    return true;
  };
  if (op == "subscribe") {
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array()) {
      r.statuses.push_back(status(2, "subscribe without a subscriptions list"));
      return r;
    }
    for (const json& s : j["subscriptions"]) {
      std::uint32_t id = 0, channel = 0;
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !id_of(s["id"], id) ||
          !id_of(s["channelId"], channel)) {
        r.statuses.push_back(status(2, "a subscription without a numeric id and channelId: " + s.dump()));
        continue;
      }
      const bool known =
          channel >= 1 && channel <= 5 && (with_master_ || static_cast<Channel>(channel) != Channel::kMaster);
      if (!known) {
        r.statuses.push_back(status(2, "subscription " + std::to_string(id) + ": no channel " +
                                           std::to_string(channel) + " is advertised"));
      } else if (subscriptions_.count(id)) {
        r.statuses.push_back(status(2, "subscription id " + std::to_string(id) + " is already in use"));
      } else if (subscriptions_.size() >= kMaxSubscriptions) {
        r.statuses.push_back(status(2, "more than " + std::to_string(kMaxSubscriptions) + " subscriptions"));
      } else {
        subscriptions_[id] = static_cast<Channel>(channel);
      }
    }
  } else if (op == "unsubscribe") {
    if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array()) {
      r.statuses.push_back(status(2, "unsubscribe without a subscriptionIds list"));
      return r;
    }
    for (const json& v : j["subscriptionIds"]) {
      std::uint32_t id = 0;
      if (!id_of(v, id) || !subscriptions_.erase(id))
        r.statuses.push_back(status(1, "unsubscribe: no subscription " + v.dump()));
    }
  } else {
    r.statuses.push_back(
        status(1, "op \"" + op + "\" is not supported (this server advertises no capabilities)"));
  }
  return r;
}

}  // namespace forcelink::view::foxglove
