#pragma once
// Seed 001's 3-DOF manipulator as the slave's environment (environment.model: manipulator3;
// common/model/manipulator3.hpp, docs/MODELS.md), in one of two frames the Welcome names (cartesian_frame):
// - joint: the demand is the joint efforts (τ1, τ2 [N·m], F3 [N]); position and velocity are the joints
//   (θ1, θ2 [rad], d3 [m]) and their rates; env_force is the effort the arm exerts on the obstacles in joint
//   space, −Σ J_cᵀ·F_c. An identical master arm couples to it joint by joint.
// - cartesian: the demand is a force on the tip [N] in the base frame, applied as τ = Jᵀ·F (never a J⁻¹:
//   finite at every singularity); position and velocity are the tip's, x = FK(q) [m] and ẋ = J·q̇ [m/s];
//   env_force is −Σ F_c [N], the net force the arm exerts on the obstacles. A Cartesian device (the Falcon)
//   couples to the tip: with coupling.at_slave the slave closes τ = Jᵀ·(K·(x_d − x) + B·(ẋ_d − ẋ)).
// depth is the deepest penetration [m] in both.
#include "common/model/manipulator3.hpp"
#include "slave/model_environment.hpp"

namespace forcelink::slave {

enum class ArmFrame { kJoint, kCartesian };
inline constexpr config::Name<ArmFrame> kArmFrameNames[] = {{"joint", ArmFrame::kJoint},
                                                            {"cartesian", ArmFrame::kCartesian}};

struct Manipulator3EnvParams : Manipulator3Params {
  ArmFrame frame = ArmFrame::kJoint;

  template <class V>
  void visit(V& v) {
    Manipulator3Params::visit(v);
    config::choose(v, "frame", frame, kArmFrameNames,
                   "what demand and feedback carry: joint efforts and joints, or tip force and tip");
  }
};

class Manipulator3Environment final : public ModelEnvironment {
 public:
  explicit Manipulator3Environment(const Manipulator3EnvParams& p);

  const EnvState& step(const Vec3& demand, double dt) noexcept override;
  [[nodiscard]] const EnvState& state() const noexcept override { return state_; }
  [[nodiscard]] std::string name() const override { return "manipulator3"; }
  [[nodiscard]] ParameterList parameters() const override;
  [[nodiscard]] std::unique_ptr<Environment> fresh() const override;
  [[nodiscard]] const Manipulator3& arm() const { return arm_; }

 private:
  void publish() noexcept;
  Manipulator3EnvParams params_;
  Manipulator3 arm_;
  EnvState state_;
};

}  // namespace forcelink::slave
