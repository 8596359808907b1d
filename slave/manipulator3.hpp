#pragma once
// Seed 001's 3-DOF manipulator as the slave's environment (environment.model: manipulator3;
// common/model/manipulator3.hpp, docs/MODELS.md): the demand is the joint efforts (τ1, τ2 [N·m], F3 [N]);
// position and velocity are the joints (θ1, θ2 [rad], d3 [m]) and their rates; env_force is the effort the
// arm exerts on the obstacles in joint space, −Σ J_cᵀ·F_c (the obstacles push the arm with +Σ J_cᵀ·F_c);
// depth is the deepest penetration [m].
#include "common/model/manipulator3.hpp"
#include "slave/environment.hpp"

namespace forcelink::slave {

class Manipulator3Environment final : public Environment {
 public:
  explicit Manipulator3Environment(const Manipulator3Params& p);

  const EnvState& step(const Vec3& demand, double dt) noexcept override;
  [[nodiscard]] const EnvState& state() const noexcept override { return state_; }
  [[nodiscard]] std::string name() const override { return "manipulator3"; }
  [[nodiscard]] ParameterList parameters() const override;
  [[nodiscard]] std::unique_ptr<Environment> fresh() const override;
  [[nodiscard]] const Manipulator3& arm() const { return arm_; }

 private:
  void publish() noexcept;
  Manipulator3 arm_;
  EnvState state_;
};

}  // namespace forcelink::slave
