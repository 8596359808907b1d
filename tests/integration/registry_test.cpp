// The proof that a new environment or device is one file and one config: a toy environment and a toy device,
// registered from this test alone, configured from YAML text and run as a lockstep trial over TCP; the shipped
// hardware kinds, loaded and described where their libraries are not linked, and refused when built. And the
// finiteness guard: an environment that diverges is a fault the slave reports, not a link it drops.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>
#include <utility>

#include "common/config/loader.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "master/trial/trial.hpp"
#include "slave/environments.hpp"
#include "slave/model_environment.hpp"
#include "support/lockstep_rows.hpp"
#include "support/slave_fixture.hpp"
#include "support/source_dir.hpp"

namespace forcelink {
namespace {

// A massless spring: the slave sits where the demand balances it, x = F/k. Its whole model in one line.
struct ToySpringParams {
  double stiffness_npm = 10.0;
  template <class V>
  void visit(V& v) {
    v.number("stiffness_npm", stiffness_npm, config::positive(), "k [N/m]");
  }
};
class ToySpring final : public slave::ModelEnvironment {
 public:
  explicit ToySpring(const ToySpringParams& p) : p_(p) {}
  const slave::EnvState& step(const Vec3& demand, double) noexcept override {
    s_.position = demand / p_.stiffness_npm;
    s_.env_force = demand;
    return s_;
  }
  [[nodiscard]] const slave::EnvState& state() const noexcept override { return s_; }
  [[nodiscard]] std::string name() const override { return "toy_spring"; }
  [[nodiscard]] slave::ParameterList parameters() const override {
    return {{"stiffness_npm", p_.stiffness_npm}};
  }
  [[nodiscard]] std::unique_ptr<Environment> fresh() const override {
    return std::make_unique<ToySpring>(p_);
  }

 private:
  ToySpringParams p_;
  slave::EnvState s_;
};

// Diverges on purpose: each step multiplies the velocity by `growth`, so it overflows to inf, then NaN.
struct DivergingParams {
  double growth = 1e10;  // (a Welcome parameter must stay within ±1e12)
  template <class V>
  void visit(V& v) {
    v.number("growth", growth, config::positive(), "velocity factor per step");
  }
};
class Diverging final : public slave::ModelEnvironment {
 public:
  explicit Diverging(const DivergingParams& p) : p_(p) { s_.velocity = {1, 0, 0}; }
  const slave::EnvState& step(const Vec3& demand, double dt) noexcept override {
    s_.velocity = s_.velocity * p_.growth + demand;
    s_.position += dt * s_.velocity;
    s_.env_force = s_.velocity - s_.velocity;  // inf − inf = NaN once it has overflowed
    return s_;
  }
  [[nodiscard]] const slave::EnvState& state() const noexcept override { return s_; }
  [[nodiscard]] std::string name() const override { return "toy_diverging"; }
  [[nodiscard]] slave::ParameterList parameters() const override { return {{"growth", p_.growth}}; }
  [[nodiscard]] std::unique_ptr<Environment> fresh() const override {
    return std::make_unique<Diverging>(p_);
  }

 private:
  DivergingParams p_;
  slave::EnvState s_;
};

// A handle held still at a configured position for a configured number of ticks: device and scenario.
struct HeldHandleSettings {
  Vec3 hold_m = Vec3::Zero();
  int ticks = 100;
  template <class V>
  void visit(V& v) {
    v.vec3("hold_m", hold_m, config::between(-1, 1), "where the handle is held [m]");
    v.integer("ticks", ticks, 1, 1000000, "how long [ticks]");
  }
};
class HeldHandle final : public master::Device, public master::Scenario {
 public:
  HeldHandle(const HeldHandleSettings& s, const master::DeviceLimits& limits) : s_(s), limits_(limits) {}
  static master::Rig rig(const HeldHandleSettings& s, const master::DeviceContext& c) {
    return master::simulated_rig<HeldHandle>(s, c.limits);
  }
  [[nodiscard]] std::string name() const override { return "held handle"; }
  [[nodiscard]] master::DeviceLimits limits() const override { return limits_; }
  [[nodiscard]] master::HandleState read() const override { return {s_.hold_m, Vec3::Zero(), true}; }
  void render(const Vec3& force, double) override {
    ++done_;
    rendered_ = force;
  }
  [[nodiscard]] bool finished() const override { return done_ >= s_.ticks; }

