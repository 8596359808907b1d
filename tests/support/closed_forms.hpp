#pragma once
// Exact solutions the model tests compare against, independent of the integrators they check.
#include <cassert>
#include <cmath>
#include <complex>
#include <functional>

namespace forcelink::test {

/// A point on one axis: position and velocity.
struct Phase {
  double x = 0.0;
  double v = 0.0;
};

/// m·ẍ + c·ẋ + k·x = F from `start`, after t seconds (m > 0; k = 0 and c = 0 allowed; not critically damped).
inline Phase linear_response(double m, double c, double k, double F, Phase start, double t) {
  if (k == 0 && c == 0) return {start.x + start.v * t + F * t * t / (2 * m), start.v + F * t / m};
  if (k == 0) {  // first order in v: v → F/c with time constant m/c
    const double vt = F / c, decay = std::exp(-c * t / m);
    return {start.x + vt * t + (start.v - vt) * (m / c) * (1 - decay), vt + (start.v - vt) * decay};
  }
  // y = x − F/k obeys m·ÿ + c·ẏ + k·y = 0: y = A·e^(r1·t) + B·e^(r2·t), r the roots of m·r² + c·r + k.
  using C = std::complex<double>;
  const C disc = std::sqrt(C(c * c - 4 * m * k));
  assert(std::abs(disc) > 1e-12 * c);
  const C r1 = (-c + disc) / (2 * m), r2 = (-c - disc) / (2 * m);
  const double y0 = start.x - F / k;
  const C A = (start.v - r2 * y0) / (r1 - r2), B = y0 - A;
  const C e1 = std::exp(r1 * t), e2 = std::exp(r2 * t);
  return {F / k + (A * e1 + B * e2).real(), (A * r1 * e1 + B * r2 * e2).real()};
}

/// The first t in (0, t_end] where `happened(t)` turns true, to 1e-15 s by bisection after a scan of 1000
/// points (fine enough for the smooth motions of the tests); a negative value when it never does.
inline double first_time_when(const std::function<bool(double)>& happened, double t_end) {
  constexpr int kScan = 1000;
  for (int i = 1; i <= kScan; ++i) {
    double lo = t_end * (i - 1) / kScan, hi = t_end * i / kScan;
    if (!happened(hi)) continue;
    for (int n = 0; n < 100 && hi - lo > 1e-15; ++n) {
      const double mid = 0.5 * (lo + hi);
      (happened(mid) ? hi : lo) = mid;
    }
    return hi;
  }
  return -1.0;
}

}  // namespace forcelink::test
