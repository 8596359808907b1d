#include "master/trial/trial.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

#include <fmt/format.h>

#include "common/config/loader.hpp"
#include "common/rt/clock.hpp"
#include "common/trial/link_welcome.hpp"

namespace forcelink::master {

std::string TrialSummary::line() const {
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "trial: %s after %.2f s; ticks %llu, late %llu, saturations %llu, watchdog trips %llu, reconnects "
      "%llu, "
      "RTT p50 %.1f us p99 %.1f us, age p99 %.1f us, stale renders %llu, missed %llu, link energy %s%s%s",
      ended_by.c_str(), duration_s, static_cast<unsigned long long>(ticks),
      static_cast<unsigned long long>(late_ticks), static_cast<unsigned long long>(saturations),
      static_cast<unsigned long long>(watchdog_trips), static_cast<unsigned long long>(reconnects),
      static_cast<double>(rtt.quantile(0.5)) * 1e-3, static_cast<double>(rtt.quantile(0.99)) * 1e-3,
      static_cast<double>(age.quantile(0.99)) * 1e-3, static_cast<unsigned long long>(stale_renders),
      static_cast<unsigned long long>(missed_ticks), energy_text().c_str(),
      passivity_text().c_str(),
      dropped_rows ? (", recording dropped " + std::to_string(dropped_rows) + " rows").c_str() : "");
  std::string out(buf);
  if (deadband) out += ", " + deadband_text();
  if (device_age.count() > 0)
    out += ", device status age p50 " + std::to_string(static_cast<int>(device_age.quantile(0.5) / 1000)) +
           " us p99 " + std::to_string(static_cast<int>(device_age.quantile(0.99) / 1000)) + " us";
  return phase ? out + ", " + phase->text() : out;
}

std::string TrialSummary::energy_text() const {
  if (!energy.observed) return "not observed (the coupling is closed at this master)";
  char buf[64];
  std::snprintf(buf, sizeof buf, "created %.3g J", energy.created());
  return buf;
}

std::string TrialSummary::deadband_text() const {
  if (!deadband) return "";
  const DeadbandCounts& c = *deadband;
  const double ticks = static_cast<double>(std::max<std::uint64_t>(1, c.ticks));
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "deadband: demands %llu samples + %llu keep-alives (%.1f %% fewer frames), feedback %llu + %llu "
                "(%.1f %% fewer), longest F_e hold %u ticks",
                static_cast<unsigned long long>(c.demand_samples),
                static_cast<unsigned long long>(c.demand_keepalives),
                100.0 * (1.0 - static_cast<double>(c.demand_frames()) / ticks),
                static_cast<unsigned long long>(c.feedback_samples),
                static_cast<unsigned long long>(c.feedback_keepalives),
                100.0 * (1.0 - static_cast<double>(c.feedback_frames()) / ticks), c.longest_feedback_hold);
  return buf;
}

std::string TrialSummary::passivity_text() const {
  const std::uint64_t at_slave = slave_passivity_ticks.value_or(0);
  if (passivity_ticks == 0 && at_slave == 0) return "";
  const std::string master = std::to_string(passivity_ticks) + " at the master";
  if (!slave_passivity_ticks)  // over a network the slave's count is in the slave's own log
    return " (TDPA damped " + master + "; the slave logs its own)";
  return " (TDPA damped " + std::to_string(passivity_ticks + at_slave) + " ticks: " + master + ", " +
         std::to_string(at_slave) + " at the slave)";
}

TaskConfig load_task(const MasterConfig& config) {
  return config::load_or_default<TaskConfig>(config.task_file);
}

void check_coupling_agrees(const MappingConfig& mapping, const protocol::Welcome& welcome) {
  const LinkWelcome link = LinkWelcome::decode(welcome.parameters);
  if (!link.closes_coupling()) return;  // the master closes the coupling, if any
  const Vec3 &k = link.coupling_stiffness, &b = link.coupling_damping;
  if (mapping.kind != MappingKind::kCoupling || mapping.coupling_stiffness != k ||
      mapping.coupling_damping != b) {
    const auto list = [](const Vec3& v) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "[%g, %g, %g]", v.x(), v.y(), v.z());
      return std::string(buf);
    };
    throw ConfigError("the slave (" + welcome.environment_name + ") closes the coupling itself with K_f " +
                      list(k) + " and B_f " + list(b) +
                      ": set mapping.kind: coupling, coupling_stiffness: " + list(k) +
                      " and coupling_damping: " + list(b) + " so both sides render the same coupling");
  }
}

