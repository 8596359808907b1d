#pragma once
// What the tests of the lockstep controller's own reader use, in the clear and over TLS
// (tests/slave/server_test.cpp, tests/net/tls_test.cpp): the process's thread count, a burst of demands as
// one write, and a sender that finds out when the slave closes on it.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <thread>
#include <vector>

#include "common/error.hpp"
#include "protocol/codec.hpp"

namespace forcelink::testing {

/// The threads of this process (the slave fixture runs in it).
inline std::size_t thread_count() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& task : std::filesystem::directory_iterator("/proc/self/task")) ++n;
  return n;
}

/// The thread count once it is `n`, or what it is after 5 s.
inline std::size_t threads_once(std::size_t n) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (thread_count() != n && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return thread_count();
}

/// Calls send_one until the slave closes the connection (a send throws NetworkError) or 10 s pass; whether
/// it closed.
inline bool closed_while_sending(const std::function<void()>& send_one) {
  for (const auto start = std::chrono::steady_clock::now();
       std::chrono::steady_clock::now() - start < std::chrono::seconds(10);) {
    try {
      send_one();
    } catch (const NetworkError&) {
      return true;
    }
  }
  return false;
}

/// Demands `first` to `last` (their sequence numbers) as the bytes of one write: demand k pushes 0.01·k N.
inline std::vector<std::uint8_t> demand_burst(std::uint32_t first, std::uint32_t last) {
  std::vector<std::uint8_t> burst;
  for (std::uint32_t k = first; k <= last; ++k) {
    const auto f = protocol::encode(protocol::ForceDemand{{0, 0.01 * k, 0}, {}, {}}, {k, 1000 + k, 0});
    burst.insert(burst.end(), f.begin(), f.end());
  }
  return burst;
}

}  // namespace forcelink::testing
