#pragma once
// One master tick as a pure step (no clock, no socket, no device I/O): the handle's state, the latest
// feedback, the link's health and dt in; the demand for the slave and the force for the device out —
// libfranka's `command = f(state, period)`. The loop reads the device and renders what this returns. The
// step composes the stages of master/control/control_stages.hpp once: mapping → engagement → passivity →
// saturation, and says its engagement to the slave (ForceDemand::engaged, protocol 1.6).
// Engagement is an explicit state machine (after dVRK's teleoperation component):
//   disabled ──link healthy──► aligning ──handle neutral──► enabled
//      ▲                          │                           │
//      └── link lost, feedback stale (watchdog), device not ready ◄┘
// Disabled and aligning send zero demand and render zero force; "neutral" means the demand the mapping would
// send is below engage_below — for position-force the handle is near the centre, for velocity-force at rest —
// so the slave never jumps when the link comes back.
#include <cmath>
#include <cstdint>
#include <optional>

#include "common/model/passivity.hpp"
#include "master/control/control_stages.hpp"
#include "master/control/mapping.hpp"
#include "master/control/velocity_estimator.hpp"
#include "master/devices/device.hpp"

namespace forcelink::master {

/// The link's energy as the master last knew it (docs/MODELS.md, "Passivity under delay") [J].
/// Forward is master → slave, backward slave → master; for the force mappings the channels of F_s and F_e,
/// for the coupling closed at the slave the whole link's flow each way (EnergyPorts).
struct LinkEnergy {
  double forward_in = 0;    ///< W_in forward, the master's
  double forward_out = 0;   ///< W_out forward, the slave's (from its latest feedback)
  double backward_in = 0;   ///< W_in backward, the slave's (from its latest feedback)
  double backward_out = 0;  ///< W_out backward, the master's
  bool observed = true;     ///< false: the coupling is closed at the master, and the slave reports no input
  /// What the link made beyond what it was given, both ways: ≤ 0 for a passive link; NaN if not observed.
  [[nodiscard]] double created() const {
    return observed ? (forward_out - forward_in) + (backward_out - backward_in) : std::nan("");
  }
};

struct MasterTick {
  protocol::ForceDemand demand;        ///< what goes to the slave (F_s, p_m, v_m)
  Vec3 operator_force = Vec3::Zero();  ///< F_m after saturation [N]
  Vec3 render_force = Vec3::Zero();    ///< what the device renders: −F_m [N]
  Engagement engagement = Engagement::kDisabled;
  bool saturated = false;      ///< |F_m| was cut to the device's maximum this tick
  double passivity_alpha = 0;  ///< the master's passivity damping this tick [N·s/m]
  LinkEnergy energy;           ///< after this tick
};

class MasterController {
 public:
  /// `ports`: where the link's energy is taken; by default the force channels for a force mapping and the
  /// whole link for the coupling (closed at the slave; make_trial_parts tells from the Welcome).
  MasterController(const MappingConfig& mapping, const DeviceLimits& limits,
                   PassivityMode passivity = PassivityMode::kNone, std::optional<EnergyPorts> ports = {});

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
  /// Ticks the master's passivity controller damped the rendered force (F_e's part, or the coupling's).
  [[nodiscard]] std::uint64_t passivity_ticks() const noexcept { return link_.backward.active_ticks(); }

 private:
  Mapping mapping_;
  DeviceLimits limits_;
  VelocityEstimator velocity_;
  Engagement engagement_ = Engagement::kDisabled;
  std::uint64_t saturations_ = 0;
  std::uint64_t watchdog_trips_ = 0;
  std::uint64_t engagements_ = 0;
  // The master's ends of the link (docs/MODELS.md, "Passivity under delay").
  PassivityMode passivity_;
  EnergyPorts ports_;
  MasterPorts link_;
  LinkEnergy energy_;
};

}  // namespace forcelink::master
