#pragma once
// Shared pieces of forcelink-bench: distributions as JSON, a deadline, a loopback address.
#include <cstdint>
#include <string>

#include <boost/asio/ip/tcp.hpp>
#include <nlohmann/json.hpp>

#include "common/rt/clock.hpp"
#include "common/rt/latency_histogram.hpp"

namespace forcelink::bench {

using nlohmann::json;

/// p50, p99, p99.9 and max of a histogram, in µs.
inline json distribution_us(const LatencyHistogram& h) {
  return {{"p50_us", static_cast<double>(h.quantile(0.5)) * 1e-3},
          {"p99_us", static_cast<double>(h.quantile(0.99)) * 1e-3},
          {"p999_us", static_cast<double>(h.quantile(0.999)) * 1e-3},
          {"max_us", static_cast<double>(h.max()) * 1e-3},
          {"count", h.count()}};
}

inline double ratio(double value, double baseline) {
  return baseline > 0 ? value / baseline : 0.0;
}

class Deadline {
 public:
  explicit Deadline(double seconds) : end_(monotonic_ns() + static_cast<std::uint64_t>(seconds * 1e9)) {}
  [[nodiscard]] bool passed() const { return monotonic_ns() >= end_; }

 private:
  std::uint64_t end_;
};

inline boost::asio::ip::tcp::endpoint loopback(std::uint16_t port) {
  return {boost::asio::ip::make_address("127.0.0.1"), port};
}

}  // namespace forcelink::bench
