#pragma once
// The Foxglove WebSocket protocol (foxglove.websocket.v1) on forcelink-view's socket, so a lab's Foxglove can
// plot the link and draw the scene (docs/VIEW.md). Pure: it builds the server's messages and judges the
// client's; view_server.cpp does the I/O. What is served:
//   /forcelink/slave   forcelink.SlaveState   the slave's feedback, in its units
//   /forcelink/forces  forcelink.Forces       F_e (and, from the master's view, F_s and the handle's force)
//   /forcelink/master  forcelink.MasterState  the master's tick (only when served by forcelink-master --view)
//   /forcelink/scene   foxglove.SceneUpdate   the environment, drawn in frame "world" (z up)
//   /tf                foxglove.FrameTransform world → slave_tip
// Everything is JSON (encoding "json", schemas as JSON Schema); no client publishing, no parameters.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "view/state_source.hpp"
#include "view/view_scene.hpp"

namespace forcelink::view::foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
inline constexpr std::size_t kMaxSubscriptions = 32;  ///< per client

enum class Channel : std::uint32_t { kSlave = 1, kForces = 2, kMaster = 3, kScene = 4, kTransform = 5 };

/// serverInfo; its metadata names the units of the slave's axes (x, y, z; "" for an axis not used).
std::string server_info(const std::string& name, const std::string& session_id, const AxisUnits& units);
/// The channels there are (the master's only with `with_master`), with their schemas.
std::string advertise(bool with_master);
std::string status(int level, const std::string& message);

/// One state's message payloads, by channel (kMaster absent without the master's part).
std::map<Channel, std::string> payloads(const ViewState& state, const ViewScene& scene,
                                        std::uint64_t time_ns);

/// Where the slave's tip is in the scene's frame "world" [m] (what /tf says; the OpenIGTLink bridge too).
Vec3 world_tip(const ViewState& state, const ViewScene& scene);

/// A Message Data frame (binary): opcode 1, subscription id, timestamp [ns] (little-endian), payload.
std::string message_data(std::uint32_t subscription, std::uint64_t time_ns, const std::string& payload);

/// One client's subscriptions, and what its text messages do to them.
class Client {
 public:
  explicit Client(bool with_master) : with_master_(with_master) {}
  struct Reply {
    std::vector<std::string> statuses;  ///< to send back (each a Status message)
    bool close = false;                 ///< the message was not a protocol message at all
  };
  Reply handle(const std::string& text);
  [[nodiscard]] const std::map<std::uint32_t, Channel>& subscriptions() const { return subscriptions_; }

 private:
  bool with_master_;
  std::map<std::uint32_t, Channel> subscriptions_;  // subscription id → channel
};

}  // namespace forcelink::view::foxglove
