// Issue 32's proof that a kind is one typed descriptor: from this file alone, an environment unlike any
// shipped one — a pan-tilt head pointing a boresight, two angles whose tip lies on a sphere — with its own
// Welcome parameters (a struct encoded and decoded through one visit()), units (rad and N·m on two axes, the
// third unused) and scene, and a device with its own open and close; a lockstep trial over TCP (the real
// Server and Session, real sockets); and the view's state, Foxglove's channels and forcelink-analyze's
// reach measures all carry the kind, with no line changed outside this test.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "analysis/slave_tip.hpp"
#include "common/config/loader.hpp"
#include "common/error.hpp"
#include "common/model/environment_kind.hpp"
#include "common/trial/live_rows.hpp"
#include "common/trial/vector_sink.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "master/trial/trial.hpp"
#include "slave/environments.hpp"
#include "slave/model_environment.hpp"
#include "support/slave_fixture.hpp"
#include "support/temp_files.hpp"
#include "view/foxglove.hpp"
#include "view/scene_json.hpp"
#include "view/view_server.hpp"

namespace forcelink {
namespace {

// --- the environment: a pan-tilt head on torsion springs, massless: each angle = torque / stiffness ------
struct PanTiltParams {
  double boresight_m = 0.5;        // how far out the tip is along the line of sight [m]
  double stiffness_nmprad = 0.5;   // each axis's torsion spring [N·m/rad]
  template <class V>
  void visit(V& v) {
    v.number("boresight_m", boresight_m, config::positive(10), "line of sight's length [m]");
    v.number("stiffness_nmprad", stiffness_nmprad, config::positive(1e3), "each axis's spring [N*m/rad]");
  }
};
// What its Welcome says, one struct for the slave's encoding and every reader's decoding.
struct PanTiltWelcome {
  double boresight_m = PanTiltParams{}.boresight_m;
  double pan_tilt_axes = 2;  // a parameter no shipped kind sends
  template <class V>
  void visit(V& v) {
    v.number("boresight_m", boresight_m, config::positive(10), "line of sight [m]");
    v.number("pan_tilt_axes", pan_tilt_axes, config::positive(3), "axes that turn");
  }
};

class PanTilt final : public slave::ModelEnvironment {
 public:
  explicit PanTilt(const PanTiltParams& p) : p_(p) {}
  const slave::EnvState& step(const Vec3& demand, double) noexcept override {
    s_.position = {demand.x() / p_.stiffness_nmprad, demand.y() / p_.stiffness_nmprad, 0};
    s_.env_force = {demand.x(), demand.y(), 0};
    return s_;
  }
  [[nodiscard]] const slave::EnvState& state() const noexcept override { return s_; }
  [[nodiscard]] std::string name() const override { return "toy_pan_tilt"; }
  [[nodiscard]] slave::ParameterList parameters() const override {
    PanTiltWelcome w;
    w.boresight_m = p_.boresight_m;
    return config::collect_numbers(w);
  }
  [[nodiscard]] std::unique_ptr<Environment> fresh() const override { return std::make_unique<PanTilt>(p_); }

