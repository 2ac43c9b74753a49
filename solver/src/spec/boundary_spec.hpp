// A boundary as a scene gives it: a polyline, its kind (wall or opening) and what an opening
// prescribes. The boundary mesh (geometry/boundary_mesh_2d.hpp) is built from these.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vec.hpp"

namespace sluice {

// wall: no-slip, eq. (14). velocity / pressure: openings with a prescribed velocity (eqs 19-22) or
// pressure (eqs 25-26), through which fluid enters and leaves by vertex mass (eqs 15-18).
enum class BoundaryKind { wall, velocity, pressure };

// What an opening prescribes. Velocities are along the inward normal (positive: inflow).
struct OpeningSpec {
  enum class Profile { uniform, parabolic, solitary, log_law };
  Profile profile = Profile::uniform;
  // solitary (eqs 32-33, solitary_wave.hpp): the wave's amplitude A and the still-water depth d at
  // the inlet, measured up (along -g) from its lowest point
  double amplitude = 0.0, depth = 0.0;
  // uniform: the normal speed; parabolic: the mean normal speed over the opening
  double speed = 0.0;
  // A time table of that speed, [t, speed] pairs with increasing t: linear in between, the end
  // values outside (a ramp lets an inflow start without an impulsive pressure). Empty: speed.
  std::vector<Vec2> speed_table;
  // Pressure openings (eqs 25-26, section 5.4): what p_v and p_s are.
  //   constant:    p = pressure;
  //   hydrostatic: p = max(0, rho |g| (level - z)), z = x . (-g / |g|) the elevation along -g;
  //   bernoulli:   p_v = -rho |u_v|^2 / 2 with u_v the Shepard velocity of eq. (26) (section 7.1);
  //   radiative:   Orlanski (eqs 23-24) at the celerity C, p_s starting from pressure; with a
  //                level (the still water's free surface along -g), eq. (24) advances the
  //                pressure relative to the hydrostatic field below it instead (issue 11:
  //                still water then stays; without it, the paper's form, which drains it);
  //   characteristic: hydrostatic below the depth h_b the shallow-water characteristics give
  //                (characteristic_outlet.hpp), from the fluid's depth and depth-mean outward
  //                velocity beside the opening, measured each step (issue 13; needs gravity
  //                and an opening along g).
  enum class PressureCondition { constant, hydrostatic, bernoulli, radiative, characteristic };
  PressureCondition condition = PressureCondition::constant;
  double pressure = 0.0;  // constant: p on the opening; radiative: the initial p_s
  double level = 0.0;     // hydrostatic, radiative (optional): the free-surface elevation along -g, m
  bool radiative_about_level = false;  // radiative: level given, eq. (24) on p - rho |g| (level - z)
  double celerity = 0.0;  // radiative: C of eq. (23), m/s
  double downstream_depth = 0.0;  // characteristic: still water beyond the opening, m (0: dry)

  // log_law (eqs 38-39, log_law_inlet.hpp): u(z) of eq. (38) along the inward normal for
  // 0 < z <= depth (z measured up from the opening's lowest point, along -g), dry above; speed is
  // the depth mean U of eq. (39) (a time table: its last value, the table scaling the profile), u_*
  // solves eq. (39) for U and depth. The log law's constants and the viscosity are the scene's
  // ([turbulence] or Table 1's defaults, fluid_properties.nu), copied here by the scene reader.
  double log_law_kappa = 0.41, log_law_c_r = 5.2, log_law_c_mu = 0.09, log_law_nu = 1e-6;
  double mean_speed() const { return speed_table.empty() ? speed : speed_table.back().y(); }

  double speed_at(double t) const {
    if (speed_table.empty()) return speed;
    if (t <= speed_table.front().x()) return speed_table.front().y();
    for (std::size_t i = 1; i < speed_table.size(); ++i) {
      const Vec2& a = speed_table[i - 1];
      const Vec2& b = speed_table[i];
      if (t <= b.x()) return a.y() + (b.y() - a.y()) * (t - a.x()) / (b.x() - a.x());
    }
    return speed_table.back().y();
  }
};

// The temperature condition of a boundary (scenes with [temperature]; temperature_2d.hpp):
// a wall with `temperature` is Dirichlet, one with `heat_flux` Neumann, one with neither adiabatic
// (zero flux); a velocity opening imposes `temperature` on what enters (default: the initial
// temperature); a pressure opening has zero gradient.
struct ThermalBoundarySpec {
  std::optional<double> temperature;  // K
  std::optional<double> heat_flux;    // K m/s: the heat flux into the fluid over rho c_p
};

struct PolylineSpec {
  std::string name;
  std::vector<Vec2> points;
  bool closed = false;
  BoundaryKind kind = BoundaryKind::wall;
  bool refine = true;   // split each edge into round(L / dr) segments; else edges are segments
  OpeningSpec opening;  // for kind velocity or pressure
  // A wall's velocity (m/s): a fixed shape sliding along itself (a lid, a plate), so tangential to
  // every edge (the scene reader refuses a normal component). It enters the no-slip terms: the
  // vertex velocities and the wall shear (u_a - u_wall) / dr_as of eqs (20), (21).
  Vec2 wall_velocity = Vec2::Zero();
  ThermalBoundarySpec thermal;
};

}  // namespace sluice
