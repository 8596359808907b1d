// A real-time trial's step over a skipped deadline: the master's loop (RealtimeClient, run_realtime) against
// a real slave over loopback, with a device whose read stalls the loop once for 4.5 periods. The step after
// the stall must span all the time since the step before, as the hand moved all that time: the velocity
// estimate, the passivity ports' work and a simulated hand's dynamics all take the step's dt.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>
#include <vector>

#include "common/trial/vector_sink.hpp"
#include "master/link/realtime_client.hpp"
#include "master/trial/realtime_trial.hpp"
#include "master/trial/trial.hpp"
#include "support/slave_fixture.hpp"

namespace forcelink {
namespace {

/// The shipped operator's device, whose read at the 200th tick takes 4.5 ms, and which keeps every dt its
/// render was given.
class StallingOnceDevice final : public master::Device {
 public:
  explicit StallingOnceDevice(std::shared_ptr<master::Device> inner) : inner_(std::move(inner)) {}
  [[nodiscard]] std::string name() const override { return inner_->name(); }
  [[nodiscard]] master::DeviceLimits limits() const override { return inner_->limits(); }
  [[nodiscard]] master::HandleState read() const override {
    if (dts.size() == 200) std::this_thread::sleep_for(std::chrono::microseconds(4500));
    return inner_->read();
  }
  void render(const Vec3& f, double dt) override {
    dts.push_back(dt);
    inner_->render(f, dt);
  }
  std::vector<double> dts;

 private:
  std::shared_ptr<master::Device> inner_;
};

TEST(RealtimeElapsed, TheStepAfterASkippedDeadlineSpansEveryPeriodSinceTheLastStep) {
  testing::SlaveFixture slave(slave::SlaveConfig{});
  const master::MasterConfig config;
  master::RealtimeClient client(slave.endpoint(), "elapsed", config.rate_hz, config.reconnect_max_s);
  client.start();
  ASSERT_TRUE(client.wait_connected(std::chrono::seconds(5))) << client.error();
  const double period = 1.0 / config.rate_hz;
  master::TrialParts parts = master::make_trial_parts(config, client.welcome(), period);
  auto device = std::make_shared<StallingOnceDevice>(parts.rig.device);
  parts.rig.device = device;
  VectorSink sink;
  master::TrialOptions options;
  options.dt = period;
  options.max_duration_s = 0.5;
  options.sink = &sink;
  master::run_realtime(client, parts, options, {});
  client.stop("test over");

  ASSERT_EQ(device->dts.size(), sink.rows.size());
  ASSERT_GT(sink.rows.size(), 201u);
  std::size_t spanning = 0;    // steps that spanned more than a period: the stall's, and any the host made
  double after_the_stall = 0;  // the longest span of the steps that follow the stalled 200th
  for (std::size_t i = 1; i < sink.rows.size(); ++i) {
    const double since_last = sink.rows[i].t_s - sink.rows[i - 1].t_s;
    EXPECT_NEAR(device->dts[i], since_last, 1e-9) << "step " << i;
    spanning += since_last > 1.5 * period ? 1 : 0;
    if (i == 201 || i == 202) after_the_stall = std::max(after_the_stall, since_last);
  }
  EXPECT_GT(after_the_stall, 3.5 * period) << "the stall skipped no deadline";
  std::printf("%zu of %zu steps spanned more than a period\n", spanning, sink.rows.size());
}

}  // namespace
}  // namespace forcelink
