#pragma once
#include <memory>
#include <string>

#include "common/config/host_port.hpp"
#include "common/config/schema.hpp"
#include "common/config/tls_settings.hpp"
#include "slave/environments.hpp"
#include "slave/rt/engine_settings.hpp"
#include "slave/slave_core.hpp"

namespace forcelink::slave {

using EnvironmentChoice = config::KindChoice<EnvironmentKinds>;

/// What a certificate identity may do (docs/SECURITY.md): control the slave (and observe), only observe,
/// or nothing.
enum class Permission { kNone, kObserve, kControl };
inline constexpr config::Name<Permission> kPermissionNames[] = {
    {"none", Permission::kNone}, {"observe", Permission::kObserve}, {"control", Permission::kControl}};

struct RoleGrant {
  std::string identity;  ///< a certificate's subject CN or one of its SAN DNS names
  Permission role = Permission::kNone;
  template <class V>
  void visit(V& v) {
    using namespace config;
    v.text("identity", identity, "a client certificate's subject CN or SAN DNS name");
    v.require(identity.empty() ? "must not be empty" : "", "identity");
    choose(v, "role", role, kPermissionNames, "control, observe or none");
  }
};

/// The slave's TLS: its certificate and the CA its clients' must chain to, and who may do what.
struct SlaveTls {
  TlsSettings settings;
  std::vector<RoleGrant> roles;  ///< identities not listed may do nothing
  template <class V>
  void visit(V& v) {
    settings.visit(v);
    v.list("roles", roles, 0, "client certificate identities and what each may do (others: nothing)");
  }
  /// The most an identity in `identities` is granted.
  [[nodiscard]] Permission permission(const std::vector<std::string>& identities) const {
    Permission best = Permission::kNone;
    for (const auto& g : roles)
      for (const auto& id : identities)
        if (g.identity == id && g.role > best) best = g.role;
    return best;
  }
};

struct EnvironmentConfig {
  EnvironmentChoice model{"scalpel_skin"};

  template <class V>
  void visit(V& v) {
    model.visit_name(v, "model", "which environment the slave integrates");
    model.visit_section(v);
  }
};

/// Lockstep sessions: one controller at a time, or each with a model of its own.
enum class Sessions { kShared, kIndependent };
inline constexpr config::Name<Sessions> kSessionsNames[] = {{"shared", Sessions::kShared},
                                                            {"independent", Sessions::kIndependent}};

struct SlaveConfig {
  std::string listen = "127.0.0.1:7700";
  double rate_hz = 1000.0;
  double watchdog_ms = 25.0;
  double max_demand = 9.0;
  Sessions sessions = Sessions::kShared;
  double handshake_timeout_s = 2.0;
  double idle_timeout_s = 5.0;
  int realtime_priority = 0;
  double clock_skew_ppm = 0.0;
  double demand_window_us = 250.0;
  int max_observers = 32;
  int max_connections = 256;
  int max_pending = 64;
  int max_pending_per_source = 16;
  SlaveCoupling coupling;
  PassivityMode passivity = PassivityMode::kNone;
  SlaveTls tls;
  EnvironmentConfig environment;

  DeadbandConfig deadband;  ///< F_e's perceptual deadband (docs/DATA_REDUCTION.md); off by default

  [[nodiscard]] DemandRules demand_rules() const { return {max_demand, coupling, passivity, deadband}; }
  [[nodiscard]] EngineSettings engine_settings() const {
    return {rate_hz, clock_skew_ppm, watchdog_ms, demand_window_us, realtime_priority, demand_rules()};
  }

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.text("listen", listen, "HOST:PORT to accept masters on (--listen overrides)");
    v.require(host_port_problem(listen), "listen");
    v.number("rate_hz", rate_hz, between(1, 20000), "real-time loop rate [Hz]");
    v.number("watchdog_ms", watchdog_ms, positive(10000), "controller silence that zeroes the demand [ms]");
    v.number("max_demand", max_demand, positive(1e4),
             "largest accepted |F_s| [N] (arm: [N*m]); larger is clamped");
    choose(v, "sessions", sessions, kSessionsNames,
           "shared: one controller at a time; independent: many lockstep controllers, a model each");
    v.number("handshake_timeout_s", handshake_timeout_s, positive(60),
             "time a new connection has to send Hello [s]");
    v.number("idle_timeout_s", idle_timeout_s, positive(3600), "silence after which a session is closed [s]");
    v.integer("realtime_priority", realtime_priority, 0, 99,
              "SCHED_FIFO priority of the control loop (0: normal scheduling; needs CAP_SYS_NICE)");
    v.number("clock_skew_ppm", clock_skew_ppm, between(-1000, 1000),
             "emulates a slave whose clock runs this much fast (negative: slow) [ppm]: the loop ticks at "
             "rate_hz*(1+skew), as another machine's would (a test of the master's phase lock)");
    v.number("demand_window_us", demand_window_us, between(0, 1e6),
             "a model's step comes forward to a demand that arrives this long before its tick, so the "
             "phase lock's margin adds no delay (0: steps only at the tick; hardware always does) [us]");
    v.require(demand_window_us * 1e-6 <= 0.5 / rate_hz ? "" : "must be at most half the period (1/rate_hz)",
              "demand_window_us");
    v.integer("max_observers", max_observers, 0, 4096,
              "observers served at once; more get Reject 6 (server full). Each costs the network thread a "
              "frame per tick");
    v.integer("max_connections", max_connections, 1, 65536,
              "connections held at once, in any state; when all have said Hello, more get Reject 6 and are "
              "closed");
    v.integer("max_pending", max_pending, 1, 65536,
              "connections held at once that have not yet said Hello (or finished TLS); a newer one closes "
              "the oldest of them (docs/SECURITY.md)");
    v.require(max_pending <= max_connections ? "" : "must be at most max_connections", "max_pending");
    v.integer("max_pending_per_source", max_pending_per_source, 1, 65536,
              "of those, from one source address: a newer one from it closes its own oldest");
    v.section(
        "coupling", coupling,
        "seed 001's position-position coupling, closed here rather than on the master (docs/MODELS.md)");
    choose(v, "passivity", passivity, kPassivityNames,
           "none, or tdpa: keep the delayed link passive (docs/MODELS.md); the master must say the same");
    v.section("deadband", deadband,
              "the perceptual deadband of F_e, the force channel, to a 1.8 real-time controller and in "
              "lockstep (docs/DATA_REDUCTION.md); k: 0 sends every tick");
    v.require(deadband.keepalive_problem(watchdog_ms), "deadband.keepalive_ms");
    v.section("tls", tls, "TLS 1.3 with client certificates, and the roles they grant (docs/SECURITY.md)");
    v.section("environment", environment, "the slave's dynamics");
  }
};

/// A new environment as the config describes it.
std::unique_ptr<Environment> make_environment(const EnvironmentConfig& c);

}  // namespace forcelink::slave
