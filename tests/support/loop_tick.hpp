#pragma once
// The control loops' tick, for tests that step a model, a device or a board as the loops do (one name for
// every test file: a unity build compiles several of them as one translation unit).

namespace forcelink::testing {

inline constexpr double kDt = 0.001;  ///< [s] the 1 kHz loops' period

}  // namespace forcelink::testing
