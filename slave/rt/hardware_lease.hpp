#pragma once
// A hardware environment lent by the real-time loop to a lockstep controller (HardwareEnvironment::lend,
// RealtimeEngine::lockstep_environment): one arm, two possible steppers, and a lock only the borrower ever
// waits on — the loop try-locks it and, failing, leaves the tick to the borrower.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

#include "slave/hardware_environment.hpp"

namespace forcelink::slave {

/// Owned by the hardware environment, shared by the loop and the borrower (which may outlive the engine).
struct HardwareLease {
  std::mutex stepping;  ///< held by whoever steps the hardware: the loop (try_lock), or the borrower
  std::atomic<bool> lent{false};
  std::atomic<std::uint64_t> last_step_ns{0};
};

/// The hardware environment as a lockstep controller sees it: each step under the lease's lock, the state
/// copied out under it. Dropping it gives the environment back to the loop. Its lifecycle is its owner's:
/// activating, deactivating or suspending the view does nothing.
class BorrowedEnvironment final : public HardwareEnvironment {
 public:
  explicit BorrowedEnvironment(HardwareEnvironment& owner);
  ~BorrowedEnvironment() override;

  void sense(double dt) noexcept override;
  const EnvState& step(const Vec3& demand, double dt) noexcept override;
  [[nodiscard]] const EnvState& state() const noexcept override { return state_; }
  [[nodiscard]] std::string name() const override { return env_.name(); }
  [[nodiscard]] ParameterList parameters() const override { return env_.parameters(); }
  void activate() override {}
  void deactivate() noexcept override {}
  void standby(bool /*on*/) noexcept override {}
  [[nodiscard]] Fault fault() const noexcept override { return fault_; }

 private:
  HardwareEnvironment& env_;
  EnvState state_;
  Fault fault_;
};

}  // namespace forcelink::slave
