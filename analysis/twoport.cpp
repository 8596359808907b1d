#include "analysis/twoport.hpp"

#include <cmath>

namespace forcelink::analysis {

HybridPoint hybrid_at(const TwoPortConfig& c, double omega) {
  const Complex s(0.0, omega);
  const Complex zm = c.master.inertia_kgm2 * s + c.master.friction_nms;
  const Complex zs = c.slave.inertia_kgm2 * s + c.slave.friction_nms;
  const Complex cc = c.coupling_damping + c.coupling_stiffness / s;
  HybridPoint p;
  p.frequency_hz = omega / (2 * M_PI);
  // Slave: Z_s·V_e = C·(V_h − V_e) − F_e  ⇒  V_e = (C·V_h − F_e)/(Z_s + C).
  // Master: F_h = Z_m·V_h + C·(V_h − V_e).
  p.h11 = zm + cc * zs / (zs + cc);
  p.h12 = cc / (zs + cc);
  p.h21 = -cc / (zs + cc);
  p.h22 = 1.0 / (zs + cc);
  // Eqs. 4–7 exactly as printed, with the seed's own names: Z_m = m_m·s, Z_s = m_s·s, C_m = B_m·s,
  // C_s = C_1 = B_s + K_s/s, C_2 = K_f.
  const Complex Zm = c.master.inertia_kgm2 * s, Zs = c.slave.inertia_kgm2 * s, Cm = c.master.friction_nms * s;
  const Complex C1 = c.slave.friction_nms + c.wall_stiffness_nmprad / s, Cs = C1;
  const double C2 = c.coupling_stiffness;
  p.printed_h11 = (Zs + Cs) * (Zm + Cm) / ((Zm + Cm) + C1);
  p.printed_h12 = (1.0 - C2) * (Zm + Cm) / (C1 + Zm + Cm) - C2;
  p.printed_h21 = (Zs + Cs) / ((Zm + Cm) + C1);
  p.printed_h22 = (1.0 - C2) / (C1 + Cm + Zm);
  p.environment = c.environment.at(s);
  const Complex det = p.h11 * p.h22 - p.h12 * p.h21;
  p.transmitted = (p.h11 + det * p.environment) / (1.0 + p.h22 * p.environment);
  const Complex k = p.h12 * p.h21;
  p.llewellyn_eta = (-k.real() + 2.0 * p.h11.real() * p.h22.real()) / std::abs(k);
  return p;
}

std::vector<HybridPoint> hybrid_sweep(const TwoPortConfig& c) {
  std::vector<HybridPoint> out;
  const double decades = std::log10(c.frequency.max_hz / c.frequency.min_hz);
  const int n = std::max(1, static_cast<int>(std::lround(decades * c.frequency.points_per_decade)));
  for (int i = 0; i <= n; ++i) {
    const double f = c.frequency.min_hz * std::pow(10.0, decades * i / n);
    out.push_back(hybrid_at(c, 2 * M_PI * f));
  }
  return out;
}

}  // namespace forcelink::analysis
