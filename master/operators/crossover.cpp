#include "master/operators/crossover.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.hpp"

namespace forcelink::master {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kScanLow = 0.05, kScanHigh = 100.0;  // [rad/s] where a person's crossover can lie
constexpr int kScanPoints = 200;

double log_slope(const auto& magnitude, double w) {
  constexpr double kStep = 1.01;
  return (std::log(magnitude(w * kStep)) - std::log(magnitude(w / kStep))) / (2.0 * std::log(kStep));
}

Equalization equalization_for(double slope) {
  if (slope > -0.5) return Equalization::kLag;  // a gain (or worse, a differentiator): lag, as far as one can
  if (slope <= -1.5) return Equalization::kLead;  // a double integrator: lead, and pay for it in delay
  return Equalization::kGain;
}

/// The form of equalization `e` as adapted to a crossover at ω (gain still 1): its corner sits
/// corner_ratio below ω.
OperatorForm form_at(Equalization e, double w, const HumanLimits& human) {
  OperatorForm f;
  f.equalization = e;
  f.delay_s = human.delay_s;
  f.neuromuscular_s = human.neuromuscular_s;
  f.trim_s = human.trim_s;
  if (e == Equalization::kLag) f.lag_s = human.corner_ratio / w;
  if (e == Equalization::kLead) {
    f.lead_s = human.corner_ratio / w;
    f.delay_s += human.lead_delay_s;
  }
  return f;
}

/// The crossover that keeps the operator's margin with equalization `e`: the first ω, going up, where the
/// phase of the open loop adapted to ω falls through −π + margin. When it never rises that high (a lead that
/// cannot buy enough phase back from the delay), the ω of the largest phase: the best margin there is.
double crossover_for_margin(Equalization e, const ControlledElement& element, const HumanLimits& human) {
  const double target = -kPi + human.phase_margin_rad;
  const auto phase = [&](double w) { return form_at(e, w, human).phase(w) + element.phase(w); };
  const double ratio = std::pow(kScanHigh / kScanLow, 1.0 / kScanPoints);
  double best_w = kScanLow, best_phase = phase(kScanLow), phase_lo = best_phase;
  for (double lo = kScanLow; lo < kScanHigh; lo *= ratio) {
    const double hi = lo * ratio, phase_hi = phase(hi);
    if (phase_hi > best_phase) best_w = hi, best_phase = phase_hi;
    const bool falls_through = phase_lo > target && phase_hi <= target;
    phase_lo = phase_hi;
    if (!falls_through) continue;
    double a = lo, b = hi;
    for (int i = 0; i < 60; ++i) {
      const double m = std::sqrt(a * b);
      (phase(m) > target ? a : b) = m;
    }
    return std::sqrt(a * b);
  }
  return best_w;
}

}  // namespace

std::complex<double> ControlledElement::at(double w) const {
  const std::complex<double> s(0.0, w);
  return gain * std::pow(s, differentiations) / (mass * s * s + damping * s + stiffness);
}

double ControlledElement::phase(double w) const {
  return differentiations * kPi / 2 - std::atan2(damping * w, stiffness - mass * w * w);
}

double ControlledElement::slope(double w) const {
  return log_slope([this](double x) { return std::abs(at(x)); }, w);
}

ControlledElement controlled_element(const MappingConfig& mapping, double mass, double damping,
                                     double stiffness) {
  if (!(mass > 0)) throw ConfigError("controlled element: the scalpel's mass must be positive");
  // A mapping that sends no force leaves nothing to control: refused here, before a gain of 1/0.
  if (mapping.kind == MappingKind::kPositionForce) {
    if (!(mapping.stiffness_npm > 0))
      throw ConfigError("mapping.stiffness_npm: the scripted operator needs k > 0 for position-force");
    return {mapping.stiffness_npm, 0, mass, damping, stiffness};
  }
  if (mapping.kind == MappingKind::kVelocityForce) {
    if (!(mapping.damping_nspm > 0))
      throw ConfigError("mapping.damping_nspm: the scripted operator needs c > 0 for velocity-force");
    return {mapping.damping_nspm, 1, mass, damping, stiffness};
  }
  throw ConfigError("controlled element: the crossover operator drives position-force or velocity-force");
}

const char* to_string(Equalization e) {
  switch (e) {
    case Equalization::kLag:
      return "lag";
    case Equalization::kGain:
      return "gain";
    case Equalization::kLead:
      return "lead";
  }
  return "?";
}

