// A flow scene's physics and numerics of the time loop, as the scene gives them: fluid, time-step
// rule, pressure solution, shifting, output, probes, initial state and physical bounds. The
// projection step (physics/) runs with these; io/scene reads them.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "linear_solver_options.hpp"
#include "vec.hpp"

namespace sluice {

struct FluidProperties {
  double rho = 1000.0;  // kg/m^3
  double nu = 1e-6;     // m^2/s
  Vec2 gravity = Vec2(0.0, -9.81);
};

// The viscous part of the prediction: explicit (forward Euler, v~ = v + dt (nu L{v} + f), the
// seed's), or implicit (backward Euler, (I - dt nu L) v~ = v + dt f, physics/implicit_viscous_2d.hpp),
// which drops the viscous limit of dt (the CFL and force limits stay).
enum class ViscousStep { explicit_step, implicit_step };

// Time-step rule (Violeau & Leroy 2015): dt = min(cfl h / |u|max, viscous h^2 / nu,
// force sqrt(h / |g|), dt_max); the viscous term only with the explicit viscous step.
struct TimeStepping {
  double end_time = 0.0;
  double cfl = 0.2;
  double viscous = 0.125;
  double force = 0.25;
  double dt_max = std::numeric_limits<double>::infinity();
  ViscousStep viscous_step = ViscousStep::explicit_step;
};

// The pressure gradient of the correction step. The seed paper uses G+ (eq. 5, antisymmetric and
// skew-adjoint to D). G+ carries 2 p_a d_a / gamma_a with d_a the concentration deficit (see
// usaw_operators.hpp): the lattice's mismatch next to walls (up to 30 % of grad gamma at h/dr = 2)
// and, at a free surface, half the kernel; still water then does not stay still
// (verification/hydrostatic_tank/README.md). G- (eq. 9) drops the p_a term but keeps the
// first-moment error; G- renormalised by its first moment is exact for linear fields, so the
// hydrostatic state is an equilibrium of the discrete scheme. It is the default; G+ and G- stay
// selectable.
enum class PressureGradient { plus, minus, renormalised };

struct PressureOptions {
  LinearSolverOptions solver;
  PressureGradient gradient = PressureGradient::renormalised;
  // The position divergence below which p = 0 (2-D: 2 in the bulk).
  double free_surface_threshold = 1.5;
  // Adds -2 G{p^n}_a . d_a / gamma_a to the Laplacian of eq. (27), with the pressure gradient of
  // the previous step: the PPE is then exact for linear pressure fields next to walls and free
  // surfaces.
  bool consistent_laplacian = true;
  // Velocity openings: the inflow through the Neumann condition of the projection (see
  // ProjectionStep2D::predict_velocity); false is the seed's (dp/dn)_s = 0 with v~_v = u_v
  // (eq. 19).
  bool inflow_neumann = true;
  // A vertex particle whose fluid concentration sum_{b free} V_b w_ab / gamma_a is below this is
  // dry: it and the segments between two dry vertices leave the sums for the step (the wall above a
  // free surface is not a boundary of the fluid). 0 keeps every vertex.
  double dry_vertex_concentration = 0.75;
  bool warm_start = true;
};

// What shifting does within the kernel support of the free surface, where grad C is dominated by
// the missing fluid above it: keep only the part tangent to the surface (Lind et al. 2012), shift
// none of those particles, or shift the surface's neighbours fully and the surface not at all.
enum class ShiftingSurface { tangential, frozen, neighbours_full };

// Fickian particle shifting (Lind et al. 2012): dr = -A h |v| dt grad C.
struct ShiftingOptions {
  double coefficient = 2.0;  // A; 0 switches shifting off
  ShiftingSurface surface = ShiftingSurface::tangential;
};

// Where the velocity filter (velocity_filter.hpp) acts: on the pairs of the free-surface layer
// (a flagged particle and its free neighbours) or on every pair of free particles.
enum class VelocityFilterRegion { surface_layer, everywhere };

// The velocity filter of stage 5b, a scene option that stabilises free surfaces at low viscosity
// (issue 10; verification/hydrostatic_tank/README.md): u_a += eps sum_b phi_ab V_b w_ab (u_b - u_a).
struct VelocityFilterOptions {
  double coefficient = 0.0;  // eps per step; 0 switches it off
  VelocityFilterRegion region = VelocityFilterRegion::surface_layer;
};

struct OutputOptions {
  double interval = 0.1;          // snapshots, probes
  bool probe_every_step = false;  // probes after every step too: time averages of noisy fields
  // > 0: a checkpoint every checkpoint_interval of simulated time (steps land on those times);
  // 0: at the first output time after every checkpoint_wall_time seconds of wall time. Either
  // way one at the end and one on SIGINT / SIGTERM.
  double checkpoint_interval = 0.0;
  double checkpoint_wall_time = 60.0;
  std::vector<std::string> fields = {"velocity", "pressure", "gamma", "kind", "free_surface"};
  int sort_interval = 20;  // steps between re-sorting particles by cell
};

struct ProbeSpec {
  enum class Kind { point, line, section, elevation };
  std::string name;
  Kind kind = Kind::point;
  Vec2 from = Vec2::Zero(), to = Vec2::Zero();  // point: from only
  int n_points = 21;                            // line
  std::string field = "pressure";               // point/line: pressure or velocity
  std::vector<double> x;                        // elevation: the gauges' positions, m
};

struct InitialState {
  Vec2 velocity = Vec2::Zero();
  std::optional<double> hydrostatic_level;  // p = rho |g| (level - y) when given
};

// Bounds that the physics of a scene sets, so that particles beyond them are counted as stray in
// diagnostics.csv (a dam break: no particle faster than sqrt(2 g H), none above the column's top).
struct PhysicalBounds {
  std::optional<double> speed;      // m/s
  std::optional<double> elevation;  // m, along -g from the origin
};

// Temperature (the [temperature] table; its presence switches it on): dT/dt = kappa lap T - G . u
// (eq. 1, last line, with the mean gradient G of a periodic problem: T - G . x is what the
// particles carry) and the Boussinesq body force g (1 - beta (T - T_ref)) of eq. (1), fourth line.
struct TemperatureSpec {
  double diffusivity = 0.0;  // kappa, m^2/s
  double initial = 0.0;      // K, on every free particle at t = 0
  double reference = 0.0;    // T_0 of eq. (1), K
  double expansion = 0.0;    // beta, 1/K
  Vec2 mean_gradient = Vec2::Zero();  // G, K/m
};

// k-epsilon turbulence (the [turbulence] table with model = "k-epsilon"; its presence switches it
// on): eqs (1)-(4) and (13) with the constants of Table 1 and the log-law wall function
// (k_epsilon_2d.hpp). The optional start is eq. (38) with y the distance to the nearest wall.
struct TurbulenceSpec {
  double c_mu = 0.09, c_eps1 = 1.44, c_eps2 = 1.92, sigma_k = 1.0, sigma_eps = 1.3;  // Table 1
  double kappa = 0.41, c_r = 5.2;  // the log law of eq. (38)
  double initial_k = 1e-10, initial_epsilon = 1e-10;  // uniform start (m^2/s^2, m^2/s^3)
  std::optional<double> log_law_u_star;  // m/s: start from eq. (38) with this u_* ...
  double log_law_depth = 0.0;            // ... and this depth d (m)
  double k_min = 1e-12, epsilon_min = 1e-12;  // floors (the sinks divide by k)
};

struct FlowSpec {
  FluidProperties fluid;
  std::optional<TemperatureSpec> temperature;  // none: no T array, no cost
  std::optional<TurbulenceSpec> turbulence;    // none: no k, epsilon arrays, no cost
  PhysicalBounds bounds;
  TimeStepping time;
  PressureOptions pressure;
  ShiftingOptions shifting;
  VelocityFilterOptions velocity_filter;
  OutputOptions output;
  InitialState initial;
  std::vector<ProbeSpec> probes;
};

}  // namespace sluice
