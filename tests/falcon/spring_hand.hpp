#pragma once
// A hand that holds the handle at a target through a spring and a damper (Z_h of seed 001 eq. 12 with its
// mass): the simulated Falcon's hand in the driver's tests, simple enough for closed forms.
#include "master/devices/device.hpp"

namespace forcelink::testing {

class SpringHand final : public master::Device {
 public:
  double mass_kg = 0.5, damping_nspm = 20.0, stiffness_npm = 200.0;
  Vec3 target = Vec3::Zero();  ///< [m] from the workspace centre

  [[nodiscard]] std::string name() const override { return "spring hand"; }
  [[nodiscard]] master::DeviceLimits limits() const override { return {}; }
  [[nodiscard]] master::HandleState read() const override { return {position_, velocity_, true}; }
  void render(const Vec3& force, double dt) override {
    const Vec3 a = (force + stiffness_npm * (target - position_) - damping_nspm * velocity_) / mass_kg;
    velocity_ += a * dt;
    position_ += velocity_ * dt;
  }

 private:
  Vec3 position_ = Vec3::Zero();
  Vec3 velocity_ = Vec3::Zero();
};

}  // namespace forcelink::testing