void check_deadband_agrees(const MasterConfig& config, const protocol::Welcome& welcome) {
  // A slave that closes the coupling applies p_m and v_m, which the deadband of F_s does not watch: held
  // between keep-alives they would lag the handle by up to the keep-alive interval, unmeasured. Refused.
  if (config.deadband.on() && LinkWelcome::decode(welcome.parameters).closes_coupling())
    throw ConfigError("deadband: the slave (" + welcome.environment_name +
                      ") closes the coupling itself from p_m and v_m, which F_s's deadband does not watch; set "
                      "deadband.k: 0 (docs/DATA_REDUCTION.md)");
  // A slave that deadbands its F_e is silent for up to its keep-alive interval, which this master's
  // watchdog allows on top (RealtimeClient::silence_allowance_ns): one not shorter than the watchdog would
  // widen it by more than the watchdog itself. The same rule as keepalive_problem, for the peer's interval.
  const DeadbandConfig slave = LinkWelcome::decode(welcome.parameters).feedback_deadband();
  if (const std::string problem = slave.keepalive_problem(config.watchdog_ms); !problem.empty())
    throw ConfigError("the slave (" + welcome.environment_name + ") deadbands its F_e with keep-alives every " +
                      fmt::format("{:g}", slave.keepalive_ms) + " ms, which " + problem + " (this master's " +
                      fmt::format("watchdog_ms: {:g}", config.watchdog_ms) +
                      "): shorten the slave's deadband.keepalive_ms or lengthen watchdog_ms");
}

void check_passivity_agrees(const MasterConfig& config, const protocol::Welcome& welcome) {
  const bool master_tdpa = config.passivity == PassivityMode::kTdpa;
  const LinkWelcome link = LinkWelcome::decode(welcome.parameters);
  const bool slave_tdpa = link.runs_tdpa();
  if (master_tdpa && config.mapping.kind == MappingKind::kCoupling && !link.closes_coupling())
    throw ConfigError(
        "passivity: tdpa with the coupling needs it closed at the slave (coupling.at_slave: true in the "
        "slave's config), whose arm reports its port's energy; the slave (" +
        welcome.environment_name + ") leaves it to this master (docs/MODELS.md)");
  if (master_tdpa && !slave_tdpa)
    throw ConfigError(
        "passivity: tdpa here, but the slave (" + welcome.environment_name + ", protocol 1." +
        std::to_string(welcome.version.minor) +
        ") does not run it: set passivity: tdpa in the slave's config too (protocol 1.4 or later)");
  if (!master_tdpa && slave_tdpa)
    throw ConfigError(
        "the slave runs passivity: tdpa and waits for this master's energies: set passivity: "
        "tdpa in the master's config too");
}

std::uint64_t slave_demand_window_ns(const protocol::Welcome& welcome) {
  // The window is a hint (0: wait for the slave's tick), so one out of range is ignored here; the trial's
  // own decoding of the Welcome refuses it by name (config::NumberReader).
  double ns = 0;
  try {
    ns = LinkWelcome::decode(welcome.parameters).demand_window_or_zero() * 1e9;
  } catch (const ProtocolViolation&) {
    return 0;
  }
  return ns >= 0 && ns <= 0.5 * static_cast<double>(welcome.control_period_ns)
             ? static_cast<std::uint64_t>(std::llround(ns))
             : 0;
}

ConfiguredDevicePtr configure_device(const MasterConfig& config) {
  return config.device.kind.make(DeviceSetup{config.device.limits()});
}

TrialParts make_trial_parts(const MasterConfig& config, const protocol::Welcome& welcome, double dt,
                            bool realtime) {
  return make_trial_parts(config, configure_device(config), welcome, dt, realtime);
}

