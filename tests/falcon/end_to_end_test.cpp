// The whole path with the simulated Falcon, as processes: scripted operator → hand → simulated Falcon →
// USB (umockdev) → the Falcon driver in forcelink-master → TCP → forcelink-slave, measured by
// forcelink-analyze. One round of seed 000's rectangle, in real time and in lockstep; and seed 001's reach
// task with the Falcon driving the 3-DOF arm's tip (configs/master-falcon-manipulator3.yaml).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <thread>

#include "common/app/child_process.hpp"
#include "support/process_helpers.hpp"
#include "support/source_dir.hpp"

using namespace forcelink;
using namespace std::chrono_literals;
using forcelink::testing::binary;
using forcelink::testing::temp_file;
using forcelink::testing::temp_text;

namespace {
struct FalconRun {
  std::uint16_t port = free_port();
  std::string address = "127.0.0.1:" + std::to_string(port);
  std::unique_ptr<ChildProcess> slave;
  std::string config, task;

  /// arm: the slave is the 3-DOF arm in its Cartesian frame, the master the shipped Falcon-on-the-arm config
  /// (at the simulation's 500 Hz, with its firmware); otherwise the scalpel's default slave and a Falcon.
  explicit FalconRun(bool arm = false) {
    const std::string firmware = temp_file("falcon_e2e_firmware.bin");
    ChildProcess make({binary("tests/forcelink-falcon-sim"), "--make-firmware", firmware},
                      temp_file("falcon_make_firmware.log"));
    EXPECT_EQ(make.wait(10s), 0) << make.log();
    task = temp_text("falcon_e2e_task.yaml",
                     "path_m: [[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]]\n"
                     "rounds: 1\ndesired_depth_m: 0.003\nmax_duration_s: 120\n");
    config = temp_text("falcon_e2e_master.yaml",
                       "slave: \"" + address + "\"\nrate_hz: 500\ntask_file: " + task +
                           "\ndevice:\n  kind: falcon\n  workspace_half_m: 0.04\n"
                           "  firmware_file: " +
                           firmware +
                           "\n  finish_button: 2\n"
                           "  lost_after_ms: 2000\n");  // a shared CI host can stall the simulated bus
    std::vector<std::string> slave_args{binary("slave/forcelink-slave"), "--listen", address, "--log-level",
                                        "warn"};
    if (arm) {
      task = forcelink::testing::source_file("configs/tasks/reach-obstacles.yaml");
      config = temp_text(
          "falcon_arm_master.yaml",
          "slave: \"" + address + "\"\nrate_hz: 500\ntask_file: " + task +
              "\nmapping: {kind: coupling, coupling_stiffness: 300, coupling_damping: 10, "
              "engage_below: 1.0, workspace: {origin_m: [0.20, 0.09, 0.16], scale: 6, axes: "
              "\"-z,-x,y\"}}\ndevice:\n  kind: falcon\n  workspace_half_m: 0.04\n  firmware_file: " +
              firmware + "\n  finish_button: 2\n  lost_after_ms: 2000\n");
      slave_args.insert(slave_args.end(),
                        {"--config", forcelink::testing::source_file("configs/slave-manipulator3-cartesian.yaml")});
    }
    slave = std::make_unique<ChildProcess>(slave_args,
                                           temp_file("falcon_slave_" + std::to_string(port) + ".log"));
    EXPECT_TRUE(wait_for_port(port, 5s)) << slave->log();
  }

  /// forcelink-falcon-sim running `master_args` (after forcelink-master); its exit status and log.
  std::pair<int, std::string> run(const std::vector<std::string>& master_args, std::chrono::seconds limit) {
    const bool lockstep =
        std::find(master_args.begin(), master_args.end(), "--lockstep") != master_args.end();
    std::vector<std::string> argv{binary("tests/forcelink-falcon-sim"), "--config", config};
    if (lockstep) argv.emplace_back("--packet-clock");
    argv.insert(argv.end(), {"--", binary("master/forcelink-master")});
    argv.insert(argv.end(), master_args.begin(), master_args.end());
    // The simulated Falcon keeps its USB timing only if a loaded host lets it, in lockstep too: the packet
    // clock paces its mechanism, but the driver's lost_after_ms is wall time (a --stress run once starved
    // the lockstep twin's replies for 2 s and the driver rightly called the Falcon lost). In lockstep ahead
    // of normal work only: at device priority it would take both cores from every real-time test beside it.
    ChildProcess sim(lockstep ? forcelink::testing::ahead_of_normal_work(argv)
                              : forcelink::testing::at_device_priority(argv),
                     temp_file("falcon_sim_" + std::to_string(port) + ".log"));
    const int status = sim.wait(limit);
    if (status < 0) sim.signal(SIGKILL);
    return {status, sim.log()};
  }

  nlohmann::json analyze(const std::string& recording) {
    const std::string out = temp_file("falcon_analyze_" + std::to_string(port) + ".json");
    ChildProcess a({binary("analysis/forcelink-analyze"), recording, "--task", task, "--json"}, out);
    EXPECT_EQ(a.wait(30s), 0) << a.log();
    return nlohmann::json::parse(a.log());
  }

