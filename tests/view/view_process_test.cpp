// forcelink-view in a real browser (headless Debian chromium, driven by tests/view/browser_check.mjs with
// playwright-core) against a live slave and master in real time: the page loads with no console error,
// receives a stream of new states (at least 30, each newer than the last, within 20 s: a count, so a loaded
// host cannot fail it; the rate is bench/forcelink_cases.cpp view_load's to measure), draws the slave where
// the feed puts it and follows it, is not blank, and a screenshot is saved under out/view/. Without WebGL it
// says so instead of showing a blank page.
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "common/app/child_process.hpp"
#include "support/process_helpers.hpp"
#include "support/source_dir.hpp"

using namespace forcelink;
using namespace std::chrono_literals;
using forcelink::testing::binary;
using forcelink::testing::source_file;
using forcelink::testing::temp_file;

namespace {
/// The browser and the page's packages: installed by ./scripts/setup-web, which ./scripts/test runs first.
std::string missing_browser() {
  if (!std::filesystem::exists("/usr/bin/chromium")) return "/usr/bin/chromium";
  if (!std::filesystem::exists(source_file("view/web/node_modules/playwright-core/package.json")))
    return "view/web/node_modules (./scripts/setup-web)";
  return "";
}

struct LiveTrial {
  std::uint16_t slave_port = free_port(), view_port = free_port(), master_view_port = free_port();
  std::unique_ptr<ChildProcess> slave, master, view;

  /// master_config: in the source tree, or an absolute path; view_args: more for forcelink-view.
  /// master_view: the master serves its own view too (--view), at master_view_port.
  LiveTrial(const std::string& slave_config, const std::string& master_config, const std::string& task,
            const std::vector<std::string>& view_args = {}, bool master_view = false) {
    const std::string master_file = master_config.front() == '/' ? master_config : source_file(master_config);
    const std::string slave_address = "127.0.0.1:" + std::to_string(slave_port);
    slave = std::make_unique<ChildProcess>(
        std::vector<std::string>{binary("slave/forcelink-slave"), "--config", source_file(slave_config),
                                 "--listen", slave_address, "--log-level", "warn"},
        temp_file("view_slave_" + std::to_string(slave_port) + ".log"));
    EXPECT_TRUE(wait_for_port(slave_port, 5s)) << slave->log();
    std::vector<std::string> master_argv{binary("master/forcelink-master"),
                                         "--config",
                                         master_file,
                                         "--slave",
                                         slave_address,
                                         "--duration",
                                         "120",
                                         "--log-level",
                                         "warn"};
    if (master_view)
      master_argv.insert(master_argv.end(), {"--view", "127.0.0.1:" + std::to_string(master_view_port)});
    master = std::make_unique<ChildProcess>(master_argv,
                                            temp_file("view_master_" + std::to_string(slave_port) + ".log"));
    if (master_view) {
      EXPECT_TRUE(wait_for_port(master_view_port, 10s)) << master->log();
    }
    std::vector<std::string> view_argv{binary("view/forcelink-view"),
                                       "--slave",
                                       slave_address,
                                       "--listen",
                                       "127.0.0.1:" + std::to_string(view_port),
                                       "--task",
                                       source_file(task)};
    view_argv.insert(view_argv.end(), view_args.begin(), view_args.end());
    view = std::make_unique<ChildProcess>(view_argv,
                                          temp_file("view_view_" + std::to_string(view_port) + ".log"));
    EXPECT_TRUE(wait_for_port(view_port, 10s)) << view->log();
  }

