#include "slave/hardware_environment.hpp"

#include <mutex>
#include <stdexcept>

#include "common/rt/clock.hpp"
#include "slave/rt/hardware_lease.hpp"

namespace forcelink::slave {

HardwareEnvironment::HardwareEnvironment() : lease_(std::make_shared<HardwareLease>()) {}

std::unique_ptr<HardwareEnvironment> HardwareEnvironment::lend() {
  if (lease_->lent.exchange(true)) throw std::logic_error("the hardware environment is lent already");
  lease_->last_step_ns.store(monotonic_ns());
  { std::lock_guard wait_out(lease_->stepping); }  // a tick in flight finishes before the borrower steps
  return std::make_unique<BorrowedEnvironment>(*this);
}

}  // namespace forcelink::slave
