// The scene key table; see scene_keys.hpp. A key added to the reader is added here, in the order
// a scene file lists it, or the reader throws std::logic_error the first time it asks for it.
#include "scene_keys.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace sluice {
namespace {

constexpr SceneKey kKeys[] = {
    {"title", "string", "\"\"", "", "", "free text, written to the summary"},
    {"dimension", "integer", "2", "2", "1", "space dimension (only 2 so far)"},
    {"numerics", "table", "required", "", "", "the discretisation"},
    {"numerics.dr", "number", "required", "> 0", "m", "particle spacing"},
    {"numerics.h_over_dr", "number", "2.0", "[1, 8]", "1", "smoothing length h over dr"},
    {"lattice", "table", "{}", "", "", "the lattice the fluid regions are filled on"},
    {"lattice.origin", "point", "none", "", "m",
     "a lattice point; default: the lower-left corner of the fluid regions' box"},
    {"lattice.perturbation", "number", "0.0", "[0, 0.25]", "dr",
     "random displacement of the lattice points, as a fraction of dr"},
    {"lattice.seed", "integer", "1", ">= 0", "1", "seed of the perturbation"},
    {"boundary", "array of tables", "required", ">= 1 entry", "",
     "boundary polylines; fluid to the left of the point order (outer wall counter-clockwise, "
     "obstacle clockwise)"},
    {"boundary[].name", "string", "required", "no commas, quotes or control characters", "",
     "names the boundary in messages and mass_ledger.csv"},
    {"boundary[].kind", "string", "\"wall\"", "wall, velocity, pressure", "",
     "a wall, or an opening with a prescribed velocity (inlet) or pressure (outlet)"},
    {"boundary[].profile", "string", "\"uniform\"", "uniform, parabolic, solitary, log_law", "",
     "velocity opening: the profile of the inflow velocity (solitary: eqs 32-33; log_law: eq. 38 with u_* from eq. 39, and k, epsilon with [turbulence])"},
    {"boundary[].speed", "number or [[t, speed], ...]", "required", "finite; times increasing",
     "m/s",
     "velocity opening (uniform, parabolic, log_law): inward normal speed or its mean (log_law: U of eq. 39), or a time table"},
    {"boundary[].amplitude", "number", "required", "> 0, < depth", "m",
     "velocity opening, profile = solitary: wave amplitude"},
    {"boundary[].depth", "number", "required", "> 0", "m",
     "velocity opening, profile = solitary: still-water depth; log_law: the depth d of eqs 38-39, wet below"},
    {"boundary[].condition", "string", "\"constant\"",
     "constant, hydrostatic, bernoulli, radiative, characteristic", "",
     "pressure opening: the prescribed pressure (bernoulli: -rho v^2 / 2; radiative: Orlanski; "
     "characteristic: hydrostatic below the shallow-water critical depth, issue 13)"},
    {"boundary[].pressure", "number", "0.0", "finite", "Pa",
     "pressure opening, condition = constant: the pressure; radiative: the initial pressure"},
    {"boundary[].level", "number", "required (hydrostatic); none (radiative)", "finite", "m",
     "pressure opening, condition = hydrostatic: free-surface elevation along -g; radiative: the "
     "still water's, Orlanski then acts on the pressure relative to its hydrostatic field (issue 11)"},
    {"boundary[].celerity", "number", "required", "> 0", "m/s",
     "pressure opening, condition = radiative: celerity C of eq. (23)"},
    {"boundary[].downstream_depth", "number", "0.0", ">= 0", "m",
     "pressure opening, condition = characteristic: still water beyond the opening (a flume that "
     "goes on; its invariant -2 sqrt(g d) comes in); 0: a free overfall or a dry bed (critical)"},
    {"boundary[].velocity", "point", "[0.0, 0.0]", "finite; along every edge", "m/s",
     "wall: the velocity of a wall sliding along itself (a lid, a plate), in the no-slip terms"},
    {"boundary[].temperature", "number", "none", "finite; not on a pressure opening", "K",
     "with [temperature]: a wall's imposed temperature (Dirichlet), a velocity opening's inflow "
     "temperature (default temperature.initial)"},
    {"boundary[].heat_flux", "number", "none", "finite; walls only, not with temperature", "K m/s",
     "with [temperature]: heat flux into the fluid over rho c_p (Neumann); a wall with neither is "
     "adiabatic"},
    {"boundary[].refine", "boolean", "true", "", "",
     "split segments to about dr; false: segments must be at most 1.5 dr"},
    {"boundary[].shape", "string", "\"polyline\"", "polyline, box", "", "how the points are given"},
    {"boundary[].min", "point", "required", "", "m", "shape = box: lower-left corner"},
    {"boundary[].max", "point", "required", "> min", "m", "shape = box: upper-right corner"},
    {"boundary[].points", "array of points", "required", "", "m", "shape = polyline: the points"},
    {"boundary[].closed", "boolean", "false", "", "",
     "shape = polyline: joins the last point to the first"},
    {"fluid", "array of tables", "required", ">= 1 entry", "",
     "regions filled with free particles on the lattice"},
    {"fluid[].name", "string", "required", "", "", "names the region in messages"},
    {"fluid[].box", "table", "none", "exactly one of box, polygon", "", "a rectangular region"},
    {"fluid[].box.min", "point", "required", "", "m", "lower-left corner"},
    {"fluid[].box.max", "point", "required", "> min", "m", "upper-right corner"},
    {"fluid[].polygon", "array of points", "none", ">= 3 points; exactly one of box, polygon", "m",
     "a polygonal region"},
    {"periodic", "table", "none", "", "", "periodic directions"},
    {"periodic.x", "point", "none", "x_max > x_min; holds the boundaries", "m",
     "[x_min, x_max]: periodic in x"},
    {"operator_check", "table", "none", "", "", "manufactured field of `sluice operators`"},
    {"operator_check.field", "string", "required", "linear, quadratic, sin_cos", "",
     "the manufactured field"},
    {"operator_check.gradient", "point", "required", "", "1/m", "linear: the gradient"},
    {"operator_check.constant", "number", "0.0", "finite", "1", "linear: the constant"},
    {"operator_check.cxx", "number", "0.0", "finite", "1/m^2", "quadratic: coefficient of x^2"},
    {"operator_check.cxy", "number", "0.0", "finite", "1/m^2", "quadratic: coefficient of x y"},
    {"operator_check.cyy", "number", "0.0", "finite", "1/m^2", "quadratic: coefficient of y^2"},
    {"operator_check.cx", "number", "0.0", "finite", "1/m", "quadratic: coefficient of x"},
    {"operator_check.cy", "number", "0.0", "finite", "1/m", "quadratic: coefficient of y"},
    {"operator_check.c0", "number", "0.0", "finite", "1", "quadratic: the constant"},
    {"operator_check.wavenumber", "point", "required", "", "1/m", "sin_cos: wavenumbers in x, y"},
    {"operator_check.phase", "point", "[0.0, 0.0]", "", "1", "sin_cos: phases in x, y (radians)"},
    {"time", "table", "none", "", "", "makes the scene a flow scene, run by `sluice run`"},
    {"time.end", "number", "required", "> 0", "s", "end time"},
    {"time.cfl", "number", "0.2", "(0, 1]", "1", "dt <= cfl h / |u|"},
    {"time.viscous", "number", "0.125", "> 0", "1", "dt <= viscous h^2 / max(nu, kappa)"},
    {"time.force", "number", "0.25", "> 0", "1", "dt <= force sqrt(h / |g|)"},
    {"time.dt_max", "number", "none", "> 0", "s", "dt <= dt_max"},
    {"time.viscous_step", "string", "\"explicit\"", "explicit, implicit", "",
     "the viscous term: explicit, or implicit (backward Euler, a linear solve per component; no viscous limit on dt)"},
    {"fluid_properties", "table", "required", "", "", "fluid and body force (flow scenes)"},
    {"fluid_properties.rho", "number", "1000.0", "> 0", "kg/m^3", "density"},
    {"fluid_properties.nu", "number", "required", "> 0", "m^2/s", "kinematic viscosity"},
    {"fluid_properties.gravity", "point", "[0.0, -9.81]", "", "m/s^2", "body force per unit mass"},
    {"temperature", "table", "none", "", "",
     "switches temperature on: dT/dt = kappa lap T - G . u, Boussinesq buoyancy (eq. 1)"},
    {"temperature.diffusivity", "number", "required", "> 0", "m^2/s", "thermal diffusivity kappa"},
    {"temperature.initial", "number", "0.0", "finite", "K", "initial temperature of the fluid"},
    {"temperature.reference", "number", "temperature.initial", "finite", "K",
     "T_0 of the Boussinesq force g (1 - beta (T - T_0))"},
    {"temperature.expansion", "number", "0.0", "finite", "1/K", "thermal expansion coefficient beta"},
    {"temperature.mean_gradient", "point", "[0.0, 0.0]", "finite", "K/m",
     "G: the particles carry T - G . x, periodic where the flow is (adds -G . u to dT/dt)"},
    {"turbulence", "table", "none", "", "",
     "switches k-epsilon on (eqs 1-4, 13): nu_T = C_mu k^2 / eps, log-law wall function"},
    {"turbulence.model", "string", "required", "k-epsilon", "", "the turbulence model"},
    {"turbulence.c_mu", "number", "0.09", "> 0", "1", "C_mu (Table 1)"},
    {"turbulence.c_eps1", "number", "1.44", "> 0", "1", "C_eps1 (Table 1)"},
    {"turbulence.c_eps2", "number", "1.92", "> 0", "1", "C_eps2 (Table 1)"},
    {"turbulence.sigma_k", "number", "1.0", "> 0", "1", "sigma_k (Table 1)"},
    {"turbulence.sigma_eps", "number", "1.3", "> 0", "1", "sigma_eps (Table 1)"},
    {"turbulence.kappa", "number", "0.41", "> 0", "1", "von Karman constant of the log law (eq. 38)"},
    {"turbulence.c_r", "number", "5.2", "finite", "1", "additive constant C_r of the log law (eq. 38)"},
    {"turbulence.k_min", "number", "1e-12", "> 0", "m^2/s^2", "floor of k"},
    {"turbulence.epsilon_min", "number", "1e-12", "> 0", "m^2/s^3", "floor of epsilon"},
    {"turbulence.initial_k", "number", "1e-10", "> 0", "m^2/s^2", "k of the fluid at t = 0"},
    {"turbulence.initial_epsilon", "number", "1e-10", "> 0", "m^2/s^3", "epsilon of the fluid at t = 0"},
    {"turbulence.log_law_u_star", "number", "none", "> 0", "m/s",
     "start from eq. (38) instead: u along x, k, eps with this u_*, y the distance to the nearest wall"},
    {"turbulence.log_law_depth", "number", "required with log_law_u_star", "> 0", "m",
     "d of eq. (38) (its factor 1 - y/d held at 0.1 or above)"},
    {"pressure", "table", "{}", "", "", "the pressure Poisson equation and the correction step"},
    {"pressure.solver", "string", "\"bicgstab\"", "bicgstab, direct", "",
     "linear solver of the PPE"},
    {"pressure.preconditioner", "string", "\"auto\"", "jacobi, ilut, boomeramg, auto", "",
     "preconditioner of bicgstab (auto: Jacobi below amg_min_rows rows, BoomerAMG from there)"},
    {"pressure.tolerance", "number", "1e-08", "(0, 1)", "1", "relative residual of the PPE"},
    {"pressure.amg_setup_reuse", "integer", "10", "[1, 1000000]", "1",
     "solves on one BoomerAMG setup before it is rebuilt (1: every solve)"},
    {"pressure.amg_refresh_ratio", "number", "2.0", ">= 1", "1",
     "BoomerAMG setup rebuilt when a solve takes this many times the iterations of its first "
     "solve"},
    {"pressure.amg_min_rows", "integer", "30000", "[1, 2000000000]", "1",
     "auto: the smallest PPE solved with BoomerAMG (Jacobi below)"},
    {"pressure.max_iterations", "integer", "5000", "[1, 1000000000]", "1",
     "iterations before the PPE counts as not converged"},
    {"pressure.gradient", "string", "\"G-renormalised\"", "G-renormalised, G-, G+", "",
     "pressure gradient of the correction step (G+ is the paper's eq. 5)"},
    {"pressure.consistent_laplacian", "boolean", "true", "", "",
     "the Laplacian exact for linear fields next to walls and the free surface"},
    {"pressure.inflow_neumann", "boolean", "true", "", "",
     "Neumann condition at velocity openings"},
    {"pressure.dry_vertex_concentration", "number", "0.75", "[0, 1)", "1",
     "opening vertices below this concentration are dry (p = 0)"},
    {"pressure.free_surface_threshold", "number", "1.5", "(0, 2)", "1",
     "position divergence below which a particle is at the free surface"},
    {"pressure.warm_start", "boolean", "true", "", "", "start the PPE from the previous pressure"},
    {"shifting", "table", "{}", "", "", "Fickian particle shifting"},
    {"shifting.coefficient", "number", "2.0", ">= 0", "1",
     "shifting coefficient; 0 switches it off"},
    {"shifting.surface", "string", "\"tangential\"", "tangential, frozen, neighbours_full", "",
     "near the free surface: the tangential part only, none, or the full shift"},
    {"velocity_filter", "table", "{}", "", "",
     "velocity filter after the correction, u_a += eps sum_b phi_ab V_b w_ab (u_b - u_a) (stabilises free surfaces at low viscosity)"},
    {"velocity_filter.coefficient", "number", "0.0", "[0, 0.5]", "1",
     "eps per step; 0 switches it off (effective viscosity about 0.139 eps h^2 / dt)"},
    {"velocity_filter.region", "string", "\"surface_layer\"", "surface_layer, everywhere", "",
     "the free-surface particles and their free neighbours, or every free particle"},
    {"output", "table", "{}", "", "", "what a run writes and when"},
    {"output.interval", "number", "time.end / 10", "> 0", "s", "simulated time between snapshots"},
    {"output.checkpoint_interval", "number", "0.0", ">= 0", "s",
     "simulated time between checkpoints; 0: by wall time"},
    {"output.checkpoint_wall_time", "number", "60.0", ">= 0", "s",
     "with checkpoint_interval = 0: a checkpoint at the first output after this wall time"},
    {"output.probe_every_step", "boolean", "false", "", "",
     "probes after every step, not only at outputs"},
    {"output.fields", "array of strings",
     "[\"velocity\", \"pressure\", \"gamma\", \"kind\", \"free_surface\"]",
     "velocity, pressure, gamma, kind, free_surface, volume", "",
     "snapshot fields besides position and id (and temperature, k, epsilon, always when on)"},
    {"output.sort_interval", "integer", "20", "[1, 1000000000]", "1",
     "steps between re-sorting the particles by cell"},
    {"initial", "table", "{}", "", "", "the initial state"},
    {"initial.velocity", "point", "[0.0, 0.0]", "", "m/s",
     "initial velocity of the free particles"},
    {"initial.hydrostatic_level", "number", "none", "finite", "m",
     "hydrostatic initial pressure below this elevation"},
    {"physical_bounds", "table", "{}", "", "",
     "bounds the physics sets, for counting stray particles"},
    {"physical_bounds.speed", "number", "none", "> 0", "m/s",
     "free particles faster than this are stray"},
    {"physical_bounds.elevation", "number", "none", "finite; needs gravity", "m",
     "free particles above this elevation (along -g) are stray"},
    {"probe", "array of tables", "none", "", "", "probes, each writing probes/<name>.csv"},
    {"probe[].name", "string", "required", "a plain file name, unique", "",
     "the probe's file name"},
    {"probe[].kind", "string", "\"point\"", "point, line, section, elevation", "",
     "a point, points along a line, the discharge through a section, or surface-elevation gauges"},
    {"probe[].field", "string", "\"pressure\"", "pressure, velocity; not with elevation", "",
     "the field probed"},
    {"probe[].at", "point", "required", "inside the boundaries' box", "m", "kind = point: where"},
    {"probe[].from", "point", "required", "inside the boundaries' box", "m",
     "line, section: first end"},
    {"probe[].to", "point", "required", "inside the boundaries' box, != from", "m",
     "line, section: second end"},
    {"probe[].n_points", "integer", "21", "[2, 100000]", "1", "line, section: points along it"},
    {"probe[].x", "array of numbers", "required", "1 to 100000, inside the boundaries' box", "m",
     "elevation: the gauges' x; each writes the free surface's y over it (kernel-weighted: C = "
     "1/2, "
     "less dr/2)"},
};

std::string json_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string markdown_cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::span<const SceneKey> scene_keys() { return kKeys; }

std::string scene_key_pattern(std::string_view path) {
  std::string out;
  std::size_t start = 0;
  while (start <= path.size()) {
    const auto dot = path.find('.', start);
    const std::string_view part =
        path.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start);
    const bool index = !part.empty() && std::all_of(part.begin(), part.end(), [](char c) {
      return std::isdigit(static_cast<unsigned char>(c));
    });
    if (index && !out.empty()) {
      out += "[]";
    } else {
      if (!out.empty()) out += '.';
      out += part;
    }
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return out;
}

std::optional<SceneKey> find_scene_key(std::string_view pattern) {
  for (const auto& key : kKeys) {
    if (key.pattern == pattern) return key;
  }
  return std::nullopt;
}

std::string scene_keys_markdown() {
  std::ostringstream out;
  out << "| key | type | default | range | unit | meaning |\n"
      << "|---|---|---|---|---|---|\n";
  for (const auto& k : kKeys) {
    out << "| `" << k.pattern << "` | " << markdown_cell(k.type) << " | "
        << markdown_cell(k.default_value) << " | " << markdown_cell(k.range) << " | "
        << markdown_cell(k.unit) << " | " << markdown_cell(k.meaning) << " |\n";
  }
  return out.str();
}

std::string scene_keys_json() {
  std::ostringstream out;
  out << "[\n";
  for (std::size_t i = 0; i < std::size(kKeys); ++i) {
    const auto& k = kKeys[i];
    out << "  {\"key\": " << json_string(k.pattern) << ", \"type\": " << json_string(k.type)
        << ", \"default\": " << json_string(k.default_value)
        << ", \"range\": " << json_string(k.range) << ", \"unit\": " << json_string(k.unit)
        << ", \"meaning\": " << json_string(k.meaning) << "}"
        << (i + 1 < std::size(kKeys) ? "," : "") << "\n";
  }
  out << "]\n";
  return out.str();
}

}  // namespace sluice
