#pragma once
// A person holding the handle, closing the loop through what the slave reports (docs/OPERATOR_MODEL.md):
// delayed, noisy vision; the task's phases (reach the skin, go in to the depth, cut along the path at a
// preferred pace); per axis, the crossover model's equalization adapted to what that axis controls now
// (master/operators/crossover.hpp: the mapping, B, and the skin when in it), plus the pursuit of the path
// through the slave's drag learned in practice; and a hand that is an impedance (seed 001 eq. 12) pushed by
// that intent, by the force the device renders and by motor noise, inside the device's workspace.
#include <vector>

#include "common/model/scalpel_params.hpp"
#include "common/model/task.hpp"
#include "master/control/mapping.hpp"
#include "master/devices/devices.hpp"
#include "master/operators/crossover.hpp"
#include "master/operators/normal_deviates.hpp"
#include "master/operators/operator_params.hpp"
#include "protocol/messages.hpp"

namespace forcelink::master {

/// What the operator believes about the slave, from practice (seed 000's operators trained before the study):
/// the scalpel's own parameters.
using SlaveModel = ScalpelSkinParams;
/// From a Welcome's parameters (by the keys ScalpelSkinParams declares); throws ConfigError if the slave is
/// not the scalpel/skin environment.
SlaveModel slave_model_from_welcome(const protocol::Welcome& w);

/// Levison's observation and motor noise (Levison, Baron & Kleinman 1969): per axis, an Ornstein–Uhlenbeck
/// process (so that it does not depend on the control rate) with the model's density V = π·ρ·σ² [signal²·s]
/// at low frequency, ρ = `ratio` and σ² a signal's variance over the last second: its mean square (an error,
/// whose reference is zero) or its variance about its running mean (a control). The process's own variance
/// is therefore V/(2τ), π/(2τ)·ρ·σ² — 15.7·ρ·σ² at τ = 0.1 s.
class RelativeNoise {
 public:
  RelativeNoise(double ratio, double correlation_s, bool about_mean)
      : ratio_(ratio), tau_(correlation_s), about_mean_(about_mean) {}
  const Vec3& step(const Vec3& signal, double dt, NormalDeviates& normal);

 private:
  double ratio_, tau_;
  bool about_mean_;
  double dt_ = 0.0, root_ = 0.0;  // √(2·dt/τ) for the step dt
  Vec3 value_ = Vec3::Zero(), mean_ = Vec3::Zero(), variance_ = Vec3::Zero();
};

/// What is wrong with an operator file as the loader reads it ("" when it loads, or none is named): checked
/// while the master's config loads, so that its error names the config's line and key as well as the
/// operator file's own, before any connection (issue 35: it was found after the master took control).
std::string operator_file_problem(const std::string& path);

/// The device kind's parameters (device.kind: scripted_operator).
struct ScriptedOperatorSettings {
  std::string operator_file;  ///< empty: the built-in default operator
  template <class V>
  void visit(V& v) {
    v.path("operator_file", operator_file, "operator parameters (YAML, configs/operators/)");
    v.require(operator_file_problem(operator_file), "operator_file");
  }
};

class ScriptedOperator final : public Device, public Scenario {
 public:
  /// The registry's factory: the operator of the settings' file, for the slave the Welcome describes.
  static Rig rig(const ScriptedOperatorSettings& settings, const DeviceContext& context);

  enum class Phase { kApproach, kGoIn, kCut, kDone, kLost };

  ScriptedOperator(const OperatorParams& op, const TaskConfig& task, const MappingConfig& mapping,
                   const SlaveModel& slave, const DeviceLimits& limits, double dt);

  [[nodiscard]] std::string name() const override { return op_.name; }
  [[nodiscard]] DeviceLimits limits() const override { return limits_; }
  void observe(const protocol::EnvFeedback& feedback, double t) override;
  [[nodiscard]] HandleState read() const override { return {position_, velocity_, false}; }
  void render(const Vec3& force, double dt) override;
  [[nodiscard]] bool finished() const override { return phase_ == Phase::kDone || phase_ == Phase::kLost; }
  [[nodiscard]] ScenarioEnd end_reason() const override {
    return phase_ == Phase::kLost ? ScenarioOutcome::kLostControl : ScenarioOutcome::kTaskFinished;
  }

  [[nodiscard]] Phase phase() const { return phase_; }
  [[nodiscard]] double path_progress_m() const { return s_; }
  /// The equalization the operator uses on `axis` (0: the skin's normal) with the scalpel out of the skin
  /// or in it.
  [[nodiscard]] const Adaptation& adaptation(bool in_skin, int axis) const {
    return adapted_[in_skin ? 1 : 0][axis == 0 ? 0 : 1];
  }

 private:
  struct Seen {
    Vec3 position = Vec3::Zero();
    Vec3 velocity = Vec3::Zero();
    bool in_contact = false;
  };
  void plan(const Seen& seen, double dt);
  /// The pursuit: handle motion that moves the scalpel at `path_velocity` against the drag the operator has
  /// learned (velocity-force: a handle velocity; position-force: a handle position).
  Vec3 pursuit(const Vec3& path_velocity, bool in_skin, double dt);
  void return_strokes(const Vec3& error, const Vec3& seen_velocity, double dt);

  OperatorParams op_;
  TaskConfig task_;
  TaskPath path_;  // task_'s path, its lengths worked out once
  Vec2 start_;          // [m] the path's first corner, path_.point_at(0)
  Vec2 progress_point_;  // [m] path_.point_at(s_), worked out when s_ moves
  MappingConfig mapping_;
  MappingKind mapping_kind_;
  SlaveModel slave_;
  DeviceLimits limits_;
  std::vector<Seen> seen_;  // ring buffer: the delay line of vision, sized at construction
  std::size_t head_ = 0;
  std::size_t delay_ticks_ = 0;
  bool seen_anything_ = false;
  Phase phase_ = Phase::kApproach;
  double s_ = 0.0;            // [m] progress of the target along the path
  double going_in_s_ = 0.0;   // [s] time spent going in
  Vec3 drag_[2];              // [out of / in the skin]: the damping each axis meets [N·s/m]
  Adaptation adapted_[2][2];  // [out of / in the skin][normal / along the surface]
  Equalizer equalizer_[3];
  bool adapted_in_skin_ = false;          // which adaptation the equalizers have now
  double other_contact_s_ = 0.0;          // [s] how long the contact seen has differed from that
  RelativeNoise perception_noise_;        // [m] on the error seen
  Vec3 pursuit_position_ = Vec3::Zero();  // the pursuit's handle position (velocity-force: integrated)
  Vec3 return_offset_ = Vec3::Zero();     // velocity-force: where return strokes have moved the handle
  Vec3 intent_position_ = Vec3::Zero();
  Vec3 intent_velocity_ = Vec3::Zero();
  Vec3 returning_ = Vec3::Zero();  // per axis: 1 while a return stroke toward the centre is under way
  Vec3 position_ = Vec3::Zero();
  Vec3 velocity_ = Vec3::Zero();
  RelativeNoise motor_noise_;  // [m] on the intent
  NormalDeviates normal_;      // both noises' deviates, one sequence from the operator's seed
};

}  // namespace forcelink::master
