#pragma once
// Seed 001's 1-DOF teleoperator as one system (eqs. 1–2, signs corrected: docs/MODELS.md), the reference the
// split runs — master and slave apart, over TCP, simulated or through DAQ boards — are compared with.
#include <cmath>
#include <functional>
#include <vector>

#include "common/model/rotary_arm.hpp"

namespace forcelink::test {

struct CoupledArmsState {
  double xm = 0, vm = 0, xs = 0, vs = 0;
};

/// Eqs. 1–2 with the operator's torque τ(t) on the master, semi-implicit Euler at 1 µs (converged far
/// below the tests' tolerances); the state after each of `ticks` ticks of dt.
inline std::vector<CoupledArmsState> simulate_coupled_arms(const RotaryArmParams& m, const RotaryArmParams& s,
                                                           double Kf, double Bf,
                                                           const std::function<double(double)>& torque,
                                                           double dt, int ticks) {
  RotaryArm slave_wall(s);  // for its wall torque only
  CoupledArmsState x;
  std::vector<CoupledArmsState> out;
  const int sub = static_cast<int>(std::lround(dt / 1e-6));
  const double h = dt / sub;
  for (int k = 0; k < ticks; ++k) {
    const double tau = torque(k * dt);  // held over the tick, as the devices hold it
    for (int i = 0; i < sub; ++i) {
      const double coupling = Kf * (x.xm - x.xs) + Bf * (x.vm - x.vs);
      const double am = (tau - m.friction_nms * x.vm - coupling) / m.inertia_kgm2;  // eq. 1
      const double as =
          (coupling - s.friction_nms * x.vs - slave_wall.wall_torque(x.xs, x.vs)) / s.inertia_kgm2;  // eq. 2
      x.vm += h * am;
      x.vs += h * as;
      x.xm += h * x.vm;
      x.xs += h * x.vs;
    }
    out.push_back(x);
  }
  return out;
}

}  // namespace forcelink::test