TrialParts make_trial_parts(const MasterConfig& config, ConfiguredDevicePtr configured,
                            const protocol::Welcome& welcome, double dt, bool realtime) {
  check_coupling_agrees(config.mapping, welcome);
  check_passivity_agrees(config, welcome);
  check_deadband_agrees(config, welcome);
  const TaskConfig task = load_task(config);
  const DeviceContext context{config.device.limits(), welcome, dt, task, config.mapping, realtime,
                              realtime ? config.realtime_priority : 0};
  EnergyPorts ports = EnergyPorts::kForceChannels;
  if (config.mapping.kind == MappingKind::kCoupling)
    ports = LinkWelcome::decode(welcome.parameters).closes_coupling() ? EnergyPorts::kCouplingLink
                                                                      : EnergyPorts::kUnobserved;
  TrialParts parts(configured->activate(context), config.mapping, config.passivity, ports);
  parts.slave_demand_window_ns = slave_demand_window_ns(welcome);
  return parts;
}

TrialRow make_row(double t, const MasterTick& tick, const protocol::EnvFeedback& fb, const LinkSample& link,
                  double device_age_us) {
  TrialRow r;
  r.device_age_us = device_age_us;
  r.t_s = t;
  r.master_position_m = tick.demand.master_position_m;
  r.master_velocity_mps = tick.demand.master_velocity_mps;
  r.demand_n = tick.demand.force_n;
  r.env_force_n = fb.env_force_n;
  if (fb.contact_obstacle != protocol::kNoObstacle) {
    r.contact_obstacle = fb.contact_obstacle;
    r.contact_point_m = fb.contact_point_m;
  }
  r.operator_force_n = to_wire(tick.operator_force);
  r.slave_position_m = fb.slave_position_m;
  r.slave_velocity_mps = fb.slave_velocity_mps;
  r.contact = fb.in_contact ? 1 : 0;
  r.depth_m = fb.depth_m;
  r.rtt_us = link.rtt_us;
  r.engagement = static_cast<std::uint8_t>(tick.engagement);
  r.saturated = tick.saturated ? 1 : 0;
  r.link_ok = link.ok ? 1 : 0;
  r.age_us = link.age_us;
  r.missed = link.missed;
  if (tick.energy.observed) {
    r.energy_in_j = tick.energy.forward_in + tick.energy.backward_in;
    r.energy_out_j = tick.energy.forward_out + tick.energy.backward_out;
  }
  r.passivity_alpha = tick.passivity_alpha;
  r.phase_lock = link.phase_lock;
  r.phase_error_us = link.phase_error_us;
  r.feedback_hold_us = link.hold_us;
  return r;
}

TrialRunner::TrialRunner(TrialParts& parts, const TrialOptions& options, std::uint64_t max_ticks)
    : parts_(parts), options_(options), max_ticks_(max_ticks) {}

const MasterTick& TrialRunner::step(double t, double dt, const protocol::EnvFeedback& feedback,
                                    const LinkSample& link) noexcept {
  Device& device = *parts_.rig.device;
  if (parts_.rig.scenario) parts_.rig.scenario->observe(feedback, t);
  device.sense();
  const HandleState handle = device.read();
  device_age_us_ = handle.age_s < 0 ? -1.0 : handle.age_s * 1e6;
  if (handle.age_s >= 0) device_age_.add(static_cast<std::uint64_t>(handle.age_s * 1e9));
  last_ = parts_.controller.step(handle, feedback, link.ok, dt);
  device.render(last_.render_force, dt);
  return last_;
}

bool TrialRunner::conclude(std::uint64_t k, double t, const protocol::EnvFeedback& feedback,
                           const LinkSample& link) noexcept {
  Scenario* scenario = parts_.rig.scenario.get();
  if (options_.sink) options_.sink->push(make_row(t, last_, feedback, link, device_age_us_));
  if (const Fault fault = parts_.rig.device->fault()) {
    ended_ = trial_end(fault);
    return false;
  }
  if (scenario && scenario->finished()) {
    ended_ = trial_end(scenario->end_reason());
    return false;
  }
  if (k + 1 >= max_ticks_) {
    ended_ = trial_end(EndReason::kTimeLimit);
    return false;
  }
  if (options_.stop && options_.stop->load(std::memory_order_relaxed)) {
    ended_ = trial_end(EndReason::kSignal);
    return false;
  }
  return true;
}

