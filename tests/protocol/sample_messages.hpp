#pragma once
// One message of every type with every field set to a distinct, non-default value.
#include <vector>

#include "protocol/messages.hpp"

namespace forcelink::protocol::testing {

inline std::vector<Message> every_message_type() {
  Welcome welcome{
      {1, 0}, 0x0102030405060708ull, 2'000'000, "scalpel_skin", {{"mass_kg", 0.05}, {"B_Nspm", 2.0}}};
  EnvFeedback feedback{{-1.5, 0.25, -0.125}, {-0.004, 0.1, -0.05}, {0.01, -0.2, 0.3}, true, true, 0.004,
                       123456789012ull,      0xDEADBEEFu,          987654321ull};
  feedback.demand_wait_ns = 456'789;
  return {Hello{{1, 0}, Role::kObserver, Mode::kLockstep, 500.0, "falcon-master"},
          welcome,
          Reject{RejectCode::kControllerBusy, "controller 'a' holds control since 12:00:00"},
          ForceDemand{{1.25, -2.5, 3.75}, {0.01, -0.02, 0.03}, {-0.1, 0.2, -0.3}},
          feedback,
          Heartbeat{},
          Bye{"operator finished"}};
}

}  // namespace forcelink::protocol::testing