  /// browser_check.mjs on the page (the observer's, or with `port` the master's); its exit status and output.
  /// `hud_shows`: a text the measures panel must come to show (waited for, up to 15 s).
  std::pair<int, std::string> check(const std::string& screenshot, bool webgl = true, std::uint16_t port = 0,
                                    const std::string& hud_shows = "") {
    std::filesystem::create_directories(source_file("out/view"));
    std::vector<std::string> args{"http://127.0.0.1:" + std::to_string(port ? port : view_port) + "/",
                                  source_file("out/view/" + screenshot)};
    if (!webgl) args.emplace_back("--no-webgl");
    if (!hud_shows.empty()) args.push_back("--hud-shows=" + hud_shows);
    return node("browser_check.mjs", args);
  }
  /// foxglove_check.mjs against the observer's server, or with `port` (and --master) the master's.
  std::pair<int, std::string> foxglove(std::uint16_t port = 0) {
    std::vector<std::string> args{"ws://127.0.0.1:" + std::to_string(port ? port : view_port) + "/"};
    if (port) args.emplace_back("--master");
    return node("foxglove_check.mjs", args);
  }

 private:
  std::pair<int, std::string> node(const std::string& script, const std::vector<std::string>& args) {
    std::vector<std::string> argv{"/usr/bin/env", "FORCELINK_WEB=" + source_file("view/web"), "node",
                                  source_file("tests/view/" + script)};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildProcess browser(argv, temp_file("view_" + script + "_" + std::to_string(view_port) + ".log"));
    const int status = browser.wait(90s);
    if (status < 0) browser.signal(SIGKILL);
    return {status, browser.log()};
  }
};
/// The shipped scalpel master on the shipped rectangle, thirty rounds instead of three: still cutting when the
/// browser is up (chromium took 29 s to start beside a busy loop per core; the three rounds last about 49 s,
/// and a master whose task is done has ended its trial and closed its view).
std::string long_scalpel_master() {
  const std::string task = forcelink::testing::temp_text(
      "view_scalpel_task.yaml",
      "path_m: [[-0.06, -0.04], [0.06, -0.04], [0.06, 0.04], [-0.06, 0.04]]\nrounds: 30\n"
      "desired_depth_m: 0.003\nmax_duration_s: 600\n");
  return forcelink::testing::temp_text(
      "view_scalpel_master.yaml",
      "rate_hz: 1000\ntask_file: " + task +
          "\nmapping: {kind: velocity_force, damping_nspm: 10.0}\n"
          "device: {kind: scripted_operator, max_force_n: 9.0, workspace_half_m: 0.05, operator_file: " +
          source_file("configs/operators/default.yaml") + "}\n");
}
}  // namespace

TEST(ViewInBrowser, TheScalpelIsDrawnWhereTheFeedPutsItAndFollowsIt) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  ASSERT_EQ(missing_browser(), "") << "missing: " << missing_browser();
  LiveTrial trial("configs/slave-scalpel.yaml", long_scalpel_master(),
                  "configs/tasks/scalpel-rectangle.yaml");
  std::this_thread::sleep_for(2s);  // the operator at work, the scalpel moving
  const auto [status, log] = trial.check("scalpel.png");
  std::printf("%s\n", log.c_str());
  EXPECT_EQ(status, 0) << log << trial.view->log();
  EXPECT_TRUE(std::filesystem::file_size(source_file("out/view/scalpel.png")) > 10000);
}

TEST(ViewInBrowser, The3DofArmIsDrawnFromItsWelcomeAndFollowsItsTip) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  ASSERT_EQ(missing_browser(), "") << "missing: " << missing_browser();
  // The shipped reach, thirty times over: still running when the browser is up, which took 29 s beside a
  // busy loop per core (three times over, the task had finished and the arm stood still when it looked).
  std::string targets;
  for (int round = 0; round < 30; ++round)
    targets +=
        "  - {at_m: [0.30, -0.12, 0.10]}\n  - {at_m: [0.30, 0.20, 0.10]}\n  - {at_m: [0.08, 0.30, 0.16]}\n";
  const std::string task = forcelink::testing::temp_text("view_reach_task.yaml", "targets:\n" + targets);
  const std::string master = forcelink::testing::temp_text(
      "view_reach_master.yaml",
      "rate_hz: 1000\ntask_file: " + task +
          "\nmapping: {kind: coupling, coupling_stiffness: 300, coupling_damping: 10, engage_below: 1.0, "
          "workspace: {origin_m: [0.20, 0.09, 0.16], scale: 6, axes: \"-z,-x,y\"}}\n"
          "device: {kind: reach_operator, max_force_n: 9.0, workspace_half_m: 0.04}\n");
  LiveTrial trial("configs/slave-manipulator3-cartesian.yaml", master, "configs/tasks/reach-obstacles.yaml",
                  {"--slave-config", source_file("configs/slave-manipulator3-cartesian.yaml")});
  std::this_thread::sleep_for(2s);
  const auto [status, log] = trial.check("manipulator3.png");
  std::printf("%s\n", log.c_str());
  EXPECT_EQ(status, 0) << log << trial.view->log();
}

