#include "master/operators/scripted_operator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "common/config/loader.hpp"
#include "common/config/numbers.hpp"
#include "common/error.hpp"
#include "common/model/environment_kind.hpp"

namespace forcelink::master {

const Vec3& RelativeNoise::step(const Vec3& signal, double dt, NormalDeviates& normal) {
  if (dt != dt_) dt_ = dt, root_ = std::sqrt(2.0 * dt / tau_);
  const double forget = std::min(1.0, dt / 1.0);
  for (int i = 0; i < 3; ++i) {
    if (about_mean_) mean_[i] += forget * (signal[i] - mean_[i]);
    const double d = signal[i] - mean_[i];
    variance_[i] += forget * (d * d - variance_[i]);
    // Levison's V = π·ρ·σ² is a white density [signal²·s]; an OU of variance s² and correlation τ has the
    // same low-frequency density when 2·s²·τ = V (docs/OPERATOR_MODEL.md, "The model, per control tick").
    const double sigma = std::sqrt(std::numbers::pi * ratio_ * variance_[i] / (2.0 * tau_));
    value_[i] += -value_[i] * dt / tau_ + sigma * root_ * normal.next();
  }
  return value_;
}

SlaveModel slave_model_from_welcome(const protocol::Welcome& w) {
  if (!environment_kind_of(w).offers(w.parameters).skin_cut)
    throw ConfigError("the scripted operator does the scalpel task, but the slave serves '" +
                      w.environment_name + "'");
  return config::read_numbers<SlaveModel>(w.parameters);
}

std::string operator_file_problem(const std::string& path) {
  if (path.empty()) return "";
  try {
    (void)config::load_file<OperatorParams>(path);
  } catch (const ConfigError& e) {
    return std::string("the operator it names does not load: ") + e.what();
  }
  return "";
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
      path_(task.path_m),
      start_(path_.point_at(0.0)),
      progress_point_(start_),
      mapping_(mapping),
      mapping_kind_(Mapping(mapping).kind()),
      slave_(slave),
      limits_(limits),
      delay_ticks_(static_cast<std::size_t>(std::lround(op.reaction_delay_s / dt))),
      perception_noise_(op.perception_noise_ratio, op.perception_correlation_s, false),
      motor_noise_(op.motor_noise_ratio, op.noise_correlation_s, true),
      normal_(static_cast<std::uint64_t>(op.seed)) {
  if (mapping_kind_ == MappingKind::kCoupling)
    throw ConfigError("the scripted operator drives position-force or velocity-force, not the coupling");
  seen_.resize(delay_ticks_ + 1);
  // What each axis controls, out of the skin and in it (docs/OPERATOR_MODEL.md), and the operator adapted
  // to each: learned in practice, as the paper's operators practised before the study.
  const HumanLimits human{.delay_s = op.reaction_delay_s,
                          .neuromuscular_s = op.neuromuscular_lag_s,
                          .phase_margin_rad = op.phase_margin_deg * std::numbers::pi / 180.0,
                          .lead_delay_s = op.lead_delay_s,
                          .corner_ratio = 5.0,
                          .trim_s = op.trim_time_s};
  const double b = slave.free_damping_nspm;
  drag_[0] = Vec3::Constant(b);
  drag_[1] = {b + slave.skin_damping_nspm, b + slave.cutting_damping_nspm, b + slave.cutting_damping_nspm};
  const auto adapted = [&](double damping, double stiffness) {
    return adapt(controlled_element(mapping, slave.mass_kg, damping, stiffness), human);
  };
  adapted_[0][0] = adapted_[0][1] = adapted(drag_[0].x(), 0.0);
  adapted_[1][0] = adapted(drag_[1].x(), slave.skin_stiffness_npm);
  adapted_[1][1] = adapted(drag_[1].y(), 0.0);
  for (int i = 0; i < 3; ++i) {
    equalizer_[i] =
        Equalizer(mapping_kind_ == MappingKind::kVelocityForce ? std::numeric_limits<double>::infinity()
                                                               : op.adaptation_time_s);
    equalizer_[i].set(adaptation(false, i).form);
  }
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

  // Motor noise: a displacement of the intent, so a force through the hand's spring.
  const Vec3 noise = op_.hand_stiffness_npm * motor_noise_.step(intent_position_, dt, normal_);

  // The hand: m·a = k·(p_i − p) + b·(v_i − v) + F_device + noise + workspace stops, semi-implicit Euler.
  constexpr double kStopStiffness = 3000.0, kStopDamping = 30.0;  // the Falcon's mechanical limits
  const double w = limits_.workspace_half_m;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / 0.0005)));
  const double h = dt / n;
  for (int k = 0; k < n; ++k) {
    Vec3 f = op_.hand_stiffness_npm * (intent_position_ - position_) +
             op_.hand_damping_nspm * (intent_velocity_ - velocity_) + force + noise;
    for (int i = 0; i < 3; ++i) {
      const double over = std::fabs(position_[i]) - w;
      if (over > 0) f[i] -= std::copysign(kStopStiffness * over, position_[i]) + kStopDamping * velocity_[i];
    }
    velocity_ += h * f / op_.hand_mass_kg;
    position_ += h * velocity_;
  }
}

