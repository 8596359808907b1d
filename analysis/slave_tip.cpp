#include "analysis/slave_tip.hpp"

#include "common/config/loader.hpp"
#include "common/error.hpp"
#include "common/model/environment_kind.hpp"
#include "slave/slave_config.hpp"

namespace forcelink::analysis {

ReachAccumulator::TipOf slave_tip(const std::string& slave_config) {
  if (slave_config.empty()) return {};
  const auto config = config::load_file<slave::SlaveConfig>(slave_config);
  const auto& model = config.environment.model;
  const EnvironmentKind& kind = environment_kind_of(model.name());
  const config::NamedValues welcome = model.described();  // what the slave's Welcome would say
  if (!kind.offers(welcome).reach_task)
    throw ConfigError(slave_config + ": environment.model is " + model.name() +
                      "; the reach task is the manipulator3's");
  return [tip = kind.tip, welcome](const Vec3& p) { return tip(p, welcome); };
}

}  // namespace forcelink::analysis
