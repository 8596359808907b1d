#pragma once
// The messages of protocol version 1, as plain structs. Field order here is the order on the wire
// (docs/PROTOCOL.md gives the byte tables). Vectors are 3 doubles (x, y, z) = (u1, u2, u3) of the seed.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "protocol/version.hpp"

namespace forcelink::protocol {

using Vec3 = std::array<double, 3>;

enum class MessageType : std::uint8_t {
  kHello = 1,
  kWelcome = 2,
  kReject = 3,
  kForceDemand = 4,
  kEnvFeedback = 5,
  kHeartbeat = 6,
  kBye = 7,
  kKeepAlive = 8,  ///< since 1.7
};

enum class Role : std::uint8_t { kController = 1, kObserver = 2 };
enum class Mode : std::uint8_t { kRealtime = 1, kLockstep = 2 };

enum class RejectCode : std::uint16_t {
  kIncompatibleVersion = 1,
  kControllerBusy = 2,
  kBadHandshake = 3,
  kUnsupported = 4,
  kShuttingDown = 5,
  kServerFull = 6,  ///< since 1.1: the connection or observer cap is reached
};

inline constexpr std::size_t kMaxNameBytes = 64;
inline constexpr std::size_t kMaxReasonBytes = 1024;
inline constexpr std::size_t kMaxParameters = 64;
/// No physical field may exceed this magnitude (SI units): a sanity bound, not a device limit.
inline constexpr double kMaxMagnitude = 1.0e6;
/// EnvFeedback::contact_obstacle when there is no contact detail.
inline constexpr std::uint16_t kNoObstacle = 0xFFFF;
inline constexpr std::uint32_t kNoDemandWait = 0xFFFFFFFF;

/// Client → server, first message. The version in it is the highest the client speaks.
struct Hello {
  ProtocolVersion version;
  Role role = Role::kController;
  Mode mode = Mode::kRealtime;
  double requested_rate_hz = 0.0;  ///< [Hz] 0 = the server's own rate
  std::string client_name;         ///< at most kMaxNameBytes of UTF-8
  friend bool operator==(const Hello&, const Hello&) = default;
};

/// Server → client, the answer to an accepted Hello.
struct Welcome {
  ProtocolVersion version;  ///< the version both use from now on
  std::uint64_t session_id = 0;
  std::uint64_t control_period_ns = 0;                     ///< [ns] the slave's tick
  std::string environment_name;                            ///< at most kMaxNameBytes
  std::vector<std::pair<std::string, double>> parameters;  ///< name (≤ kMaxNameBytes) → SI value
  friend bool operator==(const Welcome&, const Welcome&) = default;
};

/// The value of the Welcome's parameter `name` (the last, should it repeat), if it has one.
inline std::optional<double> welcome_parameter(const Welcome& w, std::string_view name) {
  std::optional<double> found;
  for (const auto& [k, v] : w.parameters)
    if (k == name) found = v;
  return found;
}

/// Server → client, the answer to a refused Hello; the connection closes after it.
struct Reject {
  RejectCode code = RejectCode::kBadHandshake;
  std::string reason;  ///< at most kMaxReasonBytes
  friend bool operator==(const Reject&, const Reject&) = default;
};

/// Master → slave, once per master tick: the force demand of eq. 1 or eq. 5 of seed 000.
struct ForceDemand {
  Vec3 force_n{};              ///< F_s [N] (1-DOF arm: x carries the torque [N·m])
  Vec3 master_position_m{};    ///< p_m [m] for logging (arm: x is the angle [rad])
  Vec3 master_velocity_mps{};  ///< v_m [m/s] for logging (arm: x is [rad/s])
  /// Since 1.4: W_in of the forward channel [J], the energy the master has put into it so far (with the
  /// coupling closed at the slave: into the whole link at the handle; docs/MODELS.md, "Passivity under
  /// delay"); 0 from an older peer.
  double energy_in_j = 0.0;
  /// Since 1.6 (the demand's flags byte, bit 1): the master's controller is engaged — it renders the coupling
  /// or the mapping's force, and a slave that closes the coupling itself applies it. Empty from an older
  /// peer, and when the sender does not say (then "F_s exactly zero" means not engaged, as before 1.6).
  std::optional<bool> engaged;
  friend bool operator==(const ForceDemand&, const ForceDemand&) = default;
};

/// Slave → master (and observers), once per slave tick.
struct EnvFeedback {
  Vec3 env_force_n{};         ///< F_e [N] (arm: x is the wall torque [N·m])
  Vec3 slave_position_m{};    ///< [m] (arm: x is the angle [rad])
  Vec3 slave_velocity_mps{};  ///< [m/s] (arm: x is [rad/s])
  bool in_contact = false;
  bool demand_zeroed = false;  ///< the slave's watchdog holds the demand at zero
  double depth_m = 0.0;        ///< [m] penetration below the surface, ≥ 0
  std::uint64_t slave_tick = 0;
  std::uint32_t echo_sequence = 0;      ///< sequence number of the last ForceDemand applied
  std::uint64_t echo_timestamp_ns = 0;  ///< its sender timestamp, echoed for round-trip time
  /// Flag bit 2 (since protocol 1.2): the model's state is not finite or beyond ±kMaxMagnitude (a diverging
  /// model, a broken sensor): the demand is held at zero and every quantity of this feedback is zero, not
  /// data.
  bool model_fault = false;
  /// Since protocol 1.3 (flag bit 3, and only with in_contact): which of the environment's obstacles the
  /// slave touches, by index (kNoObstacle: no detail, as from a 1.2 peer or a one-surface environment), and
  /// where [m], in the environment's frame — the deepest contact point of the 3-DOF arm.
  std::uint16_t contact_obstacle = kNoObstacle;
  Vec3 contact_point_m{};
  /// Since 1.4 (flag bit 4): the slave's side of the passivity observers [J] — W_in of the backward channel
  /// (the energy the slave has put into it) and W_out of the forward channel (what the slave has let out);
  /// with the coupling closed at the slave, its arm's port of the whole link. 0 from an older peer.
  double energy_in_j = 0.0;
  double energy_out_j = 0.0;
  /// Since 1.5 (flag bit 5): how long the echoed demand waited at the slave between its arrival and the
  /// tick that first applied it [ns], on the slave's clock — what a real-time master phase-locks its loop
  /// with (docs/LATENCY.md). kNoDemandWait: not sent (lockstep, a tick that applied no new demand, an older
  /// peer).
  std::uint32_t demand_wait_ns = kNoDemandWait;
  /// Since 1.7 (flag bit 6): the ticks the slave's passivity controller has damped F_s (τ_s) since this
  /// master's channels began, at most the slave tick — the slave's share of the summary's "TDPA damped N
  /// ticks", over a network too. 0: none (and not sent).
  std::uint32_t passivity_ticks = 0;
  friend bool operator==(const EnvFeedback&, const EnvFeedback&) = default;
};

struct Heartbeat {
  friend bool operator==(const Heartbeat&, const Heartbeat&) = default;
};

struct Bye {
  std::string reason;  ///< at most kMaxReasonBytes
  friend bool operator==(const Bye&, const Bye&) = default;
};

/// Since 1.8, at the end of a KeepAlive: the sample the sender last sent, whole — the deadbanded channel and
/// what rides with it (flags, depth, contact detail) — so that a sample whose own frame never left (the
/// real-time stream's newest frame replaces an unsent older one) still reaches the receiver with the next
/// keep-alive, and a receiver that holds nothing yet can start holding it. A master fills `value` (F_s) and
/// `engaged`; a slave the rest.
struct HeldSample {
  Vec3 value{};                   ///< F_s from a master, F_e from a slave [N] (arm: N·m)
  std::optional<bool> engaged;    ///< a master's engagement (the ForceDemand's flags, 1.6); empty from a slave
  bool in_contact = false;        ///< a slave's EnvFeedback flags, as that sample carried them
  bool demand_zeroed = false;
  bool model_fault = false;
  double depth_m = 0.0;                           ///< [m] ≥ 0; 0 from a master
  std::uint16_t contact_obstacle = kNoObstacle;   ///< only with in_contact
  Vec3 contact_point_m{};                         ///< [m]; 0 without a contact obstacle
  friend bool operator==(const HeldSample&, const HeldSample&) = default;
};

/// Since 1.7, either way, in a real-time session whose sender runs the perceptual deadband
/// (docs/DATA_REDUCTION.md): a tick that sends no new sample sends this at least every keep-alive interval.
/// It says the sender is alive and brings what is not the deadbanded channel up to date; the receiver keeps
/// holding the last ForceDemand's F_s (or EnvFeedback's F_e, contact and flags) — since 1.8 the one the
/// keep-alive carries. A master fills the master's fields and leaves the slave's at 0.
struct KeepAlive {
  Vec3 position_m{};    ///< p_m from a master, the slave's position from a slave [m] (arm: rad)
  Vec3 velocity_mps{};  ///< v_m, or the slave's velocity [m/s] (arm: rad/s)
  double energy_in_j = 0;   ///< the sender's W_in so far [J] (as its ForceDemand or EnvFeedback carries it)
  double energy_out_j = 0;  ///< a slave's W_out of the forward channel [J]; 0 from a master
  std::uint64_t slave_tick = 0;         ///< a slave's tick count; 0 from a master
  std::uint32_t echo_sequence = 0;      ///< a slave: the last master frame heard (sample or keep-alive)
  std::uint64_t echo_timestamp_ns = 0;  ///< a slave: that frame's timestamp, for the master's age
  std::uint32_t held_ticks = 0;         ///< the sender's ticks since the held sample was sent: its age
  std::uint32_t passivity_ticks = 0;    ///< a slave's, as its EnvFeedback carries it; 0 from a master
  /// Since 1.8: the held sample itself (empty from a 1.7 sender, and never encoded for a 1.7 peer).
  std::optional<HeldSample> sample;
  friend bool operator==(const KeepAlive&, const KeepAlive&) = default;
};

using Message = std::variant<Hello, Welcome, Reject, ForceDemand, EnvFeedback, Heartbeat, Bye, KeepAlive>;

MessageType type_of(const Message& m) noexcept;

}  // namespace forcelink::protocol
