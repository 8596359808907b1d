#pragma once
// The 3-DOF arm's Welcome parameters as one struct: the slave encodes them and every reader (the master's
// devices, the view, the analysis) decodes them through this visit(), so each key is spelled once.
#include "common/config/numbers.hpp"
#include "common/model/manipulator3.hpp"

namespace forcelink {

struct Manipulator3Welcome {
  Manipulator3Geometry geometry;  ///< what a master or a view draws the arm with
  double base_inertia_kgm2 = Manipulator3Params{}.base_inertia_kgm2;
  double shoulder_mass_kg = Manipulator3Params{}.shoulder_mass_kg;
  double shoulder_inertia_kgm2 = Manipulator3Params{}.shoulder_inertia_kgm2;
  double tool_mass_kg = Manipulator3Params{}.tool_mass_kg;
  double cartesian_frame = 0;  ///< 1: demand and feedback are the tip's; 0: the joints'
  double obstacles = 0;        ///< how many, not where
  double substep_s = 0;        ///< [s]

  [[nodiscard]] bool cartesian() const { return cartesian_frame != 0.0; }

  template <class V>
  void visit(V& v) {
    using namespace config;
    geometry.visit(v);  // flat: the Welcome is one list of names
    v.number("base_inertia_kgm2", base_inertia_kgm2, positive(1e3), "I1 [kg*m^2]");
    v.number("shoulder_mass_kg", shoulder_mass_kg, non_negative(1e3), "m2 [kg]");
    v.number("shoulder_inertia_kgm2", shoulder_inertia_kgm2, positive(1e3), "I2 [kg*m^2]");
    v.number("tool_mass_kg", tool_mass_kg, positive(1e3), "m3 [kg]");
    v.number("cartesian_frame", cartesian_frame, between(0, 1), "1: the tip's frame, 0: the joints'");
    v.number("obstacles", obstacles, non_negative(1e6), "how many obstacles the slave has");
    v.number("substep_s", substep_s, non_negative(1), "the integration substep [s]");
  }
};

}  // namespace forcelink
