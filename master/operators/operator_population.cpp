#include "master/operators/operator_population.hpp"

#include <cstdio>
#include <random>

namespace forcelink::master {

const std::vector<ParameterRange>& population_ranges() {
  static const std::vector<ParameterRange> ranges{
      {"reaction_delay_s", &OperatorParams::reaction_delay_s, 0.15, 0.25,
       "visual and central delay in compensatory tracking (McRuer & Jex 1967)"},
      {"neuromuscular_lag_s", &OperatorParams::neuromuscular_lag_s, 0.08, 0.12,
       "neuromuscular lag T_N about 0.1 s (McRuer & Jex 1967)"},
      {"phase_margin_deg", &OperatorParams::phase_margin_deg, 30.0, 50.0,
       "phase margins at crossover in compensatory tracking, a few tens of degrees (McRuer & Jex 1967)"},
      {"lead_delay_s", &OperatorParams::lead_delay_s, 0.10, 0.18,
       "extra effective delay with lead: tau_0 about 0.50 s for K/s^2 against 0.36 s for K/s (McRuer & Jex "
       "1967)"},
      {"perception_noise_ratio", &OperatorParams::perception_noise_ratio, 0.005, 0.02,
       "observation noise about -20 dB of the signal's variance (Levison, Baron & Kleinman 1969)"},
      {"model_accuracy", &OperatorParams::model_accuracy, 0.8, 1.2,
       "assumed: how well practice taught the slave's drag (no published range)"},
      {"preferred_speed_mps", &OperatorParams::preferred_speed_mps, 0.025, 0.04,
       "assumed self-paced tracing speed; the task time follows from it, so time is no finding"},
      {"motor_noise_ratio", &OperatorParams::motor_noise_ratio, 0.002, 0.005,
       "motor noise about -25 dB of the control's variance (Levison, Baron & Kleinman 1969)"},
  };
  return ranges;
}

std::vector<OperatorParams> draw_population(int count, int seed) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  std::vector<OperatorParams> out;
  for (int i = 1; i <= count; ++i) {
    OperatorParams op;
    char name[16];
    std::snprintf(name, sizeof name, "op%02d", i);
    op.name = name;
    op.seed = seed * 100 + i;
    for (const ParameterRange& r : population_ranges()) {
      // Rounded to three significant figures: the files stay readable and load back to the same values.
      const double u = std::uniform_real_distribution<double>(r.low, r.high)(rng);
      char text[32];
      std::snprintf(text, sizeof text, "%.3g", u);
      op.*r.field = std::stod(text);
    }
    out.push_back(op);
  }
  return out;
}

std::string operator_file_text(const OperatorParams& op, int population_seed) {
  std::string text =
      "# A scripted participant of the study (docs/OPERATOR_MODEL.md), drawn with\n"
      "# `forcelink-study --draw-operators DIR --population-seed " +
      std::to_string(population_seed) +
      "`: each value uniformly\n# within the range shown. Keys not here keep their defaults "
      "(configs/operators/default.yaml).\n";
  char line[512];
  std::snprintf(line, sizeof line, "name: %s\nseed: %d\n", op.name.c_str(), op.seed);
  text += line;
  for (const ParameterRange& r : population_ranges()) {
    std::snprintf(line, sizeof line, "%s: %g   # %g-%g: %s\n", r.key, op.*r.field, r.low, r.high, r.source);
    text += line;
  }
  return text;
}

}  // namespace forcelink::master
