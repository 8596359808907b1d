#pragma once
// What a slave's Welcome says of the link beside its environment's own parameters: whether it closes the
// coupling itself and with which gains, whether it runs TDPA, how early it steps a demand, and its cap on
// the demand (docs/PROTOCOL.md, "The Welcome's parameters"). One struct: the slave encodes it and the master
// decodes it through the same visit(), so each key is spelled once. NaN marks a parameter a slave does not
// send (a coupling it leaves to the master, no TDPA, no early step).
#include <cmath>
#include <limits>
#include <string>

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

  [[nodiscard]] bool closes_coupling() const {
    return coupling_stiffness.allFinite() && coupling_damping.allFinite();
  }
  [[nodiscard]] bool runs_tdpa() const { return passivity_tdpa == 1.0; }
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
