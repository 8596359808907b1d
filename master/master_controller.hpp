#pragma once
// One master tick as a pure step (no clock, no socket, no device I/O): the handle's state, the latest
// feedback, the link's health and dt in; the demand for the slave and the force for the device out —
// libfranka's `command = f(state, period)`. The loop reads the device and renders what this returns.
// Engagement is an explicit state machine (after dVRK's teleoperation component):
//   disabled ──link healthy──► aligning ──handle neutral──► enabled
//      ▲                          │                           │
//      └── link lost, feedback stale (watchdog), device not ready ◄┘
// Disabled and aligning send zero demand and render zero force; "neutral" means the demand the mapping would
// send is below engage_below — for position-force the handle is near the centre, for velocity-force at rest —
// so the slave never jumps when the link comes back.
#include <cstdint>

#include "common/model/passivity.hpp"
#include "master/device.hpp"
#include "master/mapping.hpp"
#include "master/velocity_estimator.hpp"

namespace forcelink::master {

enum class Engagement : std::uint8_t { kDisabled = 0, kAligning = 1, kEnabled = 2 };

struct MasterTick {
  protocol::ForceDemand demand;        ///< what goes to the slave (F_s, p_m, v_m)
  Vec3 operator_force = Vec3::Zero();  ///< F_m after saturation [N]
  Vec3 render_force = Vec3::Zero();    ///< what the device renders: −F_m [N]
  Engagement engagement = Engagement::kDisabled;
  bool saturated = false;      ///< |F_m| was cut to the device's maximum this tick
  double passivity_alpha = 0;  ///< the backward channel's passivity damping this tick [N·s/m]
};

/// The link's energy as the master last knew it (docs/MODELS.md, "Passivity under delay") [J].
struct LinkEnergy {
  double forward_in = 0;    ///< W_in of F_s, the master's
  double forward_out = 0;   ///< W_out of F_s, the slave's (from its latest feedback)
  double backward_in = 0;   ///< W_in of F_e, the slave's (from its latest feedback)
  double backward_out = 0;  ///< W_out of F_e, the master's
  /// What the link made beyond what it was given, both channels: ≤ 0 for a passive link.
  [[nodiscard]] double created() const { return (forward_out - forward_in) + (backward_out - backward_in); }
};

class MasterController {
 public:
  MasterController(const MappingConfig& mapping, const DeviceLimits& limits,
                   PassivityMode passivity = PassivityMode::kNone);

  /// link_ok: the feedback is younger than the watchdog. Pure but for the controller's own state
  /// (engagement, the velocity estimate, counters).
  MasterTick step(const HandleState& handle, const protocol::EnvFeedback& feedback, bool link_ok,
                  double dt) noexcept;

  [[nodiscard]] std::uint64_t saturations() const noexcept { return saturations_; }
  [[nodiscard]] std::uint64_t watchdog_trips() const noexcept { return watchdog_trips_; }
  [[nodiscard]] std::uint64_t engagements() const noexcept { return engagements_; }
  [[nodiscard]] Engagement engagement() const noexcept { return engagement_; }
  [[nodiscard]] const Mapping& mapping() const noexcept { return mapping_; }
  [[nodiscard]] const LinkEnergy& energy() const noexcept { return energy_; }
  /// Ticks the backward channel's passivity controller damped the rendered F_e.
  [[nodiscard]] std::uint64_t passivity_ticks() const noexcept { return backward_.active_ticks(); }

 private:
  Mapping mapping_;
  DeviceLimits limits_;
  VelocityEstimator velocity_;
  Engagement engagement_ = Engagement::kDisabled;
  std::uint64_t saturations_ = 0;
  std::uint64_t watchdog_trips_ = 0;
  std::uint64_t engagements_ = 0;
  // The master's ends of the two channels (the force mappings: the coupling has no F_e channel).
  PassivityMode passivity_;
  EnergyInput forward_;           // F_s put in at the slave's v_s (as the feedback reports it)
  PassivityController backward_;  // −F_e let out onto the handle at v_m
  LinkEnergy energy_;
};

}  // namespace forcelink::master
