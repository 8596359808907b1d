#pragma once
// Says in the slave's log when a model's state stops being finite and when it is finite again, or why a
// hardware environment faulted (once each, not once a tick): the network thread sees every feedback, the
// loop thread cannot log.
#include <cstdint>
#include <string>

#include <spdlog/spdlog.h>

#include "protocol/messages.hpp"
#include "slave/hardware_environment.hpp"

namespace forcelink::slave {

class FaultLog {
 public:
  explicit FaultLog(std::string what) : what_(std::move(what)) {}
  /// `hardware`: the environment that answered, if it is hardware (null: a model); its fault() is asked
  /// only once a fault shows in the feedback, which the environment's thread published after setting it.
  void see(const protocol::EnvFeedback& fb, const HardwareEnvironment* hardware) {
    if (fb.model_fault == active_) return;
    active_ = fb.model_fault;
    const Fault why = active_ && hardware ? hardware->fault() : Fault{};
    if (why)
      spdlog::error("{}: {} (at tick {}): 0 V out, feedback flagged as a fault (the link stays up)", what_,
                    why.text, fb.slave_tick);
    else if (active_)
      spdlog::error(
          "{}: the model's state is not finite (or beyond the wire's +-1e6) at tick {}: demand held at zero, "
          "feedback flagged "
          "as a fault (the link stays up)",
          what_, fb.slave_tick);
    else
      spdlog::warn("{}: the model's state is within bounds again at tick {}", what_, fb.slave_tick);
  }

 private:
  std::string what_;
  bool active_ = false;
};

}  // namespace forcelink::slave
