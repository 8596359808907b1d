#pragma once
// The time-domain passivity approach for a delayed channel (docs/MODELS.md, "Passivity under delay"), one
// direction at a time, in its energy-flow form (Ryu & Preusche 2007; Artigas et al. 2010): the channel is a
// time-delay power network, lossless without delay, whose sending side integrates the energy it takes in,
//   W_in(k)  = Σ max(F_in·v_in, 0)·dt,
// and sends it along; the receiving side integrates the energy it lets out,
//   W_out(k) = Σ max(F_out·v_out, 0)·dt,
// and keeps W_out(k) ≤ W_in(k − T), the input that has reached it: where the next tick's output would pass
// it, a damper α·v at the output dissipates exactly the excess (the passivity controller of Ryu & Hannaford
// 2002, impedance form: F_out ← F_out − α·v_out). Energies are in joules; powers are taken with the velocity
// at the start of the tick, as the controller sees it.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "common/config/schema.hpp"
#include "common/types.hpp"

namespace forcelink {

/// `passivity:` of both daemons: `none` only observes the energies (the plain link); `tdpa` also controls.
enum class PassivityMode { kNone, kTdpa };
inline constexpr config::Name<PassivityMode> kPassivityNames[] = {{"none", PassivityMode::kNone},
                                                                  {"tdpa", PassivityMode::kTdpa}};

/// Where the link's energy is taken (docs/MODELS.md, "Passivity under delay"):
/// - kForceChannels: the force mappings' two channels, F_s forward at v_s and F_e backward at v_m;
/// - kCouplingLink: the coupling closed at the slave, the whole link from the handle's port (F_m, v_m) to
///   the slave arm's port (τ_s, v_s), its two springs included;
/// - kUnobserved: the coupling closed at the master, whose slave does not report its port's input.
enum class EnergyPorts { kForceChannels, kCouplingLink, kUnobserved };

/// The sending side's observer.
class EnergyInput {
 public:
  /// Adds this tick's input power F·v [W] over dt [s]; returns W_in [J].
  double add(const Vec3& force, const Vec3& velocity, double dt) noexcept {
    const double p = force.dot(velocity);
    if (p > 0 && std::isfinite(p)) w_in_ += p * dt;
    return w_in_;
  }
  [[nodiscard]] double energy() const noexcept { return w_in_; }

 private:
  double w_in_ = 0;
};

/// The receiving side's observer and controller.
class PassivityController {
 public:
  /// The force to output instead of `force` at velocity `velocity`, given the input energy received
  /// `w_in` [J]: `force` itself while the output stays within it, else force − α·velocity with α ≥ 0 the
  /// damping that brings W_out back to w_in. With `enabled` false it only observes (the plain link).
  Vec3 output(const Vec3& force, const Vec3& velocity, double w_in, double dt, bool enabled) noexcept {
    alpha_ = 0;
    const double p = force.dot(velocity);
    const double next = w_out_ + (p > 0 ? p * dt : 0.0);
    const double v2 = velocity.squaredNorm();
    if (!enabled || next <= w_in || v2 <= 0) {
      w_out_ = next;
      return force;
    }
    // excess ≤ max(p, 0)·dt as long as W_out ≤ W_in held before, so |α·v| = excess/(dt·|v|) ≤ |force|.
    const double excess = next - std::max(w_in, w_out_);
    alpha_ = std::max(0.0, excess) / (dt * v2);
    w_out_ = std::max(w_in, w_out_);
    ++active_ticks_;
    return force - alpha_ * velocity;
  }
  [[nodiscard]] double energy() const noexcept { return w_out_; }
  [[nodiscard]] double alpha() const noexcept { return alpha_; }  ///< this tick's damping [N·s/m]
  [[nodiscard]] std::uint64_t active_ticks() const noexcept { return active_ticks_; }

 private:
  double w_out_ = 0, alpha_ = 0;
  std::uint64_t active_ticks_ = 0;
};

}  // namespace forcelink
