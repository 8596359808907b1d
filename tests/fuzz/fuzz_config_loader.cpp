// Arbitrary text as a slave's and a master's configuration: a ConfigError is the only acceptable failure.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/config/loader.hpp"
#include "master/trial/master_config.hpp"
#include "slave/slave_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    forcelink::config::load_string<forcelink::slave::SlaveConfig>(text, "fuzz.yaml");
  } catch (const forcelink::ConfigError&) {
  }
  try {
    forcelink::config::load_string<forcelink::master::MasterConfig>(text, "fuzz.yaml");
  } catch (const forcelink::ConfigError&) {
  }
  return 0;
}