 private:
  PanTiltParams p_;
  slave::EnvState s_;
};

/// Where the boresight ends, in the world [m] (pan about z, tilt up from the x–y plane).
Vec3 boresight_tip(const Vec3& angles, double length) {
  const double pan = angles.x(), tilt = angles.y();
  return length * Vec3(std::cos(tilt) * std::cos(pan), std::cos(tilt) * std::sin(pan), std::sin(tilt));
}

EnvironmentKind pan_tilt_kind() {
  EnvironmentKind k;
  k.name = "toy_pan_tilt";
  k.units = [](const config::NamedValues&) {
    return AxisUnits{{"rad", "rad", ""}, {"N·m", "N·m", ""}, "rad"};
  };
  k.offers = [](const config::NamedValues&) { return EnvironmentOffers{.reach_task = true}; };
  k.tip = [](const Vec3& p, const config::NamedValues& welcome) {
    return boresight_tip(p, config::read_numbers<PanTiltWelcome>(welcome).boresight_m);
  };
  k.fixed_scene = [](const SceneSetup&) {
    Scene s;
    s.body("mount").box({0, 0, -0.05}, {0.1, 0.1, 0.1}, {0.5, 0.5, 0.5});
    return s;
  };
  k.moving_scene = [](const protocol::EnvFeedback& fb, const SceneSetup& setup) {
    Scene s;
    const double length = config::read_numbers<PanTiltWelcome>(setup.parameters).boresight_m;
    s.tip = boresight_tip(to_vec(fb.slave_position_m), length);
    s.body("boresight").line({Vec3::Zero(), s.tip}, {1, 0.8, 0}, 2).sphere(s.tip, 0.02, {1, 1, 1});
    return s;
  };
  k.camera = {Vec3::Zero(), 1.5, 0.5, 0.4};
  return k;
}

// --- the device: a handle held still, which counts its opening and closing -------------------------------
struct Lifecycle {
  int opened = 0, closed = 0, renders = 0;
};
Lifecycle lifecycle;

struct HeldSettings {
  Vec3 hold_m = Vec3::Zero();
  int ticks = 100;
  template <class V>
  void visit(V& v) {
    v.vec3("hold_m", hold_m, config::between(-1, 1), "where the handle is held [m]");
    v.integer("ticks", ticks, 1, 1000000, "how long [ticks]");
  }
};
class HeldAndCounted final : public master::Device, public master::Scenario {
 public:
  HeldAndCounted(const HeldSettings& s, const master::DeviceLimits& limits) : s_(s), limits_(limits) {
    ++lifecycle.opened;
  }
  ~HeldAndCounted() override { ++lifecycle.closed; }
  static master::Rig rig(const HeldSettings& s, const master::DeviceContext& c) {
    return master::simulated_rig<HeldAndCounted>(s, c.limits);
  }
  [[nodiscard]] std::string name() const override { return "held and counted"; }
  [[nodiscard]] master::DeviceLimits limits() const override { return limits_; }
  [[nodiscard]] master::HandleState read() const override { return {s_.hold_m, Vec3::Zero(), true}; }
  void render(const Vec3&, double) override { ++done_, ++lifecycle.renders; }
  [[nodiscard]] bool finished() const override { return done_ >= s_.ticks; }

