#pragma once
// The parameters of one scripted operator (docs/OPERATOR_MODEL.md gives the model and its sources).
// A population of operators of different skill is a folder of these files (configs/operators/).
#include <string>

#include "common/config/schema.hpp"
#include "common/model/seed_values.hpp"

namespace forcelink::master {

struct OperatorParams {
  std::string name = "operator";
  int seed = 1;                           ///< motor-noise generator seed: same seed, same trial, bit for bit
  double reaction_delay_s = 0.2;          ///< visual reaction delay [s] (0.15–0.3 s in the literature)
  double prediction_s = 0.1;              ///< how far ahead the operator extrapolates what they see [s]
  double preferred_speed_mps = 0.03;      ///< speed along the path the operator aims for [m/s]
  double slowdown_distance_m = 0.01;      ///< off-path distance at which the operator halves their pace [m]
  double correction_gain_per_s = 2.0;     ///< λ: how hard an error seen is corrected [1/s]
  double max_speed_mps = 0.12;            ///< largest scalpel speed the operator asks for [m/s]
  double velocity_time_constant_s = 0.2;  ///< τ_v: time the operator takes to correct a speed error [s]
  double model_accuracy = 1.0;  ///< how well the operator has learned the slave's drag (1 = exactly)
  double hand_mass_kg = seed::kHandMassKg;              ///< Z_h = m·s + b + k/s, seed 001 eq. 12: m [kg]
  double hand_damping_nspm = seed::kHandDampingNspm;    ///< b [N·s/m]
  double hand_stiffness_npm = seed::kHandStiffnessNpm;  ///< k [N/m]
  double motor_noise_n = 0.2;                           ///< standard deviation of the hand's force noise [N]
  double noise_correlation_s = 0.2;                     ///< correlation time of that noise [s]
  double recentre_speed_mps = 0.01;  ///< speed of a return stroke at the workspace edge [m/s]
  double return_tolerance_m = 0.01;  ///< a return stroke pauses while the error seen exceeds this [m]

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.text("name", name, "operator's name in tables");
    v.integer("seed", seed, 0, 2'000'000'000, "motor-noise seed");
    v.number("reaction_delay_s", reaction_delay_s, between(0, 1), "visual reaction delay [s]");
    v.number("prediction_s", prediction_s, between(0, 1), "extrapolation of what is seen [s]");
    v.number("preferred_speed_mps", preferred_speed_mps, positive(1), "pace along the path [m/s]");
    v.number("slowdown_distance_m", slowdown_distance_m, positive(1),
             "off-path distance that halves the pace [m]");
    v.number("correction_gain_per_s", correction_gain_per_s, non_negative(100),
             "correction gain lambda [1/s]");
    v.number("max_speed_mps", max_speed_mps, positive(10), "largest scalpel speed asked for [m/s]");
    v.number("velocity_time_constant_s", velocity_time_constant_s, positive(10),
             "speed-error correction time [s]");
    v.number("model_accuracy", model_accuracy, positive(10), "learned drag / true drag");
    v.number("hand_mass_kg", hand_mass_kg, positive(10), "hand impedance mass [kg]");
    v.number("hand_damping_nspm", hand_damping_nspm, non_negative(1e4), "hand impedance damping [N*s/m]");
    v.number("hand_stiffness_npm", hand_stiffness_npm, non_negative(1e5), "hand impedance stiffness [N/m]");
    v.number("motor_noise_n", motor_noise_n, non_negative(10), "hand force noise, standard deviation [N]");
    v.number("noise_correlation_s", noise_correlation_s, positive(10), "noise correlation time [s]");
    v.number("recentre_speed_mps", recentre_speed_mps, non_negative(1),
             "return-stroke speed at the edge [m/s]");
    v.number("return_tolerance_m", return_tolerance_m, positive(1),
             "error seen that pauses a return stroke [m]");
  }
};

}  // namespace forcelink::master
