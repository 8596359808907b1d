#include "master/scripted_operator.hpp"

#include <algorithm>
#include <cmath>

#include "common/config/loader.hpp"
#include "common/config/numbers.hpp"
#include "common/error.hpp"

namespace forcelink::master {

SlaveModel slave_model_from_welcome(const protocol::Welcome& w) {
  if (w.environment_name != "scalpel_skin")
    throw ConfigError("the scripted operator does the scalpel task, but the slave serves '" +
                      w.environment_name + "'");
  return config::read_numbers<SlaveModel>(w.parameters);
}

Rig ScriptedOperator::rig(const ScriptedOperatorSettings& settings, const DeviceContext& c) {
  const auto op = config::load_or_default<OperatorParams>(settings.operator_file);
  return simulated_rig<ScriptedOperator>(op, c.task, c.mapping, slave_model_from_welcome(c.welcome), c.limits,
                                         c.dt);
}

ScriptedOperator::ScriptedOperator(const OperatorParams& op, const TaskConfig& task,
                                   const MappingConfig& mapping, const SlaveModel& slave,
                                   const DeviceLimits& limits, double dt)
    : op_(op),
      task_(task),
      mapping_(mapping),
      mapping_kind_(Mapping(mapping).kind()),
      slave_(slave),
      limits_(limits),
      delay_ticks_(static_cast<std::size_t>(std::lround(op.reaction_delay_s / dt))),
      rng_(static_cast<std::uint64_t>(op.seed)) {
  if (mapping_kind_ == MappingKind::kCoupling)
    throw ConfigError("the scripted operator drives position-force or velocity-force, not the coupling");
  seen_.resize(delay_ticks_ + 1);
}

void ScriptedOperator::observe(const protocol::EnvFeedback& fb, double /*t*/) {
  const Seen now{to_vec(fb.slave_position_m), to_vec(fb.slave_velocity_mps), fb.in_contact};
  if (!seen_anything_) {
    std::fill(seen_.begin(), seen_.end(), now);  // before the first frame the scene is as it first appears
    seen_anything_ = true;
  }
  head_ = (head_ + 1) % seen_.size();
  seen_[head_] = now;
}

void ScriptedOperator::render(const Vec3& force, double dt) {
  // What the operator sees now happened delay_ticks_ ago (the oldest slot of the ring).
  plan(seen_[(head_ + 1) % seen_.size()], dt);

  // Motor noise: an Ornstein–Uhlenbeck force per axis (standard deviation motor_noise_n, correlation τ_n).
  const double tau = op_.noise_correlation_s;
  for (int i = 0; i < 3; ++i)
    noise_[i] += -noise_[i] * dt / tau + op_.motor_noise_n * std::sqrt(2.0 * dt / tau) * normal_(rng_);

  // The hand: m·a = k·(p_i − p) + b·(v_i − v) + F_device + noise + workspace stops, semi-implicit Euler.
  constexpr double kStopStiffness = 3000.0, kStopDamping = 30.0;  // the Falcon's mechanical limits
  const double w = limits_.workspace_half_m;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / 0.0005)));
  const double h = dt / n;
  for (int k = 0; k < n; ++k) {
    Vec3 f = op_.hand_stiffness_npm * (intent_position_ - position_) +
             op_.hand_damping_nspm * (intent_velocity_ - velocity_) + force + noise_;
    for (int i = 0; i < 3; ++i) {
      const double over = std::fabs(position_[i]) - w;
      if (over > 0) f[i] -= std::copysign(kStopStiffness * over, position_[i]) + kStopDamping * velocity_[i];
    }
    velocity_ += h * f / op_.hand_mass_kg;
    position_ += h * velocity_;
  }
}

