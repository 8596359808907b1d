#pragma once
// The seeds' published numbers, defined once: every default, config and analysis that quotes them uses
// these names (docs/MODELS.md gives the sources and the unit corrections).
namespace forcelink::seed {

// Seed 001, Table 1: the 1-DOF teleoperator.
inline constexpr double kMasterInertiaKgm2 = 837.218e-6;  ///< m_m
inline constexpr double kSlaveInertiaKgm2 = 2.584e-6;     ///< m_e
inline constexpr double kFrictionNms = 60.9408e-6;        ///< B_m = B_e (printed "N.m/rad": N·m·s/rad)
inline constexpr double kWallStiffnessNmprad = 3.5;       ///< K_e
inline constexpr double kCouplingStiffnessNmprad = 1.0;   ///< K_f

// Seed 001, eq. 12: the operator's hand, Z_h = m·s + b + k/s.
inline constexpr double kHandMassKg = 0.5;
inline constexpr double kHandDampingNspm = 20.0;
inline constexpr double kHandStiffnessNpm = 285.72;

// Seed 001, eq. 13: the environment of the two-port analysis, Z_e = m·s + b + k/s.
inline constexpr double kEnvironmentMassKg = 100.0;
inline constexpr double kEnvironmentDampingNspm = 10000.0;
inline constexpr double kEnvironmentStiffnessNpm = 10000.0;

}  // namespace forcelink::seed
