#include "slave/in_process_link.hpp"

#include "common/rt/clock.hpp"

namespace forcelink::slave {

InProcessLink::InProcessLink(const SlaveConfig& config, double rate_hz)
    : core_(make_environment(config.environment), config.demand_rules()) {
  welcome_.version = {protocol::kVersionMajor, protocol::kVersionMinor};
  welcome_.session_id = 1;
  welcome_.control_period_ns = period_ns_of(rate_hz);
  period_s_ = static_cast<double>(welcome_.control_period_ns) * 1e-9;
  welcome_.environment_name = core_.environment().name();
  welcome_.parameters = welcome_parameters(core_.environment(), config.demand_rules());
  if (HardwareEnvironment* hardware = core_.hardware()) hardware->activate();  // configured by the registry; closing it puts 0 V out
}

protocol::EnvFeedback InProcessLink::exchange(const protocol::ForceDemand& demand,
                                              std::uint64_t timestamp_ns) {
  return core_.step(demand, false, sequence_++, timestamp_ns, period_s_);
}

}  // namespace forcelink::slave
