#pragma once
// Simulated Falcons on a simulated USB bus, below libusb (docs/DEVICES.md, "The simulated Falcon"):
// umockdev's test bed gives each a sysfs entry and a /dev/bus/usb node, and answers the node's usbdevfs
// ioctls from here — claim, control and bulk URBs submitted, reaped and discarded — so the driver that runs
// on a real Falcon runs unchanged against the simulation. The program under test needs umockdev's preload
// library (umockdev-wrapper, or run_under_testbed() for a child) and sees only these devices.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tests/falcon_sim/simulated_falcon.hpp"

using UMockdevTestbed = struct _UMockdevTestbed;

namespace forcelink::falcon_sim {

class FalconNode;

class FalconTestbed {
 public:
  FalconTestbed();
  ~FalconTestbed();
  FalconTestbed(const FalconTestbed&) = delete;
  FalconTestbed& operator=(const FalconTestbed&) = delete;

  /// Plugs in a Falcon; returns its index in plug order.
  std::size_t add(SimulatedFalconConfig config, std::shared_ptr<master::Device> hand,
                  const std::string& serial);
  /// Pulls its cable: every later request fails as on a real unplug, and it leaves the bus listing.
  void unplug(std::size_t index);
  /// Runs f(SimulatedFalcon&) with the USB handler held off.
  template <class F>
  auto with(std::size_t index, F&& f);
  /// While true, claiming the interface fails as when another process holds it.
  void set_claimed_elsewhere(std::size_t index, bool claimed);

  /// The test bed's root (UMOCKDEV_DIR for a child process).
  [[nodiscard]] std::string root() const;

 private:
  UMockdevTestbed* testbed_ = nullptr;
  std::vector<std::unique_ptr<FalconNode>> falcons_;

 public:
  std::mutex& mutex_of(std::size_t index);
  SimulatedFalcon& falcon_of(std::size_t index);
};

template <class F>
auto FalconTestbed::with(std::size_t index, F&& f) {
  std::lock_guard lock(mutex_of(index));
  return f(falcon_of(index));
}

/// A synthetic firmware image the simulated boot loader accepts: the Falcon image's first bytes, then a
/// deterministic pattern (not Novint's firmware, which forcelink does not ship).
std::vector<std::uint8_t> synthetic_firmware(std::size_t bytes = 8192);

}  // namespace forcelink::falcon_sim