TEST(ViewInBrowser, WithoutWebGlThePageSaysSoInsteadOfStayingBlank) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  ASSERT_EQ(missing_browser(), "") << "missing: " << missing_browser();
  LiveTrial trial("configs/slave-scalpel.yaml", long_scalpel_master(),
                  "configs/tasks/scalpel-rectangle.yaml");
  const auto [status, log] = trial.check("no-webgl.png", /*webgl=*/false);
  std::printf("%s\n", log.c_str());
  EXPECT_EQ(status, 0) << log;
}

TEST(ViewInBrowser, TheOperatorsViewOnTheMasterShowsItsEngagementAndRoundTrip) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  ASSERT_EQ(missing_browser(), "") << "missing: " << missing_browser();
  LiveTrial trial("configs/slave-scalpel.yaml", long_scalpel_master(),
                  "configs/tasks/scalpel-rectangle.yaml", {}, /*master_view=*/true);
  std::this_thread::sleep_for(1s);
  // The round trip shows while the link is fresh: a loaded host once made the one look at the panel fall
  // in a stale moment ("link STALE: force zeroed"), so the panel is watched until it shows it.
  const auto [status, log] = trial.check("operator.png", true, trial.master_view_port, "round trip");
  std::printf("%s\n", log.c_str());
  EXPECT_EQ(status, 0) << log << trial.master->log();
  EXPECT_NE(log.find("engaged"), std::string::npos) << log;
  EXPECT_NE(log.find("round trip"), std::string::npos) << log;
}

// Foxglove's own client (@foxglove/ws-protocol) on both servers: every channel on its advertised schema and
// on Foxglove's published one, at least 30 slave messages each newer than the last (a count, not a rate),
// /tf where the state puts the tip, and bad requests answered by a status.
TEST(FoxgloveProtocol, TheProtocolsOwnClientGetsEveryChannelOnItsSchemaFromTheObserver) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  ASSERT_EQ(missing_browser(), "") << "missing: " << missing_browser();
  LiveTrial trial("configs/slave-scalpel.yaml", long_scalpel_master(),
                  "configs/tasks/scalpel-rectangle.yaml");
  const auto [status, log] = trial.foxglove();
  std::printf("%s\n", log.c_str());
  EXPECT_EQ(status, 0) << log << trial.view->log();
}

TEST(FoxgloveProtocol, TheMastersServerAddsTheMastersStateAndTheDemand) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  ASSERT_EQ(missing_browser(), "") << "missing: " << missing_browser();
  // The 1-DOF arms, the operator's torque a 0.5 Hz sine for 30 s (the shipped step is over in 2 s).
  const std::string master = forcelink::testing::temp_text(
      "view_arm_master.yaml",
      "rate_hz: 1000\nmapping: {kind: coupling, coupling_stiffness: 1.0, coupling_damping: 1.0e-3, "
      "engage_below: 0.05}\ndevice: {kind: arm1dof, max_force_n: 1.0, torque: {shape: sine, amplitude_nm: "
      "0.02, frequency_hz: 0.5, duration_s: 120}}\n");
  LiveTrial trial("configs/slave-arm1dof.yaml", master, "configs/tasks/scalpel-rectangle.yaml", {},
                  /*master_view=*/true);
  const auto [status, log] = trial.foxglove(trial.master_view_port);
  std::printf("%s\n", log.c_str());
  EXPECT_EQ(status, 0) << log << trial.master->log();
}
