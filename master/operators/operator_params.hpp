#pragma once
// The parameters of one scripted operator (docs/OPERATOR_MODEL.md gives the model and its sources).
// A population of operators of different skill is a folder of these files (configs/operators/).
#include <string>

#include "common/config/schema.hpp"
#include "common/model/seed_values.hpp"

namespace forcelink::master {

struct OperatorParams {
  std::string name = "operator";
  int seed = 1;  ///< noise generators' seed: same seed, same trial, bit for bit
  // The person as a controller: the crossover model (master/operators/crossover.hpp; sources in OPERATOR_MODEL.md).
  double reaction_delay_s = 0.2;          ///< τ: visual and central delay [s] (0.15–0.25 s)
  double neuromuscular_lag_s = 0.1;       ///< T_N [s] (about 0.1 s)
  double phase_margin_deg = 40.0;         ///< margin kept at crossover [°] (30–50°)
  double lead_delay_s = 0.14;             ///< extra delay while leading [s] (τ_0 of K/s² minus that of K/s)
  double adaptation_time_s = 0.5;         ///< time to adapt to a changed element (contact made or lost) [s]
  double trim_time_s = 3.0;               ///< T_K: time to trim out an error that stays [s] (0: never)
  double perception_noise_ratio = 0.01;   ///< observation noise / signal variance (−20 dB)
  double perception_correlation_s = 0.1;  ///< correlation time of that noise [s] (visual integration)
  double model_accuracy = 1.0;  ///< the pursuit's inverse of the slave's drag, learned in practice (1: exact)
  // The task as the person paces it.
  double preferred_speed_mps = 0.03;  ///< speed along the path the operator aims for [m/s]
  double slowdown_distance_m = 0.01;  ///< off-path distance at which the operator halves their pace [m]
  double max_speed_mps = 0.12;        ///< largest scalpel speed the pursuit asks for [m/s]
  double depth_tolerance_m = 0.001;   ///< going in: the depth seen this close to the goal starts the cut [m]
  double go_in_time_s = 1.0;          ///< going in: the cut starts after this long in any case [s]
  // The hand.
  double hand_mass_kg = seed::kHandMassKg;              ///< Z_h = m·s + b + k/s, seed 001 eq. 12: m [kg]
  double hand_damping_nspm = seed::kHandDampingNspm;    ///< b [N·s/m]
  double hand_stiffness_npm = seed::kHandStiffnessNpm;  ///< k [N/m]
  double motor_noise_ratio = 0.003;                     ///< motor noise / the control's variance (−25 dB)
  double noise_correlation_s = 0.2;                     ///< correlation time of that noise [s]
  double recentre_speed_mps = 0.01;  ///< speed of a return stroke at the workspace edge [m/s]
  double return_tolerance_m = 0.01;  ///< a return stroke pauses while the error seen exceeds this [m]

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.text("name", name, "operator's name in tables");
    v.integer("seed", seed, 0, 2'000'000'000, "noise seed");
    v.number("reaction_delay_s", reaction_delay_s, between(0, 1), "visual and central delay tau [s]");
    v.number("neuromuscular_lag_s", neuromuscular_lag_s, between(0.001, 1), "neuromuscular lag T_N [s]");
    v.number("phase_margin_deg", phase_margin_deg, between(5, 85), "phase margin kept at crossover [deg]");
    v.number("lead_delay_s", lead_delay_s, between(0, 1), "extra delay while generating lead [s]");
    v.number("adaptation_time_s", adaptation_time_s, between(0.001, 10),
             "time to adapt to a changed element (contact made or lost) [s]");
    v.number("trim_time_s", trim_time_s, between(0, 100),
             "time to trim out an error that stays [s]; 0: never");
    v.number("perception_noise_ratio", perception_noise_ratio, between(0, 1),
             "observation noise variance / the seen error's variance");
    v.number("perception_correlation_s", perception_correlation_s, between(0.001, 10),
             "correlation time of the observation noise [s]");
    v.number("model_accuracy", model_accuracy, between(0, 10), "learned drag / true drag (the pursuit's)");
    v.number("preferred_speed_mps", preferred_speed_mps, positive(1), "pace along the path [m/s]");
    v.number("slowdown_distance_m", slowdown_distance_m, positive(1),
             "off-path distance that halves the pace [m]");
    v.number("max_speed_mps", max_speed_mps, positive(10), "largest scalpel speed asked for [m/s]");
    v.number("depth_tolerance_m", depth_tolerance_m, positive(1), "depth error that starts the cut [m]");
    v.number("go_in_time_s", go_in_time_s, non_negative(60), "longest wait at the first corner [s]");
    v.number("hand_mass_kg", hand_mass_kg, positive(10), "hand impedance mass [kg]");
    v.number("hand_damping_nspm", hand_damping_nspm, non_negative(1e4), "hand impedance damping [N*s/m]");
    v.number("hand_stiffness_npm", hand_stiffness_npm, non_negative(1e5), "hand impedance stiffness [N/m]");
    v.number("motor_noise_ratio", motor_noise_ratio, between(0, 1),
             "motor noise variance / the control's variance");
    v.number("noise_correlation_s", noise_correlation_s, positive(10), "noise correlation time [s]");
    v.number("recentre_speed_mps", recentre_speed_mps, non_negative(1),
             "return-stroke speed at the edge [m/s]");
    v.number("return_tolerance_m", return_tolerance_m, positive(1),
             "error seen that pauses a return stroke [m]");
  }
};

}  // namespace forcelink::master
