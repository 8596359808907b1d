#pragma once
// The message of the DeviceError a call throws, and whether a text says a part, for tests that check what an
// error says.
#include <gtest/gtest.h>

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

inline void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "missing \"" << part << "\" in: " << text;
}

}  // namespace forcelink::testing
