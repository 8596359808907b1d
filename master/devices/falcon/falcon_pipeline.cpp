// The Falcon's exchange thread (master/devices/falcon/falcon_device.hpp): in real time the USB exchanges run here,
// one packet in flight, and the loop only trades latest values with it.
#include <pthread.h>
#include <sys/prctl.h>

#include <spdlog/spdlog.h>

#include "common/error.hpp"
#include "common/rt/clock.hpp"
#include "master/devices/falcon/falcon_device.hpp"

namespace forcelink::master::falcon {

void FalconDevice::start_pipeline(int priority) {
  if (pipelined()) return;
  io_priority_ = priority;
  const std::uint64_t now = monotonic_ns();
  samples_.publish({status_, now});  // the constructor's status, so that the first tick has one
  samples_.read();
  sampled_ns_ = now;
  commands_.publish({command_for(Vec3::Zero(), false), now});
  io_stop_.store(false);
  io_ = std::thread([this] { exchange_loop(); });
}

void FalconDevice::stop_pipeline() noexcept {
  if (!io_.joinable()) return;
  io_stop_.store(true, std::memory_order_release);
  io_.join();
}

// The loop's SCHED_FIFO priority for the exchanges too: a status that waits for a normal thread to be
// scheduled is as stale as one the chip held (docs/DEVICES.md, "Rate").
void FalconDevice::take_priority() {
  ::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);  // as the loop: its waits end when due, not 50 us later
  if (io_priority_ <= 0) return;
  sched_param p{};
  p.sched_priority = io_priority_;
  const bool applied = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
  io_priority_applied_.store(applied);
  if (!applied)
    spdlog::warn("falcon: SCHED_FIFO {} for the exchange thread was refused (needs root or CAP_SYS_NICE); "
                 "it runs at normal priority",
                 io_priority_);
}

// Write the newest command, wait for its status, hand it over, at once again: the rate is the device's
// round trip (on a real FTDI chip the 1 ms latency timer holds each short reply), never the loop's.
void FalconDevice::exchange_loop() {
  take_priority();
  std::uint64_t last_answer = monotonic_ns();
  Command c;
  try {
    while (!io_stop_.load(std::memory_order_acquire)) {
      const CommandSample& issued = commands_.read();
      c = issued.command;
      // A command the loop has not renewed within the status-age bound was computed from a handle no longer
      // tracked (the loop stalled, or ended and has not closed the device yet): no torque, LEDs and homing kept.
      if (monotonic_ns() - issued.issued_ns > ns_of_ms(settings_.max_status_age_ms)) c.motor = {};
      if (const auto s = exchange(c)) {
        last_answer = monotonic_ns();
        samples_.publish({*s, last_answer});
      } else if (monotonic_ns() - last_answer >
                 static_cast<std::uint64_t>(settings_.lost_after_ms) * 1'000'000) {
        io_fault_ = "the Falcon has not answered for " + std::to_string(settings_.lost_after_ms) + " ms";
        break;  // the zero below may still get through: silent is not always gone
      }
    }
  } catch (const DeviceError& e) {
    io_fault_ = e.what();
  } catch (const std::exception& e) {  // anything else would terminate and skip the destructor's zero
    io_fault_ = std::string("falcon exchange thread: ") + e.what();
  }
  if (io_stop_.load(std::memory_order_acquire)) return;  // stop_pipeline sends the final zero itself
  io_failed_.store(true, std::memory_order_release);
  c.motor = {};
  try {
    exchange(c);
  } catch (...) {  // best effort: the device is already lost
  }
}

void FalconDevice::sense() {
  if (!pipelined() || !fault_.empty()) return;
  if (io_failed_.load(std::memory_order_acquire)) return fail(io_fault_);
  bool fresh = false;
  const StatusSample& s = samples_.read(&fresh);
  if (fresh) {
    status_ = s.status;
    update_handle(static_cast<double>(s.arrived_ns - sampled_ns_) * 1e-9);  // wall time between statuses
    sampled_ns_ = s.arrived_ns;
  }
  const std::uint64_t now = monotonic_ns();
  age_ns_ = now > sampled_ns_ ? now - sampled_ns_ : 0;
  status_age_.add(age_ns_);
  handle_.age_s = static_cast<double>(age_ns_) * 1e-9;
}

}  // namespace forcelink::master::falcon
