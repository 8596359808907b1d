#pragma once
// One physical thing as the slave's environment (analog_arm: a real arm on a board). It goes configure →
// activate → deactivate (→ fault), as ros2_control's hardware components do (docs/ARCHITECTURE.md,
// "Hardware lifecycle"): its constructor configures (the board opened, its subdevices, channels and ranges
// checked; nothing enabled); whoever owns it activates it before its first step — RealtimeEngine::start, on
// the thread that starts the loop, or the in-process link — and deactivates it after its last (zero out).
// A fault while active lasts: the environment has made itself safe, and every later feedback says so.
//
// It cannot be copied: it owns a lease, through which the real-time loop lends it to a lockstep controller
// (lend()) instead of a fresh copy, and the loop only ever try-locks (slave/rt/hardware_lease.hpp).
#include <memory>

#include "common/rt/fault.hpp"
#include "slave/environment.hpp"

namespace forcelink::slave {

struct HardwareLease;

class HardwareEnvironment : public Environment {
 public:
  /// Activate: the first reading taken, the amplifier enabled. Throws DeviceError. Once: a second call does
  /// nothing.
  virtual void activate() = 0;
  /// Deactivate: 0 V out after the last step (the amplifier stays as it is until the environment closes).
  virtual void deactivate() noexcept = 0;
  /// While `on`, 0 V out and the amplifier disabled (the process is about to be stopped, SIGTSTP); off
  /// again: the amplifier enabled, at 0 V until the next step.
  virtual void standby(bool on) noexcept = 0;
  /// The fault state: why it cannot go on (a broken sensor wire, a lost board), or none. Once set it stays.
  [[nodiscard]] virtual Fault fault() const noexcept = 0;

  /// The lease the loop and a borrower share; the environment's own, or, for a lent view, its owner's.
  [[nodiscard]] const std::shared_ptr<HardwareLease>& lease() const noexcept { return lease_; }
  /// Lends this environment to a lockstep controller (RealtimeEngine::lockstep_environment): a view that
  /// steps it under the lease's lock; dropping the view gives it back. Throws std::logic_error when it is
  /// lent already (one lease at a time).
  [[nodiscard]] std::unique_ptr<HardwareEnvironment> lend();

 protected:
  HardwareEnvironment();  ///< with a lease of its own
  explicit HardwareEnvironment(std::shared_ptr<HardwareLease> owners) : lease_(std::move(owners)) {}

 private:
  std::shared_ptr<HardwareLease> lease_;
};

/// The environment as hardware, or null for a model (asked once, where the environment is taken over).
inline HardwareEnvironment* as_hardware(Environment& env) noexcept {
  return dynamic_cast<HardwareEnvironment*>(&env);
}
inline const HardwareEnvironment* as_hardware(const Environment& env) noexcept {
  return dynamic_cast<const HardwareEnvironment*>(&env);
}

}  // namespace forcelink::slave