void TrialRunner::summarize(TrialSummary& summary, std::uint64_t ticks) const {
  summary.end_reason = ended_.reason;
  summary.ended_by = ended_.text;
  summary.completed_task = ended_.task_finished();
  summary.ticks = ticks;
  summary.saturations = parts_.controller.saturations();
  summary.watchdog_trips = parts_.controller.watchdog_trips();
  summary.energy = parts_.controller.energy();
  summary.passivity_ticks = parts_.controller.passivity_ticks();
  summary.device_age = device_age_;
  if (options_.sink) summary.dropped_rows = options_.sink->dropped();
}

TrialSummary run_lockstep(LockstepLink& direct, TrialParts& parts, const TrialOptions& options) {
  // The deadbands sit at the slave's end of the delay: the slave's F_e is deadbanded before its way back,
  // and the master's demands — a fixed delay only shifts them — are decided on as they arrive.
  std::optional<DeadbandLink> deadbanded;
  const bool deadband = options.deadband.on() ||
                        LinkWelcome::decode(direct.welcome().parameters).feedback_deadband().on();
  if (deadband) deadbanded.emplace(direct, options.deadband, 1.0 / options.dt);
  LockstepLink& near = deadbanded ? static_cast<LockstepLink&>(*deadbanded) : direct;
  std::optional<DelayedLink> delayed;
  if (options.delay.any()) delayed.emplace(near, options.delay);
  LockstepLink& link = delayed ? static_cast<LockstepLink&>(*delayed) : near;
  TrialSummary summary;
  TrialRunner runner(parts, options, saturating_u64(options.max_duration_s / options.dt));
  // One zero step first: the master learns the slave's state before it computes its first demand.
  protocol::EnvFeedback fb = link.exchange(protocol::ForceDemand{}, 0);
  LinkSample sample;  // lockstep: every answer is fresh, and its age is not a wall-clock quantity
  const bool timed = link.round_trip_timed();
  std::uint64_t k = 0;
  for (;; ++k) {
    sample.ok = !fb.model_fault;  // a fault-flagged answer is no data: render nothing on it
    if (deadbanded) sample.hold_us = deadbanded->feedback_held_ticks() * options.dt * 1e6;
    const double t = static_cast<double>(k) * options.dt;
    const MasterTick& tick = runner.step(t, options.dt, fb, sample);
    if (!runner.conclude(k, t, fb, sample)) break;
    const std::uint64_t sent = timed ? monotonic_ns() : 0;
    fb = link.exchange(tick.demand, sent);
    if (delayed || deadbanded) {
      LinkEnergy now = parts.controller.energy();
      const protocol::EnvFeedback& slave = deadbanded ? deadbanded->slave_latest() : delayed->slave_latest();
      now.forward_out = slave.energy_out_j, now.backward_in = slave.energy_in_j;
      if (now.observed) summary.peak_created_j = std::max(summary.peak_created_j, now.created());
    } else if (parts.controller.energy().observed) {
      summary.peak_created_j = std::max(summary.peak_created_j, parts.controller.energy().created());
    }
    if (!timed) continue;
    const std::uint64_t rtt = monotonic_ns() - sent;
    summary.rtt.add(rtt);
    sample.rtt_us = static_cast<double>(rtt) * 1e-3;
  }
  parts.rig.device->deactivate();  // between here and the device's close no tick renders
  runner.summarize(summary, k + 1);
  summary.slave_passivity_ticks = link.slave_passivity_ticks();
  summary.duration_s = static_cast<double>(summary.ticks) * options.dt;
  if (delayed || deadbanded) {  // the slave's side as it is now, not as the delayed or held feedback told it
    const protocol::EnvFeedback& now = deadbanded ? deadbanded->slave_latest() : delayed->slave_latest();
    summary.energy.forward_out = now.energy_out_j;
    summary.energy.backward_in = now.energy_in_j;
  }
  if (deadbanded) summary.deadband = deadbanded->counts();
  return summary;
}

}  // namespace forcelink::master
