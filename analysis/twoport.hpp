#pragma once
// Seed 001's 1-DOF teleoperator as a two-port (Hannaford's hybrid form):
//   [ F_h ]   [ h11  h12 ] [ V_h ]
//   [−V_e ] = [ h21  h22 ] [ F_e ]
// derived from the mechanical model as implemented (docs/MODELS.md, "Two-port"): master Z_m = J_m·s + B_m,
// slave Z_s = J_s·s + B_e, coupling C = B_f + K_f/s. The ideal transparent teleoperator has h11 = 0, h12 = 1,
// h21 = −1, h22 = 0.
#include <complex>
#include <vector>

#include "common/config/schema.hpp"
#include "common/model/seed_values.hpp"

namespace forcelink::analysis {

using Complex = std::complex<double>;

/// Z(s) = mass·s + damping + stiffness/s (seed 001 eqs. 12–13's form).
struct Impedance {
  double mass = 0, damping = 0, stiffness = 0;
  [[nodiscard]] Complex at(Complex s) const { return mass * s + damping + stiffness / s; }
  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("mass", mass, non_negative(), "s-coefficient [kg or kg*m^2]");
    v.number("damping", damping, non_negative(), "constant term [N*s/m or N*m*s/rad]");
    v.number("stiffness", stiffness, non_negative(), "1/s-coefficient [N/m or N*m/rad]");
  }
};

struct ArmPart {
  double inertia_kgm2 = 0;
  double friction_nms = 0;
  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("inertia_kgm2", inertia_kgm2, non_negative(), "inertia [kg*m^2]");
    v.number("friction_nms", friction_nms, non_negative(), "viscous friction [N*m*s/rad]");
  }
};

struct FrequencyGrid {
  double min_hz = 0.1, max_hz = 1000.0;
  int points_per_decade = 10;
  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("min_hz", min_hz, positive(1e6), "lowest frequency [Hz]");
    v.number("max_hz", max_hz, positive(1e7), "highest frequency [Hz]");
    v.integer("points_per_decade", points_per_decade, 1, 1000, "log-spaced points per decade");
  }
};

struct TwoPortConfig {
  ArmPart master{seed::kMasterInertiaKgm2, seed::kFrictionNms};  ///< Table 1: m_m, B_m
  ArmPart slave{seed::kSlaveInertiaKgm2, seed::kFrictionNms};    ///< Table 1: m_e, B_e
  double coupling_stiffness = seed::kCouplingStiffnessNmprad;    ///< K_f (Table 1)
  double coupling_damping = 1e-3;                                ///< B_f (docs/MODELS.md)
  double wall_stiffness_nmprad =
      seed::kWallStiffnessNmprad;  ///< K_e: only for evaluating the printed eqs. 4–7
  Impedance operator_hand{seed::kHandMassKg, seed::kHandDampingNspm,
                          seed::kHandStiffnessNpm};  ///< Z_h, eq. 12
  Impedance environment{seed::kEnvironmentMassKg, seed::kEnvironmentDampingNspm,
                        seed::kEnvironmentStiffnessNpm};  ///< Z_e, eq. 13
  FrequencyGrid frequency;

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.section("master", master, "master arm");
    v.section("slave", slave, "slave arm");
    v.number("coupling_stiffness", coupling_stiffness, non_negative(), "K_f [N*m/rad]");
    v.number("coupling_damping", coupling_damping, non_negative(), "B_f [N*m*s/rad]");
    v.number("wall_stiffness_nmprad", wall_stiffness_nmprad, non_negative(), "K_s of the printed eqs. 4-7");
    v.section("operator", operator_hand, "Z_h of eq. 12");
    v.section("environment", environment, "Z_e of eq. 13");
    v.section("frequency", frequency, "the log frequency grid");
  }
};

struct HybridPoint {
  double frequency_hz = 0;
  Complex h11, h12, h21, h22;                                  ///< derived from the model
  Complex printed_h11, printed_h12, printed_h21, printed_h22;  ///< seed 001 eqs. 4–7 as printed
  Complex transmitted;       ///< Z_t: the impedance the operator feels against Z_e
  Complex environment;       ///< Z_e
  double llewellyn_eta = 0;  ///< ≥ 1 with Re h11, Re h22 ≥ 0: absolutely stable
};

/// The hybrid matrix at one angular frequency ω [rad/s].
HybridPoint hybrid_at(const TwoPortConfig& c, double omega);
std::vector<HybridPoint> hybrid_sweep(const TwoPortConfig& c);

}  // namespace forcelink::analysis