void ScriptedOperator::plan(const Seen& seen, double dt) {
  const Vec3 predicted = seen.position + op_.prediction_s * seen.velocity;
  const double depth_target = -task_.desired_depth_m;
  Vec3 target = predicted;
  Vec3 feedforward = Vec3::Zero();
  switch (phase_) {
    case Phase::kApproach: {
      const Vec2 start = task_.point_at(0.0);
      target = {depth_target, start.x(), start.y()};
      if (seen.in_contact) phase_ = Phase::kCut;  // the paper measures from first contact on
      break;
    }
    case Phase::kCut: {
      const Vec2 on_path = task_.point_at(s_);
      const double off = (on_path - predicted.tail<2>()).norm();
      // People slow down when they see themselves off the line.
      const double pace = op_.preferred_speed_mps / (1.0 + std::pow(off / op_.slowdown_distance_m, 2));
      s_ += pace * dt;
      const Vec2 ahead = task_.point_at(s_);
      target = {depth_target, ahead.x(), ahead.y()};
      const Vec2 t = task_.tangent_at(s_) * pace;
      feedforward = {0.0, t.x(), t.y()};
      if (s_ >= task_.rounds * task_.perimeter()) phase_ = Phase::kDone;
      break;
    }
    case Phase::kDone:
    case Phase::kLost:
      break;
  }
  // An experimenter stops a trial whose scalpel has left the scene: the operator has lost control.
  const Vec2 nearest = task_.point_at(s_);
  if (phase_ != Phase::kDone && (seen.position.tail<2>() - nearest).norm() + std::fabs(seen.position.x()) >
                                    task_.lost_control_distance_m)
    phase_ = Phase::kLost;
  Vec3 v_des = feedforward + op_.correction_gain_per_s * (target - predicted);
  if (finished()) v_des.setZero();
  cap_magnitude(v_des, op_.max_speed_mps);

  // The force the operator means to apply to the scalpel: overcome the drag they have learned, correct
  // the speed they see, and (in the skin) hold the depth against the skin's spring.
  const bool in = seen.in_contact;
  const Vec3 drag{slave_.free_damping_nspm + (in ? slave_.skin_damping_nspm : 0.0),
                  slave_.free_damping_nspm + (in ? slave_.cutting_damping_nspm : 0.0),
                  slave_.free_damping_nspm + (in ? slave_.cutting_damping_nspm : 0.0)};
  Vec3 desired = op_.model_accuracy * drag.cwiseProduct(v_des) +
                 (slave_.mass_kg / op_.velocity_time_constant_s) * (v_des - seen.velocity);
  if (in && !finished())
    desired.x() -= op_.model_accuracy * slave_.skin_stiffness_npm * task_.desired_depth_m;
  hand_intent(desired, target - predicted, seen.velocity, dt);
}

void ScriptedOperator::hand_intent(const Vec3& desired_force, const Vec3& error, const Vec3& seen_velocity,
                                   double dt) {
  const double w = limits_.workspace_half_m;
  if (mapping_kind_ == MappingKind::kPositionForce) {
    // F_s = k·p_m: the operator holds the handle where the spring gives the force they want.
    const double k = std::max(mapping_.stiffness_npm, 1e-9);
    const Vec3 p = (desired_force / k).cwiseMax(-0.95 * w).cwiseMin(0.95 * w);
    intent_velocity_ = (p - intent_position_) / dt;
    intent_position_ = p;
    return;
  }
  // F_s = c·v_m: the operator moves the handle at the speed that gives the force they want. Near the edge of
  // the workspace they make a slow return stroke toward the centre (a small force the other way), then go on
  // — but only while what they see allows it: a scalpel off target or drifting makes them stop returning and
  // correct first (the return stroke pushes the scalpel the wrong way).
  const double c = std::max(mapping_.damping_nspm, 1e-9);
  Vec3 v = desired_force / c;
  for (int i = 0; i < 3; ++i) {
    const double p = intent_position_[i];
    if (returning_[i] == 0.0 && std::fabs(p) > 0.9 * w && p * v[i] > 0) returning_[i] = 1.0;
    if (returning_[i] != 0.0 && std::fabs(p) < 0.3 * w) returning_[i] = 0.0;
    const bool calm = std::fabs(error[i]) < op_.return_tolerance_m &&
                      std::fabs(seen_velocity[i]) < op_.recentre_speed_mps * 2;
    if (returning_[i] != 0.0 && calm) v[i] = -std::copysign(op_.recentre_speed_mps, p);
  }
  intent_velocity_ = v;
  intent_position_ = (intent_position_ + v * dt).cwiseMax(-0.95 * w).cwiseMin(0.95 * w);
}

}  // namespace forcelink::master
