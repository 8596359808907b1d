#pragma once
// One integrator substep of a model whose force law changes where it touches a surface (the scalpel's skin,
// an arm's wall). Testing contact only at the start of each substep starts the contact's damping up to a
// substep late, an error of the order c·v·h on every tick that crosses (docs/MODELS.md, "Contact changes").
// Here a substep that ends on the other side is split at the crossing: the old law up to it, the new after.
#include <algorithm>

namespace forcelink {

/// `piece(state, h, inside)` advances `state` by h under one side's law; `gap(state)` is < 0 on the contact
/// side. The crossing's fraction of the substep is found by regula falsi on the gap of `piece`'s own
/// trajectory (exact in two iterations when that gap is linear or nearly so in the step length).
template <class State, class Piece, class Gap>
State contact_substep(const State& start, double h, const Piece& piece, const Gap& gap) {
  const double g0 = gap(start);
  const bool inside = g0 < 0;
  const State end = piece(start, h, inside);
  const double g1 = gap(end);
  if ((g1 < 0) == inside) return end;
  double lo = 0.0, g_lo = g0, hi = 1.0, g_hi = g1;  // the gap changes sign between lo and hi
  double s = 0.0;
  State at = start;
  for (int i = 0; i < 3; ++i) {
    s = std::clamp(lo + (hi - lo) * g_lo / (g_lo - g_hi), lo, hi);
    at = piece(start, s * h, inside);
    const double g = gap(at);
    if (g == 0.0) break;
    ((g < 0) == inside ? lo : hi) = s;
    ((g < 0) == inside ? g_lo : g_hi) = g;
  }
  return piece(at, (1.0 - s) * h, !inside);  // from the crossing on, the law of the side it ended on
}

}  // namespace forcelink