  void task_completes(const std::vector<std::string>& mode) {
    const std::string recording = temp_file("falcon_run_" + std::to_string(port) + ".csv");
    std::vector<std::string> args{"--config", config, "--record", recording, "--log-level", "info"};
    args.insert(args.end(), mode.begin(), mode.end());
    const auto [status, log] = run(args, 150s);
    ASSERT_EQ(status, 0) << log;
    EXPECT_NE(log.find("loading firmware"), std::string::npos) << log;
    EXPECT_NE(log.find("homed and held still: ready"), std::string::npos) << log;
    EXPECT_NE(log.find("trial: task finished"), std::string::npos) << log;
    const auto json = analyze(recording);
    SCOPED_TRACE(json.dump());
    std::printf("falcon end to end: mean d %.2f mm, mean x %.2f mm, time %.1f s, errors %g\n",
                json.at("mean_d_mm").get<double>(), json.at("mean_x_mm").get<double>(),
                json.at("time_s").get<double>(), json.at("errors").get<double>());
    EXPECT_EQ(json.at("ended_by"), "task finished");
    EXPECT_TRUE(json.at("task_finished").get<bool>());
    // It followed the path: the operator's errors stay within the task's own error threshold (30 mm).
    EXPECT_LT(json.at("mean_d_mm").get<double>(), 30.0);
  }
};
}  // namespace

TEST(Falcon, TheSimulatedFalconDoesTheScalpelTaskEndToEndInRealTime) {
  FalconRun run;
  run.task_completes({});
}

TEST(Falcon, TheSimulatedFalconDoesTheScalpelTaskEndToEndInLockstep) {
  FalconRun run;
  run.task_completes({"--lockstep"});
}

TEST(Falcon, TheSimulatedFalconDrivesThe3DofArmsTipToEveryTargetInLockstep) {
  ASSERT_NE(std::getenv("FORCELINK_SOURCE_DIR"), nullptr);
  FalconRun run(/*arm=*/true);
  const std::string recording = temp_file("falcon_arm_" + std::to_string(run.port) + ".csv");
  const auto [status, log] = run.run({"--config", run.config, "--record", recording, "--lockstep"}, 120s);
  ASSERT_EQ(status, 0) << log;
  EXPECT_NE(log.find("trial: task finished"), std::string::npos) << log;
  const std::string out = temp_file("falcon_arm_reach_" + std::to_string(run.port) + ".json");
  ChildProcess a({binary("analysis/forcelink-analyze"), "reach", recording, "--task", run.task, "--json"},
                 out);
  ASSERT_EQ(a.wait(30s), 0) << a.log();
  const auto json = nlohmann::json::parse(a.log());
  std::printf("falcon on the arm: %s\n", json.dump().c_str());
  EXPECT_EQ(json.at("reached"), 4);
  EXPECT_GT(json.at("tip").at("contact_share").get<double>(), 0.0) << "it met the block on the way";
  // And pushed on it: the block's force on the arm, which the spring carried back to the handle.
  EXPECT_GT(json.at("tip").at("peak_env_effort").get<double>(), 1.0);
}

TEST(Falcon, SigtermMidTrialEndsTheMasterAndLeavesTheFalconAtZeroTorque) {
  FalconRun run;
  const std::string recording = temp_file("falcon_sigterm_" + std::to_string(run.port) + ".csv");
  ChildProcess sim({binary("tests/forcelink-falcon-sim"), "--config", run.config, "--",
                    binary("master/forcelink-master"), "--config", run.config, "--record", recording},
                   temp_file("falcon_sigterm_" + std::to_string(run.port) + ".log"));
  // Mid-trial: once the Falcon is homed and the operator at work.
  for (int i = 0; i < 300 && sim.log().find("ready") == std::string::npos; ++i)
    std::this_thread::sleep_for(100ms);
  std::this_thread::sleep_for(2s);
  sim.signal(SIGTERM);  // forwarded to the master, as Ctrl-C is
  EXPECT_EQ(sim.wait(20s), 0) << sim.log();
  EXPECT_NE(sim.log().find("trial: signal"), std::string::npos) << sim.log();
  EXPECT_NE(sim.log().find("the last: motors 0 0 0, LEDs 0x0"), std::string::npos) << sim.log();
  EXPECT_EQ(run.analyze(recording).at("ended_by"), "signal");
}

TEST(Falcon, ListDevicesShowsTheSimulatedFalconWithItsSerial) {
  FalconRun run;
  const auto [status, log] = run.run({"--list-devices"}, 30s);
  EXPECT_EQ(status, 0) << log;
  EXPECT_NE(log.find("0  usb 1-1  /dev/bus/usb/001/002  serial FSIM0001  ok"), std::string::npos) << log;
}

TEST(Falcon, TheSimulationRefusesAConfigWithoutAFalcon) {
  FalconRun run;
  const std::string other = temp_text("falcon_not.yaml", "slave: \"" + run.address + "\"\n");
  ChildProcess sim({binary("tests/forcelink-falcon-sim"), "--config", other, "--", "/bin/true"},
                   temp_file("falcon_not.log"));
  EXPECT_EQ(sim.wait(30s), 2);
  EXPECT_NE(sim.log().find("device.kind is scripted_operator; the simulated Falcon needs falcon"),
            std::string::npos)
      << sim.log();
}
