#pragma once
// The registry of the master's devices: one row per kind in master/devices/devices.cpp. The config's `device.kind`
// names the row; the kind's parameters sit beside it in the `device` mapping.
#include "common/config/kinds.hpp"
#include "common/model/task.hpp"
#include "master/control/mapping.hpp"
#include "master/devices/device.hpp"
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

/// The row of a hardware kind: its parameters P here, its factory filled by its own library
/// (DeviceFactorySlot<P>::fill, in the library's provide function) in the programs that link it.
template <class P>
using DeviceFactorySlot = config::FactorySlot<Rig, DeviceContext, P>;
template <class P>
config::Kind<Rig, DeviceContext> hardware_device_kind(std::string name, std::string description,
                                                      std::string library) {
  auto factory = DeviceFactorySlot<P>::factory_of(name, std::move(library));
  return config::kind<Rig, DeviceContext, P>(std::move(name), std::move(description), std::move(factory));
}

using DeviceChoice = config::KindChoice<DeviceKinds>;

}  // namespace forcelink::master
