#pragma once
// Handle velocity from positions alone (the Falcon reports only positions). A backward difference
// amplifies encoder quantisation: at 1 kHz a 0.06 mm step reads as 0.06 m/s. A first-order low-pass on the
// difference, v_k = a·v_{k−1} + (1 − a)·(p_k − p_{k−1})/dt with a = e^(−2π·f_c·dt), trades that noise for a
// lag of 1/(2π·f_c) (5.3 ms at 30 Hz) — far below the operator's own bandwidth of a few hertz. It is exact
// on ramps once settled (docs/MODELS.md, "Velocity estimate").
#include <cmath>

#include "common/types.hpp"

namespace forcelink::master {

class VelocityEstimator {
 public:
  explicit VelocityEstimator(double cutoff_hz) : cutoff_hz_(cutoff_hz) {}

  const Vec3& update(const Vec3& position, double dt) noexcept {
    if (!primed_) {
      primed_ = true;  // no difference yet: starting at rest avoids a spike from the workspace origin
    } else {
      const double a = std::exp(-2.0 * M_PI * cutoff_hz_ * dt);
      difference_ = (position - last_) / dt;
      velocity_ = a * velocity_ + (1.0 - a) * difference_;
    }
    last_ = position;
    return velocity_;
  }
  void reset() noexcept { primed_ = false, velocity_.setZero(), difference_.setZero(); }
  [[nodiscard]] const Vec3& velocity() const noexcept { return velocity_; }
  /// The unfiltered (p_k − p_{k−1})/dt: times dt, exactly the handle's travel over the last tick — what a
  /// passivity observer must see (F·Δp is the work done), where the filter's lag would hide some of it.
  [[nodiscard]] const Vec3& difference() const noexcept { return difference_; }

 private:
  double cutoff_hz_;
  bool primed_ = false;
  Vec3 last_ = Vec3::Zero();
  Vec3 velocity_ = Vec3::Zero();
  Vec3 difference_ = Vec3::Zero();
};

}  // namespace forcelink::master
