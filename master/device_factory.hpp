#pragma once
#include <memory>

#include "common/model/task.hpp"
#include "master/device.hpp"
#include "master/master_config.hpp"
#include "protocol/messages.hpp"

namespace forcelink::master {

/// The task of the config (its task_file, or the built-in rectangle).
TaskConfig load_task(const MasterConfig& config);

/// The device the config names, set up for the slave described by `welcome` and a control period dt [s].
/// Throws ConfigError / DataError.
std::unique_ptr<Device> make_device(const MasterConfig& config, const protocol::Welcome& welcome, double dt);

}  // namespace forcelink::master
