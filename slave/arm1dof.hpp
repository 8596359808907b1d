#pragma once
// The slave arm of seed 001's 1-DOF prototype (eq. 2 with its signs corrected, Table 1), as an environment:
// the demand's x is the joint torque τ_s [N·m]; position/velocity x are θ [rad], θ̇ [rad/s]; env_force x is
// the wall torque τ_e [N·m]. y and z stay zero.
#include "common/model/rotary_arm.hpp"
#include "slave/model_environment.hpp"

namespace forcelink::slave {

class Arm1Dof final : public ModelEnvironment {
 public:
  explicit Arm1Dof(const RotaryArmParams& p);

  const EnvState& step(const Vec3& demand, double dt) noexcept override;
  [[nodiscard]] const EnvState& state() const noexcept override { return state_; }
  [[nodiscard]] std::string name() const override { return "arm1dof"; }
  [[nodiscard]] ParameterList parameters() const override;
  [[nodiscard]] std::unique_ptr<Environment> fresh() const override;

 private:
  void publish() noexcept;
  RotaryArm arm_;
  EnvState state_;
};

}  // namespace forcelink::slave
