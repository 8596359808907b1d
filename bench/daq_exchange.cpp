// forcelink-bench-daq: one tick's DAQ exchange through comedilib against the simulated board (umockdev) —
// the analog joint's angle in and torque out (two instruction lists), and a tick of three inputs and one
// output — beside its
// baselines in the same run: a single comedi_data_read through the same node, and the same tick done one
// comedilib call per channel. Figures: docs/PERFORMANCE.md, §9.
#include <comedilib.h>

#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "common/rt/clock.hpp"
#include "common/rt/latency_histogram.hpp"
#include "daq/analog_joint.hpp"
#include "tests/comedi_sim/simulated_board.hpp"
#include "tests/support/umockdev.hpp"

using namespace forcelink;

namespace {
nlohmann::json figures(const LatencyHistogram& h) {
  return {{"p50_us", h.quantile(0.5) * 1e-3},
          {"p99_us", h.quantile(0.99) * 1e-3},
          {"max_us", h.max() * 1e-3},
          {"count", h.count()}};
}

template <class F>
nlohmann::json time_it(int n, F&& f) {
  LatencyHistogram h;
  for (int k = 0; k < n; ++k) {
    const std::uint64_t t0 = monotonic_ns();
    f();
    h.add(monotonic_ns() - t0);
  }
  return figures(h);
}
}  // namespace

int main(int argc, char** argv) {
  forcelink::testing::rerun_under_umockdev(argv);
  const int n = argc > 1 ? std::atoi(argv[1]) : 5000;
  comedi_sim::ComediTestbed bed;
  const std::string node = bed.add({}, [](auto out, double, std::span<double> in) {
    in[0] = out[0] * 0.5;  // a wire through a divider: something that depends on the output
    in[1] = in[2] = 1.0;
  });

  nlohmann::json out;
  {
    daq::AnalogJointSettings s;
    s.board = node;
    daq::AnalogJoint joint(s, "bench");
    out["joint_tick"] = time_it(n, [&] {  // a tick: the angle in, then the torque out
      joint.sense(1e-3);                  // the plausibility check as a 1 kHz loop has it
      joint.command(0.01);
    });
    if (!joint.fault().empty()) {  // a faulted joint makes no ioctl: its figures would be no tick's
      std::fprintf(stderr, "forcelink-bench-daq: the joint faulted: %s\n", joint.fault().c_str());
      return 1;
    }
  }
  {
    daq::ComediBoard board(node);
    board.add_output({-1, 0, 0, daq::Reference::kGround}, 10.0, "out");
    for (int c = 0; c < 3; ++c) board.add_input({-1, c, 0, daq::Reference::kGround}, "in");
    const double volts[1] = {1.0};
    double in[3] = {};
    out["two_lists_3_in_1_out"] = time_it(n, [&] {  // two lists: the inputs, then the output
      board.read(in);
      board.write(volts);
    });
  }
  {
    comedi_t* dev = comedi_open(node.c_str());
    lsampl_t raw = 0;
    out["one_data_read"] = time_it(n, [&] { comedi_data_read(dev, 0, 0, 0, AREF_GROUND, &raw); });
    out["per_channel_1_out_3_in"] = time_it(n, [&] {
      comedi_data_write(dev, 1, 0, 0, AREF_GROUND, 35000);
      for (unsigned c = 0; c < 3; ++c) comedi_data_read(dev, 0, c, 0, AREF_GROUND, &raw);
    });
    comedi_close(dev);
  }
  const auto p50 = [&](const char* k) { return out[k]["p50_us"].get<double>(); };
  out["joint_tick_to_one_read_p50_ratio"] = p50("joint_tick") / p50("one_data_read");
  out["two_lists_to_per_channel_p50_ratio"] = p50("two_lists_3_in_1_out") / p50("per_channel_1_out_3_in");
  std::printf("%s\n", out.dump(2).c_str());
}
