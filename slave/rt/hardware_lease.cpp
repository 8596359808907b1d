#include "slave/rt/hardware_lease.hpp"

#include "common/rt/clock.hpp"

namespace forcelink::slave {

BorrowedEnvironment::BorrowedEnvironment(HardwareEnvironment& owner)
    : HardwareEnvironment(owner.lease()), env_(owner) {
  state_ = owner.state();
}

BorrowedEnvironment::~BorrowedEnvironment() {
  lease()->lent.store(false, std::memory_order_release);
}

void BorrowedEnvironment::sense(double dt) noexcept {
  std::lock_guard hold(lease()->stepping);
  env_.sense(dt);
  state_ = env_.state();
}

const EnvState& BorrowedEnvironment::step(const Vec3& demand, double dt) noexcept {
  std::lock_guard hold(lease()->stepping);
  state_ = env_.step(demand, dt);
  fault_ = env_.fault();
  lease()->last_step_ns.store(monotonic_ns(), std::memory_order_relaxed);
  return state_;
}

}  // namespace forcelink::slave
