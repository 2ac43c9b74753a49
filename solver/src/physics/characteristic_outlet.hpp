// The depth a free-surface outlet imposes from the shallow-water characteristics (issue 13; the
// derivation is in validation/cut_dam_break/README.md). With u the depth-mean velocity along the
// outward normal and c = sqrt(g h), the 1-D shallow-water equations carry
//   R+ = u + 2 c  along dx/dt = u + c  (outwards: from the fluid to the opening),
//   R- = u - 2 c  along dx/dt = u - c  (outwards where u > c, inwards where u < c).
// At an outlet into a free overfall or a dry bed nothing comes back in: a subcritical flow
// (u < c) leaves through a control section where it turns critical, u_b = c_b, and R+ from the
// fluid then gives c_b = R+ / 3, h_b = (u + 2 c)^2 / (9 g); a supercritical flow (u >= c) has
// both invariants from the fluid, h_b = h. In Ritter's dry-bed dam-break R+ = 2 sqrt(g d) over
// the whole rarefaction, so h_b = 4 d / 9 at every time before the back wall's reflection: the
// dam site's depth of the uncut flow. A negative R+ (an inflow faster than 2 c) gives h_b = 0.
// Into still water of depth d_r beyond the opening (a flume that goes on: boundary[].
// downstream_depth), R- = -2 c_r comes in from it, c_r = sqrt(g d_r), and a subcritical exit state
// has c_b = (R+ + 2 c_r) / 4, u_b = (R+ - 2 c_r) / 2: still water at d_r stays (h_b = d_r), and a
// long wave of height eta on it leaves with h_b = d_r + eta + O(eta^2 / d_r), the linear
// non-reflecting condition. That state is subcritical while R+ <= 6 c_r; above, the reservoir
// cannot hold the flow back and the opening turns critical as into a dry bed (d_r = 0).
#pragma once

#include <algorithm>
#include <cmath>

namespace sluice {

// h_b from the fluid's depth h >= 0, its depth-mean outward velocity u, |g| > 0 and the still
// depth d_r >= 0 beyond the opening (0: a free overfall or a dry bed).
inline double characteristic_outlet_depth(double h, double u, double g, double downstream_depth = 0.0) {
  const double c = std::sqrt(g * std::max(h, 0.0));
  if (u >= c) return std::max(h, 0.0);  // supercritical: both invariants from the fluid
  const double r_plus = u + 2.0 * c;
  if (downstream_depth > 0.0) {
    const double c_r = std::sqrt(g * downstream_depth);
    if (r_plus <= 6.0 * c_r) {  // subcritical exit into the still water: R- = -2 c_r comes in
      const double c_b = std::max(r_plus + 2.0 * c_r, 0.0) / 4.0;
      return c_b * c_b / g;
    }
  }
  const double c_b = std::max(r_plus, 0.0) / 3.0;  // R+ = u_b + 2 c_b with u_b = c_b
  return c_b * c_b / g;
}

}  // namespace sluice
