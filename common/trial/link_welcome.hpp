#pragma once
// What a slave's Welcome says of the link beside its environment's own parameters: whether it closes the
// coupling itself and with which gains, whether it runs TDPA, how early it steps a demand, and its cap on
// the demand (docs/PROTOCOL.md, "The Welcome's parameters"). One struct: the slave encodes it and the master
// decodes it through the same visit(), so each key is spelled once. NaN marks a parameter a slave does not
// send (a coupling it leaves to the master, no TDPA, no early step).
#include <cmath>
#include <limits>
#include <string>

#include "common/codec/perceptual_deadband.hpp"
#include "common/config/numbers.hpp"
#include "common/types.hpp"

namespace forcelink {

struct LinkWelcome {
  static constexpr double kAbsent = std::numeric_limits<double>::quiet_NaN();
  Vec3 coupling_stiffness = Vec3::Constant(kAbsent);  ///< K_f per axis, when the slave closes the coupling
  Vec3 coupling_damping = Vec3::Constant(kAbsent);    ///< B_f per axis, likewise
  double passivity_tdpa = kAbsent;                    ///< 1: the slave runs TDPA
  double demand_window_s = kAbsent;                   ///< [s] a demand this early is stepped at once
  double max_demand = kAbsent;                        ///< the slave's cap on |F_s|
  /// Since 1.7, when the slave deadbands its F_e (docs/DATA_REDUCTION.md): its k, floor and keep-alive [s].
  double deadband_k = kAbsent, deadband_floor = kAbsent, deadband_keepalive_s = kAbsent;

  [[nodiscard]] bool closes_coupling() const {
    return coupling_stiffness.allFinite() && coupling_damping.allFinite();
  }
  [[nodiscard]] bool runs_tdpa() const { return passivity_tdpa == 1.0; }
  /// The slave's F_e deadband as its Welcome says it (k 0: none).
  [[nodiscard]] DeadbandConfig feedback_deadband() const {
    DeadbandConfig c;
    if (std::isnan(deadband_k)) return {0, 0, 10};
    c.k = deadband_k;
    if (!std::isnan(deadband_floor)) c.floor = deadband_floor;
    if (!std::isnan(deadband_keepalive_s)) c.keepalive_ms = deadband_keepalive_s * 1e3;
    return c;
  }
  void set_feedback_deadband(const DeadbandConfig& c) {
    if (!c.on()) return;
    deadband_k = c.k, deadband_floor = c.floor, deadband_keepalive_s = c.keepalive_ms * 1e-3;
  }
  [[nodiscard]] double demand_window_or_zero() const {
    return std::isnan(demand_window_s) ? 0.0 : demand_window_s;
  }

  template <class V>
  void visit(V& v) {
    using namespace config;
    for (int i = 0; i < 3; ++i)
      v.number(std::string("coupling_stiffness_") + "xyz"[i], coupling_stiffness[i], non_negative(),
               "the slave's coupling stiffness K_f on this axis");
    for (int i = 0; i < 3; ++i)
      v.number(std::string("coupling_damping_") + "xyz"[i], coupling_damping[i], non_negative(),
               "the slave's coupling damping B_f on this axis");
    v.number("passivity_tdpa", passivity_tdpa, between(0, 1), "1: the slave runs TDPA");
    v.number("demand_window_s", demand_window_s, non_negative(), "how early a demand is stepped at once [s]");
    v.number("deadband_k", deadband_k, between(0, 1), "the slave's F_e deadband, relative");
    v.number("deadband_floor", deadband_floor, non_negative(), "the slave's F_e deadband near zero");
    v.number("deadband_keepalive_s", deadband_keepalive_s, between(1e-4, 1), "the slave's keep-alive [s]");
    v.number("max_demand", max_demand, non_negative(), "the slave's cap on |F_s|");
  }

  /// The parameters this slave sends: every one but the absent.
  [[nodiscard]] config::NamedValues encode() const {
    config::NamedValues out = config::collect_numbers(*this);
    std::erase_if(out, [](const auto& kv) { return std::isnan(kv.second); });
    return out;
  }
  [[nodiscard]] static LinkWelcome decode(const config::NamedValues& welcome) {
    return config::read_numbers<LinkWelcome>(welcome);
  }
};

}  // namespace forcelink