std::complex<double> OperatorForm::at(double w) const {
  const std::complex<double> s(0.0, w);
  const std::complex<double> trim = trim_s > 0.0 ? 1.0 + 1.0 / (trim_s * s) : 1.0;
  return gain * trim * std::exp(-delay_s * s) * (lead_s * s + 1.0) /
         ((lag_s * s + 1.0) * (neuromuscular_s * s + 1.0));
}

double OperatorForm::phase(double w) const {
  const double trim = trim_s > 0.0 ? std::atan(1.0 / (w * trim_s)) : 0.0;
  return -w * delay_s + std::atan(w * lead_s) - std::atan(w * lag_s) - std::atan(w * neuromuscular_s) - trim;
}

Adaptation adapt(const ControlledElement& element, const HumanLimits& human) {
  // The equalization depends on the element's slope at crossover, and the crossover on the equalization:
  // the one whose crossover has the slope it is for. (The gain's crossover decides when the element's slope
  // changes class between the candidates' crossovers.)
  double crossover[3];  // by Equalization
  for (const Equalization e : {Equalization::kLag, Equalization::kGain, Equalization::kLead})
    crossover[static_cast<int>(e)] = crossover_for_margin(e, element, human);
  const auto consistent = [&](Equalization e) {
    return equalization_for(element.slope(crossover[static_cast<int>(e)])) == e;
  };
  Equalization chosen = equalization_for(element.slope(crossover[static_cast<int>(Equalization::kGain)]));
  for (const Equalization e : {Equalization::kGain, Equalization::kLag, Equalization::kLead})
    if (consistent(e)) {
      chosen = e;
      break;
    }
  const double w = crossover[static_cast<int>(chosen)];
  OperatorForm f = form_at(chosen, w, human);
  f.gain = 1.0 / std::abs(open_loop(f, element, w));
  return {f, w};
}

std::complex<double> open_loop(const OperatorForm& form, const ControlledElement& element, double w) {
  return form.at(w) * element.at(w);
}

double error_referred_remnant(const Adaptation& a, double correlation_s) {
  // var = (1/π)∫₀^∞ |Y_p(jω)|² S(ω) dω, S(ω) = 2τ/(1 + ω²τ²): unit variance. On a log grid, dω = ω·d ln ω.
  constexpr double kLow = 1e-4, kHigh = 1e5;
  constexpr int kPoints = 20000;
  const double step = std::log(kHigh / kLow) / kPoints;
  double var = 0.0;
  for (int i = 0; i <= kPoints; ++i) {
    const double w = kLow * std::exp(i * step);
    const double s = 2.0 * correlation_s / (1.0 + w * w * correlation_s * correlation_s);
    const double weight = (i == 0 || i == kPoints) ? 0.5 : 1.0;
    var += weight * std::norm(a.form.at(w)) * s * w * step;
  }
  return std::sqrt(var / kPi) / std::abs(a.form.at(a.crossover_rad_s));
}

void Equalizer::set(const OperatorForm& form) {
  // The states as if the new form had always acted; what the hand is told now stays, and the difference is
  // carried (and fades, if it is to).
  const double before = output_ + carry_;
  output_ =
      form.lag_s > 0.0 && form_.gain != 0.0 ? output_ * form.gain / form_.gain : form.gain * (lead_ + trim_);
  carry_ = before - output_;
  form_ = form;
  k_.dt = 0.0;
}

double Equalizer::step(double error, double dt) {
  // Tustin's rule for y = (a s + 1)/(b s + 1) x: y_k = ((α+1)x_k + (1−α)x_{k−1} − (1−β)y_{k−1})/(β+1).
  if (dt != k_.dt) {  // the coefficients of this form at this step, computed once
    k_.dt = dt;
    k_.alpha = 2.0 * form_.lead_s / dt, k_.beta = 2.0 * form_.neuromuscular_s / dt;
    k_.lag = form_.lag_s > 0.0 ? -std::expm1(-dt / form_.lag_s) : 1.0;
    k_.fade = std::isfinite(fade_s_) ? std::exp(-dt / fade_s_) : 1.0;
  }
  lead_ = ((k_.alpha + 1.0) * error + (1.0 - k_.alpha) * error_ - (1.0 - k_.beta) * lead_) / (k_.beta + 1.0);
  error_ = error;
  if (form_.trim_s > 0.0) trim_ += dt * lead_ / form_.trim_s;
  const double target = form_.gain * (lead_ + trim_);
  output_ = form_.lag_s > 0.0 ? output_ + (target - output_) * k_.lag : target;
  carry_ *= k_.fade;
  return output_ + carry_;
}

}  // namespace forcelink::master
