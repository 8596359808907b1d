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
const json kContactRed = rgba(1.0, 0.23, 0.19);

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

double parameter(const SceneSetup& s, const char* name, double fallback) {
  const auto it = s.parameters.find(name);
  return it == s.parameters.end() ? fallback : it->second;
}

/// The environment in frame "world" (z up) and where the slave's tip is in it.
struct Drawn {
  std::vector<Entity> entities;
  Vec3 tip = Vec3::Zero();
};

// Seed 000's scalpel: slave (u1 out of the skin, u2, u3) → world (u2, u3, u1), a rotation (det +1).
Drawn scalpel(const ViewState& s, const SceneSetup& setup, std::uint64_t ns) {
  Drawn d;
  const auto& p = s.slave.slave_position_m;
  d.tip = {p[1], p[2], p[0]};
  const auto& f = s.slave.env_force_n;
  std::vector<Vec3> surface, at_depth;
  for (const Vec2& c : setup.task.path_m) {
    surface.emplace_back(c.x(), c.y(), 0.0005);
    at_depth.emplace_back(c.x(), c.y(), -setup.task.desired_depth_m);
  }
  d.entities.emplace_back("skin", ns);
  d.entities.back().shape("cubes", {0, 0, -0.015}, {0.22, 0.16, 0.03}, rgba(0.85, 0.64, 0.54, 0.55));
  d.entities.emplace_back("path", ns);
  d.entities.back()
      .line(surface, rgba(0.25, 0.65, 1.0), true)
      .line(at_depth, rgba(0.56, 0.83, 1.0, 0.7), true, 1.5);
  d.entities.emplace_back("scalpel", ns);
  d.entities.back()
      .line({d.tip, d.tip + Vec3(0, 0, 0.03)}, s.slave.in_contact ? kContactRed : rgba(0.75, 0.78, 0.82),
            false, 4)
      .shape("spheres", d.tip, Vec3::Constant(0.004), rgba(0.9, 0.9, 0.9))
      .arrow(d.tip, {f[1], f[2], f[0]}, 0.01, rgba(1.0, 0.77, 0.0));
  return d;
}

// Seed 001's 1-DOF arm: the angle in the vertical x–z plane, a link drawn 1 m long, and its wall.
Drawn arm(const ViewState& s, const SceneSetup& setup, std::uint64_t ns) {
  Drawn d;
  const double q = s.slave.slave_position_m[0], wall = parameter(setup, "wall_angle_rad", 0.5);
  d.tip = {std::cos(q), 0, std::sin(q)};
  d.entities.emplace_back("wall", ns);
  d.entities.back().line({Vec3::Zero(), 1.3 * Vec3(std::cos(wall), 0, std::sin(wall))},
                         rgba(0.63, 0.27, 0.24), false, 6);
  d.entities.emplace_back("link", ns);
  d.entities.back()
      .line({Vec3::Zero(), d.tip}, s.slave.in_contact ? kContactRed : rgba(0.35, 0.63, 0.9), false, 8)
      .shape("spheres", Vec3::Zero(), Vec3::Constant(0.08), rgba(0.53, 0.53, 0.53));
  return d;
}

// Seed 001's 3-DOF arm in its base frame (docs/MODELS.md): joints (θ1, θ2, d3), or the tip itself in the
// Cartesian frame (the shoulder then from eq. 9's positive branch).
Drawn manipulator(const ViewState& s, const SceneSetup& setup, std::uint64_t ns) {
  Drawn d;
  const double d1 = parameter(setup, "base_height_m", 0.3), l2 = parameter(setup, "shoulder_offset_m", 0.05);
  const bool cartesian = parameter(setup, "cartesian_frame", 0) == 1;
  const auto& p = s.slave.slave_position_m;
  double t1 = p[0];
  if (cartesian) {
    t1 = std::atan2(p[1], p[0]) -
         std::atan2(l2, std::sqrt(std::max(p[0] * p[0] + p[1] * p[1] - l2 * l2, 0.0)));
    d.tip = to_vec(p);
  } else {
    const double t2 = p[1], d3 = p[2];
    d.tip = {std::cos(t1) * std::sin(t2) * d3 - std::sin(t1) * l2,
             std::sin(t1) * std::sin(t2) * d3 + std::cos(t1) * l2, std::cos(t2) * d3 + d1};
  }
  const Vec3 shoulder(-std::sin(t1) * l2, std::cos(t1) * l2, d1);
  const json obstacle_look = rgba(0.63, 0.27, 0.24, 0.45);
  d.entities.emplace_back("obstacles", ns);
  for (const Obstacle& o : setup.obstacles) {
    if (o.shape == ObstacleShape::kSphere)
      d.entities.back().shape("spheres", o.centre, Vec3::Constant(2 * o.radius_m), obstacle_look);
    else if (o.shape == ObstacleShape::kBox)
      d.entities.back().shape("cubes", o.centre, 2 * o.half_size, obstacle_look);
    else  // a plane: a thin slab on it, 0.6 m across
      d.entities.back().shape("cubes", o.centre, {0.6, 0.6, 0.002}, rgba(0.63, 0.27, 0.24, 0.25),
                              Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), o.normal.normalized()));
  }
  d.entities.emplace_back("targets", ns);
  for (const ReachTarget& t : setup.task.targets)
    d.entities.back().shape("spheres", t.at_m,
                            Vec3::Constant(2 * std::max(setup.task.target_tolerance_m, 0.005)),
                            rgba(0.25, 0.65, 1.0, 0.35));
  d.entities.emplace_back("arm", ns);
  Entity& a = d.entities.back();
  a.line({Vec3::Zero(), Vec3(0, 0, d1), shoulder, d.tip},
         s.slave.in_contact ? kContactRed : rgba(0.35, 0.63, 0.9), false, 8)
      .shape("spheres", d.tip, Vec3::Constant(0.024), rgba(0.91, 0.91, 0.91));
  if (s.slave.contact_obstacle != protocol::kNoObstacle)
    a.shape("spheres", to_vec(s.slave.contact_point_m), Vec3::Constant(0.03), kContactRed);
  if (cartesian) a.arrow(d.tip, to_vec(s.slave.env_force_n), 0.01, rgba(1.0, 0.77, 0.0));
  return d;
}

Drawn draw(const ViewState& s, const SceneSetup& setup, std::uint64_t ns) {
  if (setup.environment == "scalpel_skin") return scalpel(s, setup, ns);
  if (setup.environment == "manipulator3") return manipulator(s, setup, ns);
  return arm(s, setup, ns);  // arm1dof and analog_arm: one angle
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

std::string server_info(const std::string& name, const std::string& session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"metadata", {{"forcelink", "docs/VIEW.md"}}},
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

std::map<Channel, std::string> payloads(const ViewState& s, const SceneSetup& setup, std::uint64_t ns) {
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
  Drawn d = draw(s, setup, ns);
  json entities = json::array();
  for (Entity& e : d.entities) entities.push_back(std::move(e.j));
  out[Channel::kScene] = json{{"deletions", json::array()}, {"entities", entities}}.dump();
  out[Channel::kTransform] = json{{"timestamp", time_of(ns)},
                                  {"parent_frame_id", "world"},
                                  {"child_frame_id", "slave_tip"},
                                  {"translation", v3(d.tip)},
                                  {"rotation", quat(Eigen::Quaterniond::Identity())}}
                                 .dump();
  return out;
}

Vec3 world_tip(const ViewState& state, const SceneSetup& scene) {
  return draw(state, scene, 0).tip;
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
