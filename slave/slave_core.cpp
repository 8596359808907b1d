#include "slave/slave_core.hpp"

#include "common/types.hpp"

namespace forcelink::slave {

ParameterList welcome_parameters(const Environment& env, double max_demand) {
  ParameterList list = env.parameters();
  list.emplace_back("max_demand", max_demand);
  return list;
}

SlaveCore::SlaveCore(std::unique_ptr<Environment> env, double max_demand)
    : env_(std::move(env)), max_demand_(max_demand) {}

protocol::EnvFeedback SlaveCore::step(const protocol::ForceDemand& demand, bool zeroed,
                                      std::uint32_t sequence, std::uint64_t timestamp_ns,
                                      double dt) noexcept {
  Vec3 f = zeroed ? Vec3::Zero() : to_vec(demand.force_n);
  const double norm = f.norm();
  if (norm > max_demand_) {
    f *= max_demand_ / norm;  // keep the direction, cap the magnitude
    ++clamped_;
  }
  const EnvState& s = env_->step(f, dt);
  ++tick_;
  protocol::EnvFeedback fb;
  fb.env_force_n = to_wire(s.env_force);
  fb.slave_position_m = to_wire(s.position);
  fb.slave_velocity_mps = to_wire(s.velocity);
  fb.in_contact = s.in_contact;
  fb.demand_zeroed = zeroed;
  fb.depth_m = s.depth;
  fb.slave_tick = tick_;
  fb.echo_sequence = sequence;
  fb.echo_timestamp_ns = timestamp_ns;
  return fb;
}

}  // namespace forcelink::slave
