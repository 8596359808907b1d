#pragma once
// A study: a population of scripted operators, each running the task once per condition (seed 000,
// section IV: 10 operators, velocity-force with B = 0 and B = 2; position-force for comparison). Without
// operators, each condition runs the master config's own device once: seed 001's arms and their torque
// script (configs/study/delay-arms.yaml).
#include <cmath>
#include <string>
#include <vector>

#include "common/config/schema.hpp"
#include "common/model/passivity.hpp"
#include "common/trial/delay_line.hpp"
#include "master/control/mapping.hpp"

namespace forcelink::analysis {

/// The mappings of seed 000's study, and seed 001's coupling for a study of the arms.
inline constexpr config::Name<master::MappingKind> kStudyMappings[] = {
    {"position_force", master::MappingKind::kPositionForce},
    {"velocity_force", master::MappingKind::kVelocityForce},
    {"coupling", master::MappingKind::kCoupling}};

/// What a paper reports for a condition, to print beside the study's measures with their ratio (never to
/// fit anything to). Given when `source` names where the values come from.
struct PaperValues {
  std::string source;
  double mean_d_mm = 0, mean_x_mm = 0, std_d_mm = 0, std_x_mm = 0, time_s = 0, errors = 0;

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.text("source", source, "where the values are published (e.g. \"seed 000, Table 3\"); empty: none");
    v.number("mean_d_mm", mean_d_mm, non_negative(1e6), "mean d [mm]");
    v.number("mean_x_mm", mean_x_mm, non_negative(1e6), "mean x [mm]");
    v.number("std_d_mm", std_d_mm, non_negative(1e6), "std d [mm]");
    v.number("std_x_mm", std_x_mm, non_negative(1e6), "std x [mm]");
    v.number("time_s", time_s, non_negative(1e6), "task time [s]");
    v.number("errors", errors, non_negative(1e6), "errors (excursions of d over the threshold)");
  }
  [[nodiscard]] bool given() const { return !source.empty(); }
};

struct StudyCondition {
  std::string name = "velocity-force B=2";
  master::MappingKind mapping = master::MappingKind::kVelocityForce;
  double free_damping_nspm = 2.0;  ///< B of the slave in this condition [N·s/m]
  /// The link (docs/DELAY.md): a round trip split evenly each way, and up to jitter_ms more each message,
  /// both in whole ticks of the study's rate; the passivity control on both sides.
  double round_trip_ms = 0;
  double jitter_ms = 0;
  int jitter_seed = 1;
  PassivityMode passivity = PassivityMode::kNone;
  /// The perceptual deadband's k of both directions, F_s and F_e (docs/DATA_REDUCTION.md); the floors and
  /// the keep-alive are the base configs'. 0: every tick a frame each way.
  double deadband_k = 0;
  /// The floors of the two deadbands in this condition [N; N·m on an arm]: F_s's (the master's) and F_e's
  /// (the slave's); below zero (the default): the base config's.
  double deadband_floor_fs_n = -1, deadband_floor_fe_n = -1;
  PaperValues paper;

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.text("name", name, "the condition's label in tables");
    choose(v, "mapping", mapping, kStudyMappings, "the master's mapping");
    v.number("free_damping_nspm", free_damping_nspm, non_negative(1e4), "the scalpel's B [N*s/m]");
    v.number("round_trip_ms", round_trip_ms, non_negative(10000),
             "the link's round trip, half each way [ms]");
    v.number("jitter_ms", jitter_ms, non_negative(10000), "up to this more for each message, each way [ms]");
    v.integer("jitter_seed", jitter_seed, 0, 2147483647, "seed of the jitter");
    choose(v, "passivity", passivity, kPassivityNames, "none, or tdpa on both sides (docs/MODELS.md)");
    v.number("deadband_k", deadband_k, between(0, 1),
             "the perceptual deadband's k, both ways (0.1 = 10 %; 0: off; docs/DATA_REDUCTION.md)");
    v.number("deadband_floor_fs_n", deadband_floor_fs_n, between(-1, 1e3),
             "the floor of F_s's deadband (the master's) [N; N*m for an arm]; -1: the master config's");
    v.number("deadband_floor_fe_n", deadband_floor_fe_n, between(-1, 1e3),
             "the floor of F_e's deadband (the slave's) [N; N*m for an arm]; -1: the slave config's");
    v.section("paper", paper, "what the paper reports for this condition, printed beside the measures");
  }
  /// The delay line this condition asks for at `rate_hz`.
  [[nodiscard]] LinkDelayConfig delay(double rate_hz) const {
    const int ticks = static_cast<int>(std::lround(round_trip_ms * rate_hz / 1000.0));
    return {ticks / 2, ticks - ticks / 2, static_cast<int>(std::lround(jitter_ms * rate_hz / 1000.0)),
            jitter_seed};
  }
};

struct StudyConfig {
  std::string slave_config;   ///< base slave configuration (the scalpel's B is set per condition)
  std::string master_config;  ///< base master configuration (its mapping, and operator if any, set per trial)
  double rate_hz = 500.0;     ///< the paper's sampling rate
  std::vector<std::string> operators;
  std::vector<StudyCondition> conditions{StudyCondition{}};

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.path("slave_config", slave_config, "base forcelink-slave configuration");
    v.path("master_config", master_config, "base forcelink-master configuration");
    v.number("rate_hz", rate_hz, between(1, 20000), "lockstep control rate [Hz]");
    v.path_list(
        "operators", operators, 0,
        "one operator file per participant; none: the master config's own device, once per condition");
    v.list("conditions", conditions, 1, "the conditions every operator runs");
  }
};

}  // namespace forcelink::analysis
