// The crossover model's mechanisms, each against its closed form (docs/OPERATOR_MODEL.md): the operator
// adapted to a gain, an integrator and a double integrator lags, keeps a gain, and leads; the adapted open
// loop crosses over where the phase-margin condition puts it and looks like an integrator there; harder
// elements cross over lower; the remnant grows with the lead; the discrete equalizer is the describing
// function it claims to be.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "common/error.hpp"
#include "common/model/scalpel_params.hpp"
#include "master/operators/crossover.hpp"

namespace forcelink::master {
namespace {

constexpr double kPi = std::numbers::pi;

const HumanLimits kHuman{.delay_s = 0.2,
                         .neuromuscular_s = 0.1,
                         .phase_margin_rad = 40.0 * kPi / 180.0,
                         .lead_delay_s = 0.14,
                         .corner_ratio = 5.0};

/// The root of a decreasing f on [lo, hi], by bisection: the test's own solver, not the model's.
double root(const std::function<double(double)>& f, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    (f(m) > 0 ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

double open_loop_slope(const Adaptation& a, const ControlledElement& e) {
  const double w = a.crossover_rad_s, k = 1.001;
  return (std::log(std::abs(open_loop(a.form, e, w * k))) - std::log(std::abs(open_loop(a.form, e, w / k)))) /
         (2 * std::log(k));
}

const ControlledElement kGainElement{
    .gain = 2.0, .differentiations = 0, .mass = 0, .damping = 0, .stiffness = 1};
const ControlledElement kIntegrator{
    .gain = 3.0, .differentiations = 0, .mass = 0, .damping = 1, .stiffness = 0};
const ControlledElement kDoubleIntegrator{
    .gain = 4.0, .differentiations = 0, .mass = 1, .damping = 0, .stiffness = 0};

TEST(Crossover, ForAPureIntegratorTheOperatorIsAGainAndCrossesOverAtTheMarginsFrequency) {
  const Adaptation a = adapt(kIntegrator, kHuman);
  EXPECT_EQ(a.form.equalization, Equalization::kGain);
  // Phase of ω_c·e^{−τs}/((T_N s + 1)·s): −π/2 − ωτ − atan(ωT_N) = −π + φ_m.
  const double expected = root(
      [](double w) {
        return kPi / 2 - kHuman.phase_margin_rad - w * kHuman.delay_s - std::atan(w * kHuman.neuromuscular_s);
      },
      0.01, 50);
  EXPECT_NEAR(a.crossover_rad_s, expected, 1e-3 * expected);
  EXPECT_NEAR(std::abs(open_loop(a.form, kIntegrator, a.crossover_rad_s)), 1.0, 1e-9);
  EXPECT_NEAR(open_loop_slope(a, kIntegrator), -1.0, 0.1);  // the crossover model: L ≈ ω_c/s there
  EXPECT_NEAR(a.form.gain, expected * std::abs(1.0 + std::complex<double>(0, expected * 0.1)) / 3.0, 1e-3);
}

TEST(Crossover, ForADoubleIntegratorTheOperatorLeadsPaysInDelayAndCrossesOverWhereTheLeadAllows) {
  const Adaptation a = adapt(kDoubleIntegrator, kHuman);
  EXPECT_EQ(a.form.equalization, Equalization::kLead);
  EXPECT_DOUBLE_EQ(a.form.delay_s, kHuman.delay_s + kHuman.lead_delay_s);
  EXPECT_NEAR(a.form.lead_s * a.crossover_rad_s, kHuman.corner_ratio, 1e-6);
  // −π + atan(ω T_L) − ω(τ + Δτ) − atan(ω T_N) = −π + φ_m, with ω·T_L = the corner ratio.
  const double expected = root(
      [](double w) {
        return std::atan(kHuman.corner_ratio) - kHuman.phase_margin_rad -
               w * (kHuman.delay_s + kHuman.lead_delay_s) - std::atan(w * kHuman.neuromuscular_s);
      },
      0.01, 50);
  EXPECT_NEAR(a.crossover_rad_s, expected, 1e-3 * expected);
  EXPECT_NEAR(std::abs(open_loop(a.form, kDoubleIntegrator, a.crossover_rad_s)), 1.0, 1e-9);
  EXPECT_NEAR(open_loop_slope(a, kDoubleIntegrator), -1.0, 0.15);
}

TEST(Crossover, ForAGainTheOperatorLagsAndHarderElementsCrossOverLower) {
  const Adaptation gain = adapt(kGainElement, kHuman);
  EXPECT_EQ(gain.form.equalization, Equalization::kLag);
  const double expected = root(
      [](double w) {
        return kPi - kHuman.phase_margin_rad - std::atan(kHuman.corner_ratio) - w * kHuman.delay_s -
               std::atan(w * kHuman.neuromuscular_s);
      },
      0.01, 50);
  EXPECT_NEAR(gain.crossover_rad_s, expected, 1e-3 * expected);
  EXPECT_NEAR(open_loop_slope(gain, kGainElement), -1.0, 0.15);
  // McRuer & Jex 1967: the crossover falls as the element asks for more of the operator.
  const double w_gain = gain.crossover_rad_s, w_int = adapt(kIntegrator, kHuman).crossover_rad_s,
               w_dint = adapt(kDoubleIntegrator, kHuman).crossover_rad_s;
  EXPECT_GT(w_gain, w_int);
  EXPECT_GT(w_int, w_dint);
  // And every one lies in the range measured for people, a few rad/s (1-6 rad/s).
  for (const double w : {w_gain, w_int, w_dint}) {
    EXPECT_GT(w, 1.0);
    EXPECT_LT(w, 6.0);
  }
}

TEST(Crossover, TheRemnantGrowsWithTheLeadTheElementAsksFor) {
  constexpr double kCorrelation = 0.1;
  const double lag = error_referred_remnant(adapt(kGainElement, kHuman), kCorrelation);
  const double gain = error_referred_remnant(adapt(kIntegrator, kHuman), kCorrelation);
  const double lead = error_referred_remnant(adapt(kDoubleIntegrator, kHuman), kCorrelation);
  EXPECT_LT(1.5 * gain, lead);
  // (A lag raises the slow part of the noise instead, against its gain at crossover: `lag` is no
  // smaller than `gain` — the model says nothing of the lag's remnant, and this is not asserted.)
  (void)lag;
  // A pure gain with its neuromuscular lag: closed form of (1/π)∫ S/(1 + ω²T_N²) dω for OU noise of
  // correlation τ, |Y_p(jω_c)| = K/|1 + jω_c T_N|: var = τ/(τ + T_N).
  const Adaptation a = adapt(kIntegrator, kHuman);
  const double tn = kHuman.neuromuscular_s, wc = a.crossover_rad_s;
  EXPECT_NEAR(gain, std::sqrt(kCorrelation / (kCorrelation + tn)) * std::hypot(1.0, wc * tn), 1e-3);
}

TEST(Crossover, TheDiscreteEqualizerIsTheDescribingFunction) {
  const Adaptation a = adapt(kDoubleIntegrator, kHuman);
  const double dt = 0.001, w = 2.0;
  for (const Adaptation& form : {a, adapt(kGainElement, kHuman)}) {
    Equalizer eq;
    eq.set(form.form);
    // Drive with a sine and read the output's amplitude and phase over whole periods, after settling.
    double c = 0, s = 0;
    const int settle = 40000, periods = 10, n = static_cast<int>(std::lround(periods * 2 * kPi / w / dt));
    for (int k = 0; k < settle + n; ++k) {
      const double t = k * dt, y = eq.step(std::sin(w * t), dt);
      if (k >= settle) c += y * std::cos(w * t), s += y * std::sin(w * t);
    }
    const std::complex<double> measured(2 * s / n, 2 * c / n);
    OperatorForm no_delay = form.form;
    no_delay.delay_s = 0;
    const std::complex<double> expected = no_delay.at(w);
    EXPECT_NEAR(std::abs(measured), std::abs(expected), 0.01 * std::abs(expected));
    EXPECT_NEAR(std::arg(measured), std::arg(expected), 0.01);
  }
}

TEST(Crossover, AChangeOfFormIsBumpless) {
  Equalizer eq(0.5);
  eq.set(adapt(kGainElement, kHuman).form);
  double y = 0;
  for (int k = 0; k < 3000; ++k) y = eq.step(0.01, 0.001);
  const OperatorForm lead = adapt(kDoubleIntegrator, kHuman).form;
  eq.set(lead);
  const double after = eq.step(0.01, 0.001);
  // The new form on its own would be at K·e: far from where the hand was.
  EXPECT_GT(std::fabs(lead.gain * 0.01 - y), 0.2 * std::fabs(y));
  // Bumpless: one tick later the output has moved by at most dt/fade of the difference.
  EXPECT_NEAR(after, y, 0.01 * std::fabs(y));
  double later = after;
  for (int k = 0; k < 5000; ++k) later = eq.step(0.01, 0.001);  // ten fades: the bump is gone
  EXPECT_NEAR(later, lead.gain * 0.01, 0.01 * std::fabs(lead.gain * 0.01));
}

/// The steady error of an integrator element 3/s with a constant disturbance at its input, closed by the
/// operator with delay (a delay line of τ) after 60 s.
double steady_error_under_disturbance(const HumanLimits& human) {
  const Adaptation a = adapt(kIntegrator, human);
  Equalizer eq;
  eq.set(a.form);
  const double dt = 0.001, disturbance = 0.002;
  std::vector<double> delay(static_cast<std::size_t>(std::lround(a.form.delay_s / dt)) + 1, 0.0);
  double x = 0.0, p = 0.0;
  std::size_t head = 0;
  for (int k = 0; k < 60000; ++k) {
    delay[head] = -x;  // the reference is 0: the error seen is −x, as it was τ ago
    head = (head + 1) % delay.size();
    p = eq.step(delay[head], dt);
    x += dt * kIntegrator.gain * (p + disturbance);
  }
  return x;
}

TEST(Crossover, TheTrimRemovesASteadyErrorThatTheCrossoverLeaves) {
  // Without a trim a gain closing an integrator leaves the disturbance over the gain: x = d/K.
  const Adaptation a = adapt(kIntegrator, kHuman);
  EXPECT_NEAR(steady_error_under_disturbance(kHuman), 0.002 / a.form.gain, 0.02 * 0.002 / a.form.gain);
  HumanLimits trimming = kHuman;
  trimming.trim_s = 3.0;
  const Adaptation t = adapt(kIntegrator, trimming);
  EXPECT_LT(std::fabs(steady_error_under_disturbance(trimming)), 0.01 * 0.002 / t.form.gain);
  // The trim costs phase at crossover, so the crossover falls a little.
  EXPECT_LT(t.crossover_rad_s, a.crossover_rad_s);
  EXPECT_GT(t.crossover_rad_s, 0.8 * a.crossover_rad_s);
}

TEST(Crossover, TheScalpelsElementsAskForWhatTheirSlopesSay) {
  const ScalpelSkinParams p;
  MappingConfig vf, pf;
  vf.kind = MappingKind::kVelocityForce;
  pf.kind = MappingKind::kPositionForce;
  const auto form = [&](const MappingConfig& m, double d, double k) {
    return adapt(controlled_element(m, p.mass_kg, d, k), kHuman).form.equalization;
  };
  EXPECT_EQ(form(vf, 2.0, 0.0), Equalization::kLag);   // c/(m s + B): a gain below B/m
  EXPECT_EQ(form(vf, 0.0, 0.0), Equalization::kGain);  // c/(m s): an integrator
  EXPECT_EQ(form(pf, 2.0, 0.0), Equalization::kGain);  // k/(s(m s + B)): an integrator below B/m
  EXPECT_EQ(form(pf, 0.0, 0.0), Equalization::kLead);  // k/(m s²): a double integrator
  // In the skin, along its normal: velocity-force is a differentiator below the skin's corner, which no
  // lag makes an integrator of; position-force is a gain.
  const auto normal_vf = controlled_element(vf, p.mass_kg, 2.0 + p.skin_damping_nspm, p.skin_stiffness_npm);
  EXPECT_NEAR(normal_vf.slope(1.0), 1.0, 0.05);
  EXPECT_EQ(form(vf, 2.0 + p.skin_damping_nspm, p.skin_stiffness_npm), Equalization::kLag);
  EXPECT_EQ(form(pf, 2.0 + p.skin_damping_nspm, p.skin_stiffness_npm), Equalization::kLag);
}

TEST(Crossover, AMappingThatSendsNoForceIsRefusedBeforeAnyGainIsComputed) {
  MappingConfig m;
  m.kind = MappingKind::kVelocityForce;
  m.damping_nspm = 0.0;
  EXPECT_THROW(controlled_element(m, 0.05, 2.0, 0.0), ConfigError);
  m.kind = MappingKind::kPositionForce;
  m.stiffness_npm = 0.0;
  EXPECT_THROW(controlled_element(m, 0.05, 2.0, 0.0), ConfigError);
  m.stiffness_npm = 20.0;
  EXPECT_THROW(controlled_element(m, 0.0, 2.0, 0.0), ConfigError);  // a massless scalpel
}

}  // namespace
}  // namespace forcelink::master
