#pragma once
// The simulated 1-DOF master arm of seed 001 (eq. 1, Table 1): J_m·θ̈ = τ_op − B_m·θ̇ − τ_render, where τ_op is
// the operator's torque profile and τ_render the coupling's reaction the device renders. Angle and rate are
// measured (an encoder and its tachometer), so the controller uses the rate as is.
#include <string>

#include "common/config/schema.hpp"
#include "common/model/rotary_arm.hpp"
#include "master/devices/devices.hpp"

namespace forcelink::master {

enum class TorqueShape { kStep, kSine };
inline constexpr config::Name<TorqueShape> kTorqueShapeNames[] = {{"step", TorqueShape::kStep},
                                                                  {"sine", TorqueShape::kSine}};

struct TorqueProfile {
  TorqueShape shape = TorqueShape::kStep;  ///< step: amplitude from t = 0; sine: amplitude·sin(2π·f·t)
  double amplitude_nm = 0.02;
  double frequency_hz = 1.0;
  double duration_s = 2.0;  ///< the script is over after this

  template <class V>
  void visit(V& v) {
    using namespace config;
    choose(v, "shape", shape, kTorqueShapeNames, "operator torque profile");
    v.number("amplitude_nm", amplitude_nm, between(-10, 10), "torque amplitude [N*m]");
    v.number("frequency_hz", frequency_hz, non_negative(1000), "sine frequency [Hz]");
    v.number("duration_s", duration_s, positive(3600), "length of the script [s]");
  }
  [[nodiscard]] double at(double t) const;
};

/// Table 1's master arm: m_m, B_m, no wall.
inline RotaryArmParams master_arm_defaults() {
  RotaryArmParams p;
  p.inertia_kgm2 = seed::kMasterInertiaKgm2;  // m_m, Table 1
  p.friction_nms = seed::kFrictionNms;        // B_m, Table 1
  p.wall_stiffness_nmprad = 0.0;
  p.wall_damping_nms = 0.0;
  return p;
}

/// The device kind's parameters (device.kind: arm1dof).
struct ArmDeviceSettings {
  RotaryArmParams arm = master_arm_defaults();
  TorqueProfile torque;
  template <class V>
  void visit(V& v) {
    v.section("arm", arm, "the simulated 1-DOF master arm (seed 001, Table 1)");
    v.section("torque", torque, "the operator's torque on the arm");
  }
};

class ArmDevice final : public Device, public Scenario {
 public:
  static Rig rig(const ArmDeviceSettings& settings, const DeviceContext& context);
  ArmDevice(const RotaryArmParams& arm, const TorqueProfile& profile, const DeviceLimits& limits);

  [[nodiscard]] std::string name() const override { return "arm1dof-master"; }
  [[nodiscard]] DeviceLimits limits() const override { return limits_; }
  [[nodiscard]] HandleState read() const override;
  void render(const Vec3& force, double dt) override;
  [[nodiscard]] bool finished() const override { return t_ >= profile_.duration_s; }

 private:
  RotaryArm arm_;
  TorqueProfile profile_;
  DeviceLimits limits_;
  double t_ = 0.0;
};

}  // namespace forcelink::master
