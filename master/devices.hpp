#pragma once
// The registry of the master's devices: one row per kind in master/devices.cpp. The config's `device.kind`
// names the row; the kind's parameters sit beside it in the `device` mapping.
#include "common/config/kinds.hpp"
#include "common/model/task.hpp"
#include "master/device.hpp"
#include "master/mapping.hpp"
#include "protocol/messages.hpp"

namespace forcelink::master {

/// What a device's factory gets beside its parameters.
struct DeviceContext {
  DeviceLimits limits;
  const protocol::Welcome& welcome;  ///< the slave the trial runs against
  double dt;                         ///< [s] control period
  const TaskConfig& task;
  const MappingConfig& mapping;
  bool realtime = false;  ///< the trial runs on the real-time loop: a device may run its I/O on a thread
  int realtime_priority = 0;  ///< real time: the loop's SCHED_FIFO priority (0: none), for such a thread too
};

struct DeviceKinds {
  using Product = Rig;
  using Context = DeviceContext;
  static config::Registry<Product, Context>& registry();
};

/// The row of a device kind with parameter struct P and `Rig factory(const P&, const DeviceContext&)`.
template <class P>
config::Kind<Rig, DeviceContext> device_kind(std::string name, std::string description,
                                             Rig (*factory)(const P&, const DeviceContext&)) {
  return config::kind<Rig, DeviceContext, P>(std::move(name), std::move(description), factory);
}

using DeviceChoice = config::KindChoice<DeviceKinds>;

}  // namespace forcelink::master
