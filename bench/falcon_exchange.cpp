// forcelink-bench-falcon: the Falcon driver's exchange (one command out, one status in) against the
// simulated Falcon on umockdev's simulated USB bus, beside its baseline in the same run — one bare USB
// transfer through the same bus — and the driver's own arithmetic per tick (forward kinematics, Jᵀ·F,
// packets) without any USB. Figures: docs/PERFORMANCE.md, §8.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "common/rt/clock.hpp"
#include "common/rt/latency_histogram.hpp"
#include "master/devices/falcon/falcon_device.hpp"
#include "master/devices/falcon/falcon_firmware.hpp"
#include "tests/falcon/spring_hand.hpp"
#include "tests/falcon_sim/usb_testbed.hpp"
#include "tests/support/umockdev.hpp"

using namespace forcelink;
using namespace forcelink::master::falcon;

namespace {
nlohmann::json figures(const LatencyHistogram& h) {
  return {{"p50_us", h.quantile(0.5) * 1e-3},
          {"p99_us", h.quantile(0.99) * 1e-3},
          {"p999_us", h.quantile(0.999) * 1e-3},
          {"max_us", h.max() * 1e-3},
          {"count", h.count()}};
}
}  // namespace

int main(int argc, char** argv) {
  forcelink::testing::rerun_under_umockdev(argv);
  const int n = argc > 1 ? std::atoi(argv[1]) : 5000;

  falcon_sim::FalconTestbed bed;
  falcon_sim::SimulatedFalconConfig sim;
  sim.firmware_running = true;
  sim.wall_clock = true;
  bed.add(sim, std::make_shared<testing::SpringHand>(), "BENCH001");

  nlohmann::json out;
  {
    FalconDevice device(FalconSettings{}, master::DeviceLimits{9.0, 0.04});
    for (int k = 0; k < 20000 && !device.read().ready; ++k) device.render(Vec3::Zero(), 0.001);  // homing
    LatencyHistogram exchange;
    for (int k = 0; k < n; ++k) {
      const std::uint64_t t0 = monotonic_ns();
      device.render(Vec3(0.5, -0.5, 1.0), 0.001);
      exchange.add(monotonic_ns() - t0);
    }
    out["exchange"] = figures(exchange);
  }
  {
    FtdiLink link(0, "");
    LatencyHistogram transfer;
    for (int k = 0; k < n; ++k) {
      const std::uint64_t t0 = monotonic_ns();
      link.set_latency_ms(1);  // one vendor control transfer, nothing else
      transfer.add(monotonic_ns() - t0);
    }
    out["usb_transfer"] = figures(transfer);
  }
  {
    // The driver's arithmetic per tick, no USB: decode a status, forward kinematics from the last
    // position, Jᵀ·F with saturation, encode the command.
    const FalconKinematics kin;
    const FalconMotors motors;
    const Status s{{120, -340, 560}, 0, 7};
    const Packet wire = encode(s);
    Vec3 p = kin.centre();
    LatencyHistogram arithmetic;
    double sink = 0;
    for (int k = 0; k < n * 10; ++k) {
      const std::uint64_t t0 = monotonic_ns();
      const auto st = decode_status(wire);
      if (const auto q = kin.forward(motors.angles(st->encoder), p)) p = *q;
      auto tau = kin.torques_for(p, Vec3(1, 2, 3));
      motors.saturate(*tau);
      Command c;
      for (int i = 0; i < 3; ++i) c.motor[i] = motors.command((*tau)[i]);
      sink += encode(c)[3];
      arithmetic.add(monotonic_ns() - t0);
    }
    out["driver_arithmetic"] = figures(arithmetic);
    out["driver_arithmetic"]["checksum"] = sink;
  }
  out["exchange_to_transfer_p50_ratio"] =
      out["exchange"]["p50_us"].get<double>() / out["usb_transfer"]["p50_us"].get<double>();
  out["arithmetic_to_exchange_p50_ratio"] =
      out["driver_arithmetic"]["p50_us"].get<double>() / out["exchange"]["p50_us"].get<double>();
  out["exchanges_per_s_at_p50"] = 1e6 / out["exchange"]["p50_us"].get<double>();
  std::printf("%s\n", out.dump(2).c_str());
}