 private:
  HeldSettings s_;
  master::DeviceLimits limits_;
  int done_ = 0;
};

void register_the_new_kinds() {
  static const bool once = [] {
    slave::EnvironmentKinds::registry().add(
        slave::environment_kind<PanTilt, PanTiltParams>("toy_pan_tilt", "a test's pan-tilt head"));
    EnvironmentKindTable::instance().add(pan_tilt_kind());
    master::DeviceKinds::registry().add(
        master::device_kind("toy_held_counted", "a test's held handle that counts", &HeldAndCounted::rig));
    return true;
  }();
  (void)once;
}

constexpr const char* kSlaveYaml =
    "environment:\n  model: toy_pan_tilt\n  toy_pan_tilt:\n    boresight_m: 0.8\n    stiffness_nmprad: 0.5\n";
// F_s = k·p = 20·(0.005, 0.01) = (0.1, 0.2) N·m (eq. 1; |F_s| is under engage_below from the first tick, so
// the controller engages at once), and the head turns to (0.2, 0.4) rad.
constexpr const char* kMasterYaml =
    "mapping:\n  kind: position_force\n  stiffness_npm: 20\n  engage_below: 1.0\n"
    "device:\n  kind: toy_held_counted\n  hold_m: [0.005, 0.01, 0]\n  ticks: 200\n";
const Vec3 kAngles(0.2, 0.4, 0.0);

struct TrialRun {
  protocol::Welcome welcome;
  master::TrialSummary summary;
  std::vector<TrialRow> rows;
};

TrialRun lockstep_trial_over_tcp() {
  testing::SlaveFixture slave(config::load_string<slave::SlaveConfig>(kSlaveYaml, "slave.yaml"));
  const auto config = config::load_string<master::MasterConfig>(kMasterYaml, "master.yaml");
  master::TcpLockstepLink link(slave.endpoint(), config.rate_hz, "new-kind");
  TrialRun run;
  run.welcome = link.welcome();
  VectorSink sink;
  {
    master::TrialParts parts = master::make_trial_parts(config, link.welcome(), 1.0 / config.rate_hz);
    EXPECT_EQ(lifecycle.opened, 1);  // opened when the trial is built...
    EXPECT_EQ(lifecycle.closed, 0);
    master::TrialOptions options;
    options.dt = 1.0 / config.rate_hz;
    options.sink = &sink;
    run.summary = master::run_lockstep(link, parts, options);
  }
  EXPECT_EQ(lifecycle.closed, 1);  // ...and closed with it
  run.rows = std::move(sink.rows);
  return run;
}

TEST(NewKind, RunsALockstepTrialOverTcpAndEveryReaderCarriesIt) {
  register_the_new_kinds();
  const TrialRun run = lockstep_trial_over_tcp();
  EXPECT_EQ(run.summary.ended_by, "task finished");
  ASSERT_EQ(run.rows.size(), 200u);
  EXPECT_EQ(lifecycle.renders, 200);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(run.rows.back().slave_position_m[i], kAngles[i], 1e-15);

  // The Welcome: the kind's own parameters, decoded through the struct that encoded them.
  EXPECT_EQ(run.welcome.environment_name, "toy_pan_tilt");
  const auto w = config::read_numbers<PanTiltWelcome>(run.welcome.parameters);
  EXPECT_EQ(w.boresight_m, 0.8);
  EXPECT_EQ(w.pan_tilt_axes, 2.0);
  const Vec3 tip = boresight_tip(kAngles, 0.8);

  // The view's state, as the operator's page gets it (forcelink-master --view: the master's own rows).
  LiveRows live;
  for (const TrialRow& r : run.rows) live.push(r);
  view::MasterSource source(live, run.welcome);
  const view::ViewState state = source.latest();
  const view::ViewScene scene(run.welcome, {}, {});
  const auto page_scene = view::page_scene_json(scene);
  EXPECT_EQ(page_scene.at("units").at("position"), nlohmann::json::array({"rad", "rad", ""}));
  EXPECT_EQ(page_scene.at("units").at("force"), nlohmann::json::array({"N·m", "N·m", ""}));
  EXPECT_EQ(page_scene.at("fixed").at(0).at("id"), "mount");
  EXPECT_EQ(page_scene.at("offers").at("reach_task"), true);
  const auto page_state = nlohmann::json::parse(view::page_state_json(state, scene, 1));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(page_state.at("tip").at(i).get<double>(), tip[i], 1e-12);
  EXPECT_EQ(page_state.at("bodies").at(0).at("id"), "boresight");

  // Foxglove: its units in serverInfo, its bodies on /forcelink/scene, its tip on /tf.
  const auto info = nlohmann::json::parse(view::foxglove::server_info("x", "1", scene.units()));
  EXPECT_EQ(info.at("metadata").at("position_units"), "rad,rad,");
  EXPECT_EQ(info.at("metadata").at("force_units"), "N·m,N·m,");
  const auto payloads = view::foxglove::payloads(state, scene, 7);
  const auto scene_update = nlohmann::json::parse(payloads.at(view::foxglove::Channel::kScene));
  ASSERT_EQ(scene_update.at("entities").size(), 2u);
  EXPECT_EQ(scene_update.at("entities").at(0).at("id"), "mount");
  EXPECT_EQ(scene_update.at("entities").at(1).at("id"), "boresight");
  const auto tf = nlohmann::json::parse(payloads.at(view::foxglove::Channel::kTransform)).at("translation");
  EXPECT_NEAR(tf.at("x").get<double>(), tip.x(), 1e-12);
  EXPECT_NEAR(tf.at("z").get<double>(), tip.z(), 1e-12);

  // forcelink-analyze reach --slave-config: the kind's tip, from the slave's config, reaches the target
  // that sits where the boresight points, and none elsewhere.
  const std::string slave_config = testing::temp_file("new_kind_slave.yaml");
  std::ofstream(slave_config) << kSlaveYaml;
  TaskConfig task;
  task.targets = {ReachTarget{tip}, ReachTarget{Vec3(0, 0, 0.8)}};
  task.target_tolerance_m = 0.005;
  task.target_dwell_s = 0.05;
  analysis::ReachAccumulator reach(task, analysis::slave_tip(slave_config));
  for (const TrialRow& r : run.rows) reach.add(r);
  const analysis::ReachMetrics m = reach.finish();
  EXPECT_EQ(m.reached, 1u);
  EXPECT_GE(m.targets.at(0).reached_s, 0.0);
  EXPECT_LT(m.targets.at(1).reached_s, 0.0);
}

TEST(NewKind, AKindWithoutTheReachTaskIsRefusedByTheReachAnalysisNamingIt) {
  const std::string slave_config = testing::temp_file("arm_slave.yaml");
  std::ofstream(slave_config) << "environment:\n  model: arm1dof\n";
  EXPECT_THROW((void)analysis::slave_tip(slave_config), ConfigError);
}

}  // namespace
}  // namespace forcelink