 private:
  HeldHandleSettings s_;
  master::DeviceLimits limits_;
  int done_ = 0;
  Vec3 rendered_ = Vec3::Zero();
};

void register_toys() {
  static const bool once = [] {
    slave::EnvironmentKinds::registry().add(
        slave::environment_kind<ToySpring, ToySpringParams>("toy_spring", "a test's massless spring"));
    slave::EnvironmentKinds::registry().add(
        slave::environment_kind<Diverging, DivergingParams>("toy_diverging", "a test's diverging model"));
    master::DeviceKinds::registry().add(
        master::device_kind("toy_held", "a test's held handle", &HeldHandle::rig));
    return true;
  }();
  (void)once;
}

testing::LockstepTrial lockstep_trial(const std::string& slave_yaml, const std::string& master_yaml) {
  testing::SlaveFixture slave(config::load_string<slave::SlaveConfig>(slave_yaml, "slave.yaml"));
  const auto config = config::load_string<master::MasterConfig>(master_yaml, "master.yaml");
  master::TcpLockstepLink link(slave.endpoint(), config.rate_hz, "toy");
  return testing::lockstep_trial(link, config);
}

TEST(Registries, AToyEnvironmentAndAToyDeviceRunALockstepTrialOverTcp) {
  register_toys();
  const testing::LockstepTrial t = lockstep_trial("environment:\n  model: toy_spring\n  toy_spring:\n    stiffness_npm: 50\n",
                                 "mapping:\n  kind: position_force\n  stiffness_npm: 20\n"
                                 "device:\n  kind: toy_held\n  hold_m: [0.005, 0, 0]\n  ticks: 200\n");
  EXPECT_EQ(t.summary.ended_by, "task finished");
  ASSERT_EQ(t.rows.size(), 200u);
  // F_s = k·p = 20·0.005 = 0.1 N (eq. 1); the toy spring sits at F/k = 0.1/50 = 2 mm.
  EXPECT_DOUBLE_EQ(t.rows.back().demand_n[0], 0.1);
  EXPECT_NEAR(t.rows.back().slave_position_m[0], 0.002, 1e-15);
}

TEST(Registries, AnUnknownKindIsRefusedAtLoadNamingTheKindsThatExist) {
  try {
    config::load_string<slave::SlaveConfig>("environment:\n  model: arm7dof\n", "slave.yaml");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(
        std::string(e.what()).find("slave.yaml:2: key 'environment.model': must be one of {scalpel_skin, "
                                   "arm1dof"),
        std::string::npos)
        << e.what();
  }
}

TEST(Registries, TheWelcomeDescribesTheEnvironmentThatRunsNotTheConfig) {
  // A hardware environment is handed to the server; the config still names the default scalpel.
  ToySpringParams p;
  p.stiffness_npm = 42.0;
  testing::SlaveFixture slave(slave::SlaveConfig{}, std::make_unique<ToySpring>(p));
  // An observer is told of the running instance; a lockstep controller of the fresh one it will step.
  for (const auto& [role, mode] : {std::pair{protocol::Role::kObserver, protocol::Mode::kRealtime},
                                   std::pair{protocol::Role::kController, protocol::Mode::kLockstep}}) {
    protocol::Welcome w;
    auto s = slave.join(role, mode, "who-runs", &w);
    EXPECT_EQ(w.environment_name, "toy_spring");
    ASSERT_FALSE(w.parameters.empty());
    EXPECT_EQ(w.parameters.front(), (std::pair<std::string, double>{"stiffness_npm", 42.0}));
    EXPECT_EQ(w.parameters.back().first, "max_demand");
  }
}

// What building a kind says, or "(built)".
template <class Build>
std::string build_error(Build build) {
  try {
    build();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(built)";
}

TEST(Registries, AProgramWithoutTheHardwareLibrariesLoadsAndDescribesTheirKindsButOpensNone) {
  // This program links forcelink_master and forcelink_slave, not forcelink_falcon nor either analog arm's
  // library: the shipped hardware configs load, the analog arm says what its Welcome would, and building
  // any of them is refused naming the library that has its code.
  using testing::source_file;
  const auto slave = config::load_file<slave::SlaveConfig>(source_file("configs/slave-analog-arm.yaml"));
  const config::NamedValues described = slave.environment.model.described();
  const auto rad_per_volt = std::find_if(described.begin(), described.end(),
                                         [](const auto& kv) { return kv.first == "rad_per_volt"; });
  EXPECT_NE(rad_per_volt, described.end());
  const std::string env_error = build_error([&] { slave::make_environment(slave.environment); });
  EXPECT_NE(env_error.find("kind 'analog_arm'"), std::string::npos) << env_error;
  EXPECT_NE(env_error.find("forcelink_slave_analog_arm"), std::string::npos) << env_error;

  // A hardware kind's factory is its configure, the first step of its lifecycle: refused there.
  for (const auto& [file, library] : {std::pair{"configs/master-falcon.yaml", "forcelink_falcon"},
                                      std::pair{"configs/master-analog-arm.yaml", "forcelink_master_analog_arm"}}) {
    const auto master = config::load_file<master::MasterConfig>(source_file(file));
    const master::DeviceSetup setup{master.device.limits()};
    const std::string error = build_error([&] { (void)master.device.kind.make(setup); });
    EXPECT_NE(error.find("kind '" + master.device.kind.name() + "'"), std::string::npos) << file << ": " << error;
    EXPECT_NE(error.find(library), std::string::npos) << file << ": " << error;
  }
}

TEST(FinitenessGuard, ADivergingModelIsAReportedFaultNotADroppedLink) {
  register_toys();
  slave::SlaveConfig config =
      config::load_string<slave::SlaveConfig>("environment:\n  model: toy_diverging\n", "slave.yaml");
  testing::SlaveFixture slave(config);
  auto s = slave.join(protocol::Role::kController, protocol::Mode::kRealtime, "rt");
  int faults = 0, after_fault = 0;
  for (int k = 0; k < 300; ++k) {
    s->send(protocol::ForceDemand{{0.5, 0, 0}, {}, {}});
    const auto fb = testing::expect_message<protocol::EnvFeedback>(*s);  // decoded: every field finite
    if (fb.model_fault) {
      ++faults;
      EXPECT_EQ(to_vec(fb.slave_position_m), Vec3::Zero());
      EXPECT_EQ(to_vec(fb.env_force_n), Vec3::Zero());
    }
    if (faults > 0) ++after_fault;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_GT(faults, 100);       // the fault is reported on every tick while it lasts...
  EXPECT_GT(after_fault, 200);  // ...and the link stays up through it

  // A master on such a slave renders nothing on a fault: the feedback is no data.
  const testing::LockstepTrial t = lockstep_trial("environment:\n  model: toy_diverging\n",
                                 "mapping:\n  kind: position_force\n"
                                 "device:\n  kind: toy_held\n  hold_m: [0.001, 0, 0]\n  ticks: 50\n");
  EXPECT_EQ(t.summary.ended_by, "task finished");
  int faulted_rows = 0;
  for (const TrialRow& r : t.rows)
    if (r.link_ok == 0) {
      ++faulted_rows;
      EXPECT_EQ(r.operator_force_n, (std::array<double, 3>{0, 0, 0}));
    }
  EXPECT_GT(faulted_rows, 30);
}

}  // namespace
}  // namespace forcelink
