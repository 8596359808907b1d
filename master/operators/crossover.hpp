#pragma once
// The crossover model of manual control (McRuer & Jex 1967; McRuer 1980), as the scripted operator uses it
// (docs/OPERATOR_MODEL.md). A person closing a loop around a controlled element Y_c adapts their own
// describing function
//   Y_p(s) = K · e^{−τ_e s} · (T_L s + 1) / ((T_I s + 1)(T_N s + 1)) · (1 + 1/(T_K s))
// so that the open loop Y_p·Y_c looks like an integrator, ω_c·e^{−τ_e s}/s, around the crossover ω_c:
// a lag (T_I) where Y_c is a gain, nothing where it is an integrator, a lead (T_L) where it is a double
// integrator — the lead costing extra delay. The last factor acts far below crossover: a person who keeps
// seeing the same error removes it in the end (the trim, T_K; 0 leaves it out). Pure: no I/O.
#include <complex>

#include "master/control/mapping.hpp"

namespace forcelink::master {

/// What one axis of the operator controls: the handle's position p [m] to the scalpel's position x [m],
///   Y_c(s) = gain · s^differentiations / (mass·s² + damping·s + stiffness).
struct ControlledElement {
  double gain = 1.0;
  int differentiations = 0;  ///< 0: position-force (F_s = k·p); 1: velocity-force (F_s = c·ṗ)
  double mass = 0.0, damping = 0.0, stiffness = 0.0;

  [[nodiscard]] std::complex<double> at(double w) const;
  /// Phase [rad], continuous in ω (no wrapping).
  [[nodiscard]] double phase(double w) const;
  /// d log|Y_c| / d log ω at ω: 0 for a gain, −1 for an integrator, −2 for a double integrator.
  [[nodiscard]] double slope(double w) const;
};

/// The element a mapping makes of a scalpel of mass m [kg] against damping d [N·s/m] and stiffness k
/// [N/m] (the skin's, when the axis is in it): position-force k_p/(m s² + d s + k), velocity-force
/// c·s/(m s² + d s + k). Throws ConfigError, naming the key, when the mapping sends no force (k or c not
/// positive, or the coupling) or the mass is not positive.
ControlledElement controlled_element(const MappingConfig& mapping, double mass, double damping,
                                     double stiffness);

/// The person's limits, the same whatever they control.
struct HumanLimits {
  double delay_s = 0.2;           ///< τ: visual and central processing delay [s]
  double neuromuscular_s = 0.1;   ///< T_N: neuromuscular lag [s]
  double phase_margin_rad = 0.7;  ///< the stability margin the operator keeps at crossover [rad]
  double lead_delay_s = 0.14;     ///< extra delay while generating lead [s]
  double corner_ratio = 5.0;      ///< ω_c·T_L (or ω_c·T_I): how far below crossover the lead or lag sits
  double trim_s = 0.0;            ///< T_K: time to trim out a steady error [s]; 0: no trim
};

enum class Equalization { kLag, kGain, kLead };
const char* to_string(Equalization e);

/// The operator's describing function Y_p.
struct OperatorForm {
  Equalization equalization = Equalization::kGain;
  double gain = 1.0;  ///< K [handle metres per metre of error]
  double lead_s = 0.0, lag_s = 0.0, delay_s = 0.0, neuromuscular_s = 0.1, trim_s = 0.0;

  [[nodiscard]] std::complex<double> at(double w) const;
  [[nodiscard]] double phase(double w) const;
};

struct Adaptation {
  OperatorForm form;
  double crossover_rad_s = 0.0;  ///< ω_c: |Y_p·Y_c| = 1 there
};

/// The operator adapted to `element`: the equalization its slope near crossover asks for, and the crossover
/// at which the open loop keeps the operator's phase margin, with the gain that puts |Y_p·Y_c| = 1 there.
Adaptation adapt(const ControlledElement& element, const HumanLimits& human);

/// Y_p(jω)·Y_c(jω).
std::complex<double> open_loop(const OperatorForm& form, const ControlledElement& element, double w);

/// The remnant the operator's equalization makes of perception noise: the standard deviation of Y_p's
/// output for noise of unit standard deviation and correlation time `correlation_s` (an Ornstein–Uhlenbeck
/// process), referred back to the error by |Y_p(jω_c)|. A lead amplifies the noise's fast part, so it grows
/// with the lead the element asks for.
double error_referred_remnant(const Adaptation& a, double correlation_s);

/// Y_p without its delay (the operator's vision delays what they see), run tick by tick: the error through
/// (T_L s + 1)/(T_N s + 1) (Tustin's rule), times the gain, through the lag 1/(T_I s + 1). A change of form
/// (the operator has adapted to the scalpel entering or leaving the skin) never makes the output jump: the
/// states become the new form's and the difference in the output is carried, fading over `fade_s`. With
/// position-force the handle's place is the force, so the operator lets it go to the new form's; with
/// velocity-force only its motion is, and a fade would be a push: there `fade_s` is infinite.
class Equalizer {
 public:
  explicit Equalizer(double fade_s = 0.5) : fade_s_(fade_s) {}
  void set(const OperatorForm& form);
  double step(double error, double dt);
  [[nodiscard]] const OperatorForm& form() const { return form_; }

 private:
  OperatorForm form_;
  double fade_s_;
  double error_ = 0.0, lead_ = 0.0, trim_ = 0.0, output_ = 0.0, carry_ = 0.0;  // the hand starts at rest
  struct {
    double dt = 0.0, alpha = 0.0, beta = 0.0, lag = 1.0, fade = 1.0;
  } k_;  // the form's coefficients at step dt
};

}  // namespace forcelink::master
