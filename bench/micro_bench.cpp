// Nanoseconds per operation of the hot pieces (Google Benchmark).
#include <benchmark/benchmark.h>

#include "master/control/mapping.hpp"
#include "protocol/codec.hpp"
#include "slave/scalpel_skin.hpp"

namespace {

using namespace forcelink;

void BM_EncodeForceDemand(benchmark::State& state) {
  std::array<std::uint8_t, 256> buf{};
  const protocol::ForceDemand d{{0.1, 0.2, 0.3}, {0.01, 0.02, 0.03}, {0.1, 0.0, -0.1}};
  std::uint32_t seq = 0;
  for (auto _ : state) benchmark::DoNotOptimize(protocol::encode(d, {seq++, 123, 0}, buf));
}
BENCHMARK(BM_EncodeForceDemand);

void BM_DecodeEnvFeedback(benchmark::State& state) {
  const auto frame = protocol::encode(
      protocol::EnvFeedback{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, true, false, 0.001, 1, 2, 3}, {});
  protocol::FrameDecoder decoder;
  for (auto _ : state) {
    decoder.feed(frame);
    benchmark::DoNotOptimize(protocol::decode(decoder.header(), decoder.payload()));
    decoder.next();
  }
}
BENCHMARK(BM_DecodeEnvFeedback);

void BM_ScalpelSkinStepInContact(benchmark::State& state) {
  slave::ScalpelSkinParams p;
  p.initial_position_m = {-0.002, 0, 0};
  slave::ScalpelSkin s(p);
  for (auto _ : state) benchmark::DoNotOptimize(s.step({-0.3, 0.1, 0.0}, 0.001));
}
BENCHMARK(BM_ScalpelSkinStepInContact);

void BM_VelocityForceMapping(benchmark::State& state) {
  const master::Mapping m(master::MappingConfig{});
  const protocol::EnvFeedback fb;
  Vec3 v(0.01, 0.02, 0.03);
  for (auto _ : state) {
    const Vec3 fs = m.demand(Vec3(0.01, 0, 0), v, fb);
    benchmark::DoNotOptimize(m.operator_force(fs, fb));
  }
}
BENCHMARK(BM_VelocityForceMapping);

}  // namespace

BENCHMARK_MAIN();
