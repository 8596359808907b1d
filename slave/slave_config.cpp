#include "slave/slave_config.hpp"

namespace forcelink::slave {

std::unique_ptr<Environment> make_environment(const EnvironmentConfig& c) {
  return c.model.make({});
}

}  // namespace forcelink::slave