void ScriptedOperator::plan(const Seen& seen, double dt) {
  const double depth_target = -task_.desired_depth_m;
  const double rounds_length = task_.rounds * path_.perimeter();
  Vec3 target = seen.position, path_velocity = Vec3::Zero();
  switch (phase_) {
    case Phase::kApproach:  // reach the skin above the path's first corner
      target = {depth_target, start_.x(), start_.y()};
      if (seen.in_contact) phase_ = Phase::kGoIn;  // the paper measures from first contact on
      break;
    case Phase::kGoIn:  // go in to the depth, then cut; a depth that will not come does not hold them forever
      target = {depth_target, start_.x(), start_.y()};
      going_in_s_ += dt;
      if (std::fabs(seen.position.x() - depth_target) < op_.depth_tolerance_m ||
          going_in_s_ >= op_.go_in_time_s)
        phase_ = Phase::kCut;
      break;
    case Phase::kCut: {
      const double off = (progress_point_ - seen.position.tail<2>()).norm();
      // People slow down when they see themselves off the line (the speed–accuracy trade-off).
      double pace = op_.preferred_speed_mps / (1.0 + std::pow(off / op_.slowdown_distance_m, 2));
      pace = std::min(pace, op_.max_speed_mps);
      s_ += pace * dt;
      const TaskPath::Place ahead = path_.place_at(s_);
      progress_point_ = ahead.point;
      const Vec2 t = ahead.tangent * pace;
      target = {depth_target, ahead.point.x(), ahead.point.y()};
      path_velocity = {0.0, t.x(), t.y()};
      if (s_ >= rounds_length) phase_ = Phase::kDone;
      break;
    }
    case Phase::kDone:
    case Phase::kLost:
      break;
  }
  // An experimenter stops a trial whose scalpel has left the scene: the operator has lost control.
  if (phase_ != Phase::kDone && (seen.position.tail<2>() - progress_point_).norm() + std::fabs(seen.position.x()) >
                                    task_.lost_control_distance_m)
    phase_ = Phase::kLost;

  // Compensatory control of the error seen, each axis with the equalization of what it controls now.
  const Vec3 error = finished() ? Vec3::Zero() : Vec3(target - seen.position);
  const Vec3 perceived = error + perception_noise_.step(error, dt, normal_);
  // A person adapts to a changed element after a while, not at each flicker of contact.
  other_contact_s_ = seen.in_contact == adapted_in_skin_ ? 0.0 : other_contact_s_ + dt;
  if (other_contact_s_ >= op_.adaptation_time_s) {
    adapted_in_skin_ = seen.in_contact;
    for (int i = 0; i < 3; ++i) equalizer_[i].set(adaptation(adapted_in_skin_, i).form);
  }
  Vec3 compensation;
  for (int i = 0; i < 3; ++i) compensation[i] = equalizer_[i].step(perceived[i], dt);
  const Vec3 pursued = pursuit(path_velocity, seen.in_contact, dt);
  if (mapping_kind_ == MappingKind::kVelocityForce) return_strokes(error, seen.velocity, dt);
  const double w = limits_.workspace_half_m;
  const Vec3 intent = (pursued + compensation + return_offset_).cwiseMax(-0.95 * w).cwiseMin(0.95 * w);
  intent_velocity_ = (intent - intent_position_) / dt;
  intent_position_ = intent;
}

Vec3 ScriptedOperator::pursuit(const Vec3& path_velocity, bool in_skin, double dt) {
  // k and c are positive: controlled_element() refused the operator otherwise.
  const Vec3 force = op_.model_accuracy * drag_[in_skin ? 1 : 0].cwiseProduct(path_velocity);
  if (mapping_kind_ == MappingKind::kPositionForce) return force / mapping_.stiffness_npm;  // F_s = k·p
  // F_s = c·ṗ: a handle velocity (where the handle is does not matter; return strokes keep it inside).
  pursuit_position_ += dt * force / mapping_.damping_nspm;
  return pursuit_position_;
}

void ScriptedOperator::return_strokes(const Vec3& error, const Vec3& seen_velocity, double dt) {
  // With F_s = c·ṗ only the handle's motion matters, so near the edge of the workspace the operator makes a
  // slow stroke back toward the centre (a small force the other way), then goes on — but only while what
  // they see allows it: a scalpel off target or drifting makes them stop returning and correct first.
  const double w = limits_.workspace_half_m;
  for (int i = 0; i < 3; ++i) {
    const double p = intent_position_[i];
    if (returning_[i] == 0.0 && std::fabs(p) > 0.9 * w && p * intent_velocity_[i] > 0) returning_[i] = 1.0;
    if (returning_[i] != 0.0 && std::fabs(p) < 0.3 * w) returning_[i] = 0.0;
    const bool calm = std::fabs(error[i]) < op_.return_tolerance_m &&
                      std::fabs(seen_velocity[i]) < op_.recentre_speed_mps * 2;
    if (returning_[i] != 0.0 && calm) return_offset_[i] -= std::copysign(op_.recentre_speed_mps * dt, p);
  }
}

}  // namespace forcelink::master
