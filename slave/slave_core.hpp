#pragma once
// One slave step as the wire sees it: a validated ForceDemand in, an EnvFeedback out. It clamps the demand
// to the configured limit (the wire is never trusted with magnitude), applies it to the environment, and
// echoes the demand's sequence and timestamp. Shared by the real-time loop, lockstep sessions and the
// in-process link, so all three produce the very same numbers.
#include <cstdint>
#include <memory>

#include "common/config/schema.hpp"
#include "common/codec/perceptual_deadband.hpp"
#include "common/model/passivity.hpp"
#include "common/types.hpp"
#include "protocol/messages.hpp"
#include "slave/environment.hpp"
#include "slave/hardware_environment.hpp"

namespace forcelink::slave {

/// Seed 001's position-position coupling closed at the slave (docs/MODELS.md, "Where the coupling is
/// closed"): the slave's input is τ_s = K_f·(X_m − X_s) + B_f·(Ẋ_m − Ẋ_s) from the demand's master state and
/// the slave's own state of this tick, so the light slave arm's loop sees no network delay. The master's
/// mapping must be the same coupling; the Welcome tells it K_f and B_f.
struct SlaveCoupling {
  bool at_slave = false;
  Vec3 stiffness = Vec3::Constant(1.0);  ///< K_f per axis [N·m/rad; N/m on a prismatic joint] (Table 1)
  Vec3 damping = Vec3::Constant(1e-3);   ///< B_f per axis [N·m·s/rad; N·s/m]

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.flag(
        "at_slave", at_slave,
        "compute the coupling torque here from the demand's master state (the master's mapping must be the "
        "same coupling)");
    v.gains3("stiffness", stiffness, non_negative(1e5), "K_f, one for all axes or [x, y, z] [N*m/rad; N/m]");
    v.gains3("damping", damping, non_negative(1e3), "B_f, one or [x, y, z] [N*m*s/rad; N*s/m]");
  }
};

/// How every driver turns a ForceDemand into the environment's input.
struct DemandRules {
  DemandRules(double max = 9.0, SlaveCoupling c = {}, PassivityMode p = PassivityMode::kNone,
              DeadbandConfig d = {})
      : max_demand(max), coupling(c), passivity(p), deadband(d) {}  // NOLINT: a limit alone
  double max_demand;                                   ///< |F_s| is clamped to this, keeping the direction
  SlaveCoupling coupling;
  PassivityMode passivity;  ///< tdpa: the forward channel's passivity controller acts on F_s here
  DeadbandConfig deadband;  ///< F_e's perceptual deadband, named in the Welcome (docs/DATA_REDUCTION.md)
};

/// The Welcome's parameters: the environment's own, then the coupling's "coupling_stiffness_x/y/z" and
/// "coupling_damping_x/y/z" when the slave closes it, "passivity_tdpa" when it runs TDPA, "demand_window_s"
/// when its real-time loop brings a step forward to the demand (demand_window_s > 0: real-time sessions
/// only), then "max_demand", the limit the slave clamps |F_s| to (in the demand's unit: N for the scalpel,
/// N·m for the arm; docs/PROTOCOL.md lists them per environment).
ParameterList welcome_parameters(const Environment& env, const DemandRules& rules,
                                 double demand_window_s = 0);

class SlaveCore {
 public:
  SlaveCore(std::unique_ptr<Environment> env, const DemandRules& rules);

  /// `zeroed`: the watchdog (or a lost controller) holds the demand at zero for this tick.
  protocol::EnvFeedback step(const protocol::ForceDemand& demand, bool zeroed, std::uint32_t sequence,
                             std::uint64_t timestamp_ns, double dt) noexcept;

  [[nodiscard]] const Environment& environment() const noexcept { return *env_; }
  [[nodiscard]] Environment& environment() noexcept { return *env_; }
  /// The environment as hardware (its lifecycle, fault and lease), or null for a model.
  [[nodiscard]] HardwareEnvironment* hardware() const noexcept { return hardware_; }
  [[nodiscard]] std::uint64_t ticks() const noexcept { return tick_; }
  [[nodiscard]] std::uint64_t clamped() const noexcept { return clamped_; }
  /// Ticks whose model state was not finite (each answered with a zeroed, fault-flagged feedback).
  [[nodiscard]] std::uint64_t faults() const noexcept { return faults_; }
  /// Ticks the forward channel's passivity controller damped F_s.
  [[nodiscard]] std::uint64_t passivity_ticks() const noexcept { return forward_.active_ticks(); }

 private:
  std::unique_ptr<Environment> env_;
  HardwareEnvironment* hardware_;  // env_ as hardware, or null (asked once: the type, not a flag)
  [[nodiscard]] Vec3 coupling_torque(const protocol::ForceDemand& demand) const noexcept;

  DemandRules rules_;
  std::uint64_t tick_ = 0;
  std::uint64_t clamped_ = 0;
  std::uint64_t faults_ = 0;
  bool faulted_ = false;  // the last step left a non-finite state: hold the demand at zero
  // The slave's ends of the link (docs/MODELS.md, "Passivity under delay"): the force channels, or with the
  // coupling closed here the whole link's slave port (τ_s, v_s).
  PassivityController forward_;  // F_s (or τ_s) let out onto the slave at v_s
  EnergyInput backward_;  // −F_e put in at the master's v_m (as the demand reports it); or −τ_s at v_s
  double master_energy_in_ = 0;  // the last W_in received: a smaller one is a new master
};

}  // namespace forcelink::slave
