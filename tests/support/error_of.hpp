#pragma once
// The message of the DeviceError a call throws, for tests that check what an error says.
#include <functional>
#include <string>

#include "common/error.hpp"

namespace forcelink::testing {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const DeviceError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace forcelink::testing
