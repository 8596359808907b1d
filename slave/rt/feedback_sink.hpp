#pragma once
// Where the slave's real-time loop puts each tick's feedback. The loop knows nothing of the network: the
// network side implements this (slave/realtime_feedback.hpp: the realtime controller's frame written at
// once, the observers' handed to the network thread); a test implements it to watch the loop.
#include "protocol/messages.hpp"

namespace forcelink::slave {

class FeedbackSink {
 public:
  virtual ~FeedbackSink() = default;
  /// The thread that stepped the environment (the loop's, or the network thread's for a step brought
  /// forward), one call per step: no blocking, no allocation, no throw.
  virtual void publish(const protocol::EnvFeedback& feedback) noexcept = 0;
};

}  // namespace forcelink::slave
