// The real-time loops allocate nothing in steady state. A counting global allocator counts every allocation
// made on a thread once that thread is marked; the master's and the slave's loop threads are marked from
// inside their own ticks (by an instrumented device and an instrumented environment), after a warm-up.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <thread>

#include "master/link/realtime_client.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "master/trial/master_config.hpp"
#include "master/trial/realtime_trial.hpp"
#include "master/trial/recorder.hpp"
#include "slave/model_environment.hpp"
#include "slave/realtime_feedback.hpp"
#include "slave/rt/realtime_engine.hpp"
#include "slave/scalpel_skin.hpp"
#include "slave/server.hpp"

namespace {
thread_local bool t_counting = false;
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace forcelink {
namespace {

constexpr int kWarmUpTicks = 200;

/// Wraps a device; from the warm-up's end on, counts allocations on the thread that renders (the loop's).
class CountingDevice final : public master::Device {
 public:
  explicit CountingDevice(std::shared_ptr<master::Device> inner) : inner_(std::move(inner)) {}
  [[nodiscard]] std::string name() const override { return inner_->name(); }
  [[nodiscard]] master::DeviceLimits limits() const override { return inner_->limits(); }
  [[nodiscard]] master::HandleState read() const override { return inner_->read(); }
  void render(const Vec3& f, double dt) override {
    if (++ticks_ == kWarmUpTicks) t_counting = true;
    inner_->render(f, dt);
  }

 private:
  std::shared_ptr<master::Device> inner_;
  int ticks_ = 0;
};

class CountingEnvironment final : public slave::ModelEnvironment {
 public:
  CountingEnvironment() : inner_(slave::ScalpelSkinParams{}) {}
  const slave::EnvState& step(const Vec3& demand, double dt) noexcept override {
    if (++ticks_ == kWarmUpTicks) t_counting = true;
    return inner_.step(demand, dt);
  }
  [[nodiscard]] const slave::EnvState& state() const noexcept override { return inner_.state(); }
  [[nodiscard]] std::string name() const override { return inner_.name(); }
  [[nodiscard]] slave::ParameterList parameters() const override { return inner_.parameters(); }
  [[nodiscard]] std::unique_ptr<Environment> fresh() const override {
    return std::make_unique<CountingEnvironment>();
  }
  [[nodiscard]] int ticks() const { return ticks_; }

 private:
  slave::ScalpelSkin inner_;
  std::atomic<int> ticks_{0};
};

TEST(NoAllocation, TheSharedSlavesLockstepThreadAllocatesNothingInSteadyState) {
  // The lockstep controller's own thread (docs/LATENCY.md) reads, steps and answers: the environment marks
  // it after the warm-up, from inside its step.
  boost::asio::io_context io;
  slave::Server server(io, slave::SlaveConfig{},
                       boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0),
                       std::make_unique<CountingEnvironment>());
  server.start();
  std::thread network([&] { io.run(); });
  std::uint64_t allocations = 0;
  {
    master::TcpLockstepLink link({boost::asio::ip::make_address("127.0.0.1"), server.port()}, 1000.0,
                                 "counted");
    g_allocations = 0;
    for (int k = 0; k < kWarmUpTicks + 2000; ++k) link.exchange({{0.0, 0.5, -0.2}, {}, {}}, 0);
    allocations = g_allocations.load();  // before the Bye, which the thread hands to the io thread
  }
  boost::asio::post(io, [&] {
    server.stop("test over");
    io.stop();
  });
  network.join();
  EXPECT_EQ(allocations, 0u);
}

TEST(NoAllocation, TheSlavesRealtimeLoopAllocatesNothingInSteadyState) {
  boost::asio::io_context io;
  auto env = std::make_unique<CountingEnvironment>();
  auto* counted = env.get();
  slave::RealtimeFeedback feedback(io, [](const slave::PublishedFeedback&) {});  // the slave's own sink
  slave::RealtimeEngine engine(slave::SlaveConfig{}.engine_settings(), std::move(env), feedback);
  g_allocations = 0;
  feedback.start();
  engine.start();
  std::thread network([&] { io.run_for(std::chrono::milliseconds(900)); });
  for (int k = 0; k < 800; ++k) {
    engine.set_demand({{0.0, 0.5, -0.2}, {}, {}}, static_cast<std::uint32_t>(k), 0);  // a live controller
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  network
      .join();  // the network thread owns the wake-up descriptor: let it finish before the engine closes it
  engine.stop();
  feedback.close();
  ASSERT_GT(counted->ticks(), kWarmUpTicks + 100) << "the loop did not run long enough to measure";
  EXPECT_EQ(g_allocations.load(), 0u);
}

TEST(NoAllocation, TheMastersRealtimeLoopAllocatesNothingInSteadyState) {
  boost::asio::io_context io;
  slave::Server server(io, slave::SlaveConfig{}, {boost::asio::ip::make_address("127.0.0.1"), 0});
  server.start();
  std::thread slave_thread([&] { io.run(); });

  master::MasterConfig config;
  master::RealtimeClient client({boost::asio::ip::make_address("127.0.0.1"), server.port()}, "alloc", 1000.0,
                                1.0);
  client.start();
  ASSERT_TRUE(client.wait_connected(std::chrono::seconds(5))) << client.error();
  master::TrialParts parts = master::make_trial_parts(config, client.welcome(), 0.001);
  parts.rig.device = std::make_shared<CountingDevice>(parts.rig.device);  // the scenario stays the operator
  const auto csv =
      std::filesystem::temp_directory_path() / ("forcelink_alloc_" + std::to_string(::getpid()) + ".csv");
  master::Recorder recorder(csv.string(), true);
  master::TrialOptions options;
  options.max_duration_s = 1.0;
  options.sink = &recorder;
  g_allocations = 0;
  const auto summary = master::run_realtime(client, parts, options, {1000.0, 25.0, 0});
  t_counting = false;
  recorder.close();
  client.stop("done");
  boost::asio::post(io, [&] {
    server.stop("done");
    io.stop();
  });
  slave_thread.join();
  std::filesystem::remove(csv);  // the recording was only the loop's work to count
  ASSERT_GT(summary.ticks, static_cast<std::uint64_t>(kWarmUpTicks + 100));
  EXPECT_EQ(g_allocations.load(), 0u);
}

}  // namespace
}  // namespace forcelink
