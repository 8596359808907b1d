// A hardware device's lifecycle, from a kind registered by this test alone: configured before any slave is
// reached, activated once the Welcome is known, deactivated when the trial's loop ends, and a fault while
// active that ends the trial as a device fault (master/device.hpp).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/config/loader.hpp"
#include "common/error.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "master/trial/trial.hpp"
#include "support/error_of.hpp"
#include "support/slave_fixture.hpp"

namespace forcelink {
namespace {

/// What the toy hardware went through, in order.
std::vector<std::string> lifecycle;

struct ToyHardwareSettings {
  bool plugged_in = true;
  int lost_after_ticks = 50;  ///< [ticks] rendered before it says it is unplugged
  template <class V>
  void visit(V& v) {
    v.flag("plugged_in", plugged_in, "whether configuring finds it");
    v.integer("lost_after_ticks", lost_after_ticks, 1, 1000000, "ticks before it is lost [ticks]");
  }
};

class ToyHardware final : public master::Device {
 public:
  ToyHardware(const ToyHardwareSettings& s, const master::DeviceLimits& limits) : s_(s), limits_(limits) {
    lifecycle.emplace_back("activate");
  }
  ~ToyHardware() override { lifecycle.emplace_back("close"); }

  static master::ConfiguredDevicePtr configure(const ToyHardwareSettings& s, const master::DeviceSetup& setup) {
    if (!s.plugged_in) throw DeviceError("toy hardware: not found on the bus");
    lifecycle.emplace_back("configure");
    return std::make_unique<Configured>(s, setup.limits);
  }

  [[nodiscard]] std::string name() const override { return "toy hardware"; }
  [[nodiscard]] master::DeviceLimits limits() const override { return limits_; }
  [[nodiscard]] master::HandleState read() const override { return {}; }
  void render(const Vec3&, double) override {
    if (deactivated_) lifecycle.emplace_back("render after deactivate");
    ++rendered_;
  }
  [[nodiscard]] Fault fault() const override {
    return rendered_ >= s_.lost_after_ticks ? Fault{FaultKind::kLost, "device lost: the toy was unplugged"}
                                            : Fault{};
  }
  void deactivate() override {
    deactivated_ = true;
    lifecycle.emplace_back("deactivate");
  }

 private:
  class Configured final : public master::ConfiguredDevice {
   public:
    Configured(const ToyHardwareSettings& s, const master::DeviceLimits& limits) : s_(s), limits_(limits) {}
    master::Rig activate(const master::DeviceContext& context) override {
      lifecycle.emplace_back("welcome from " + context.welcome.environment_name);
      return {std::make_shared<ToyHardware>(s_, limits_), nullptr};
    }

   private:
    ToyHardwareSettings s_;
    master::DeviceLimits limits_;
  };

  ToyHardwareSettings s_;
  master::DeviceLimits limits_;
  int rendered_ = 0;
  bool deactivated_ = false;
};

void register_toy_hardware() {
  static const bool once = [] {
    master::DeviceKinds::registry().add(master::hardware_device_kind(
        "toy_hardware", "a test's hardware device with a lifecycle", &ToyHardware::configure));
    return true;
  }();
  (void)once;
}

master::MasterConfig toy_config(const std::string& device_keys) {
  register_toy_hardware();
  return config::load_string<master::MasterConfig>("device:\n  kind: toy_hardware\n" + device_keys,
                                                   "master.yaml");
}

TEST(DeviceLifecycle, ConfiguresBeforeTheSlaveActivatesAfterTheWelcomeAndDeactivatesWhenTheLoopEnds) {
  lifecycle.clear();
  const master::MasterConfig config = toy_config("  lost_after_ticks: 50\n");
  master::ConfiguredDevicePtr configured = master::configure_device(config);  // no slave runs yet
  EXPECT_EQ(lifecycle, std::vector<std::string>{"configure"});

  testing::SlaveFixture slave;  // the default slave: scalpel_skin
  master::TcpLockstepLink link(slave.endpoint(), config.rate_hz, "lifecycle");
  master::TrialSummary summary;
  {
    master::TrialParts parts =
        master::make_trial_parts(config, std::move(configured), link.welcome(), 1.0 / config.rate_hz);
    EXPECT_EQ(lifecycle, (std::vector<std::string>{"configure", "welcome from scalpel_skin", "activate"}));
    master::TrialOptions options;
    options.dt = 1.0 / config.rate_hz;
    summary = master::run_lockstep(link, parts, options);
    EXPECT_EQ(lifecycle.back(), "deactivate");  // as the loop ends, before the device closes
  }
  EXPECT_EQ(lifecycle, (std::vector<std::string>{"configure", "welcome from scalpel_skin", "activate",
                                                 "deactivate", "close"}));
  // The fault while active ends the trial: its kind picks the exit code, its words are the end reason.
  EXPECT_EQ(summary.end_reason, master::EndReason::kDeviceFault);
  EXPECT_EQ(summary.ended_by, "device lost: the toy was unplugged");
  EXPECT_EQ(master::exit_code(summary.end_reason), master::ExitCode::kFailure);
  EXPECT_FALSE(summary.task_finished());
  EXPECT_EQ(summary.ticks, 50u);  // the tick that rendered the 50th time is the last
}

TEST(DeviceLifecycle, HardwareThatIsNotThereFailsAtConfigureWithoutASlave) {
  lifecycle.clear();
  const master::MasterConfig config = toy_config("  plugged_in: false\n");
  EXPECT_EQ(testing::error_of([&] { (void)master::configure_device(config); }),
            "toy hardware: not found on the bus");
  EXPECT_TRUE(lifecycle.empty());
}

}  // namespace
}  // namespace forcelink
