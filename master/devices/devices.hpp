#pragma once
// The registry of the master's devices: one row per kind in master/devices/devices.cpp. The config's `device.kind`
// names the row; the kind's parameters sit beside it in the `device` mapping. A row's factory configures
// (before any network step: DeviceSetup), and what it returns activates once the Welcome is known
// (DeviceContext): device_kind for a simulated kind, whose configure is trivial, hardware_device_kind for one
// that checks its hardware first (master/devices/device.hpp, the lifecycle).
#include <memory>

#include "common/config/kinds.hpp"
#include "common/model/task.hpp"
#include "master/control/mapping.hpp"
#include "master/devices/device.hpp"
#include "protocol/messages.hpp"

namespace forcelink::master {

/// What configuring a device gets beside its parameters: what is known before the slave is reached.
struct DeviceSetup {
  DeviceLimits limits;
};

/// What activating a device gets: the slave it runs against, and the trial.
struct DeviceContext {
  DeviceLimits limits;
  const protocol::Welcome& welcome;  ///< the slave the trial runs against
  double dt;                         ///< [s] control period
  const TaskConfig& task;
  const MappingConfig& mapping;
  bool realtime = false;  ///< the trial runs on the real-time loop: a device may run its I/O on a thread
  int realtime_priority = 0;  ///< real time: the loop's SCHED_FIFO priority (0: none), for such a thread too
};

using ConfiguredDevicePtr = std::unique_ptr<ConfiguredDevice>;

struct DeviceKinds {
  using Product = ConfiguredDevicePtr;
  using Context = DeviceSetup;
  static config::Registry<Product, Context>& registry();
};

/// A simulated kind configured: its parameters kept, the device built by its factory at activation.
template <class P>
class BuiltAtActivation final : public ConfiguredDevice {
 public:
  using Factory = Rig (*)(const P&, const DeviceContext&);
  BuiltAtActivation(const P& params, Factory factory) : params_(params), factory_(factory) {}
  [[nodiscard]] Rig activate(const DeviceContext& context) override { return factory_(params_, context); }

 private:
  P params_;
  Factory factory_;
};

/// The row of a simulated device kind with parameter struct P and `Rig factory(const P&, const
/// DeviceContext&)`: nothing to check before the network, the factory runs at activation.
template <class P>
config::Kind<ConfiguredDevicePtr, DeviceSetup> device_kind(std::string name, std::string description,
                                                           Rig (*factory)(const P&, const DeviceContext&)) {
  return config::kind<ConfiguredDevicePtr, DeviceSetup, P>(
      std::move(name), std::move(description), [factory](const P& params, const DeviceSetup&) {
        return ConfiguredDevicePtr(std::make_unique<BuiltAtActivation<P>>(params, factory));
      });
}

/// The row of a hardware device kind: its parameters P here; its `configure(const P&, const DeviceSetup&)`,
/// which checks the hardware before any network step (throws ConfigError / DeviceError) and returns what
/// activates it, filled by the kind's own library (DeviceFactorySlot<P>::fill, in the library's provide
/// function) in the programs that link it.
template <class P>
using DeviceFactorySlot = config::FactorySlot<ConfiguredDevicePtr, DeviceSetup, P>;
template <class P>
config::Kind<ConfiguredDevicePtr, DeviceSetup> hardware_device_kind(std::string name, std::string description,
                                                                    std::string library) {
  auto configure = DeviceFactorySlot<P>::factory_of(name, std::move(library));
  return config::kind<ConfiguredDevicePtr, DeviceSetup, P>(std::move(name), std::move(description),
                                                           std::move(configure));
}

/// The row of a hardware kind whose code is linked in wherever the row is (a test's own kind): its
/// `configure` named directly, no library slot.
template <class P>
config::Kind<ConfiguredDevicePtr, DeviceSetup> hardware_device_kind(
    std::string name, std::string description, ConfiguredDevicePtr (*configure)(const P&, const DeviceSetup&)) {
  return config::kind<ConfiguredDevicePtr, DeviceSetup, P>(std::move(name), std::move(description), configure);
}

using DeviceChoice = config::KindChoice<DeviceKinds>;

}  // namespace forcelink::master
