#pragma once
#include <string>

#include "common/config/host_port.hpp"
#include "common/config/schema.hpp"
#include "common/config/tls_settings.hpp"
#include "common/codec/perceptual_deadband.hpp"
#include "common/model/passivity.hpp"
#include "common/trial/delay_line.hpp"
#include "master/control/mapping.hpp"
#include "master/devices/devices.hpp"
#include "master/trial/phase_lock.hpp"

namespace forcelink::master {

struct DeviceConfig {
  DeviceChoice kind{"scripted_operator"};
  double max_force_n = 9.0;
  double workspace_half_m = 0.05;

  template <class V>
  void visit(V& v) {
    using namespace config;
    kind.visit_name(v, "kind", "device backend");
    v.number("max_force_n", max_force_n, positive(1e3), "largest force the device renders [N] (arm: [N*m])");
    v.number("workspace_half_m", workspace_half_m, positive(10), "half the side of the workspace cube [m]");
    kind.visit_params(v);
  }
  [[nodiscard]] DeviceLimits limits() const { return {max_force_n, workspace_half_m}; }
};

struct MasterConfig {
  std::string slave = "127.0.0.1:7700";
  std::string name = "forcelink-master";
  double rate_hz = 1000.0;
  double watchdog_ms = 25.0;
  double reconnect_max_s = 2.0;
  double busy_retry_s = 5.0;
  int realtime_priority = 0;
  LoopPhase loop_phase = LoopPhase::kLock;
  std::string task_file;  ///< empty: the built-in three-round rectangle
  MappingConfig mapping;
  DeviceConfig device;
  PassivityMode passivity = PassivityMode::kNone;
  LinkDelayConfig delay;
  DeadbandConfig deadband;  ///< F_s's perceptual deadband (docs/DATA_REDUCTION.md); off by default
  TlsSettings tls;

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.text("slave", slave, "HOST:PORT of forcelink-slave (--slave overrides)");
    v.require(host_port_problem(slave), "slave");
    v.text("name", name, "this master's name, shown by the slave");
    v.number("rate_hz", rate_hz, between(1, 20000), "control loop rate [Hz] (seed 000 ran at 500 Hz)");
    v.number("watchdog_ms", watchdog_ms, positive(10000),
             "feedback silence that zeroes the rendered force [ms]");
    v.number("reconnect_max_s", reconnect_max_s, positive(60), "longest wait between reconnect attempts [s]");
    v.number("busy_retry_s", busy_retry_s, between(0, 3600),
             "a slave that refuses with server full or controller busy is tried again, with backoff, for "
             "this long before the master gives up (exit 1) [s] (--busy-retry overrides; 0: at once)");
    v.integer("realtime_priority", realtime_priority, 0, 99,
              "SCHED_FIFO priority of the control loop (0: normal scheduling; needs CAP_SYS_NICE)");
    choose(v, "loop_phase", loop_phase, kLoopPhaseNames,
           "real time: lock, move this loop's ticks so that each demand reaches the slave just before its "
           "tick (docs/LATENCY.md); free, tick on this machine's clock alone");
    v.path("task_file", task_file, "the task (YAML, configs/tasks/)");
    v.section("mapping", mapping, "how handle motion becomes the force demand F_s");
    v.section("device", device, "the haptic device backend");
    choose(v, "passivity", passivity, kPassivityNames,
           "none, or tdpa: keep the delayed link passive (docs/MODELS.md); the slave must say the same");
    v.section(
        "delay", delay,
        "lockstep only: an emulated link delay, whole ticks each way with seeded jitter (docs/DELAY.md)");
    v.section("deadband", deadband,
              "the perceptual deadband of F_s, the position/velocity channel (docs/DATA_REDUCTION.md): "
              "real time with a 1.8 slave, and in lockstep; k: 0 sends every tick");
    v.require(deadband.keepalive_problem(watchdog_ms), "deadband.keepalive_ms");
    v.section("tls", tls, "TLS 1.3 to the slave with this master's certificate (docs/SECURITY.md)");
  }
};

}  // namespace forcelink::master
