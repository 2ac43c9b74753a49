// The projection step; see projection_step_2d.hpp for the stages and the equations.
#include "projection_step_2d.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "format.hpp"
#include "input_error.hpp"
#include "neighbour_list.hpp"
#include "ppe_assembly_2d.hpp"
#include "usaw_operators.hpp"
#include "velocity_filter.hpp"
#include "viscous_term_2d.hpp"

namespace sluice {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The wall time of the stages between two laps, for StageSeconds.
class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - start_).count();
    start_ = now;
    return seconds;
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

bool is_free(const Particles<2>& p, std::size_t a) { return p.kind[a] == ParticleKind::free; }

}  // namespace

ProjectionStep2D::ProjectionStep2D(UsawDiscretisation2D& disc, const FlowSpec& flow, double dr,
                                   std::vector<ThermalBoundarySpec> thermal)
    : disc_(disc),
      flow_(flow),
      dr_(dr),
      linear_solver_(make_linear_solver(flow.pressure.solver)),
      open_(disc, flow.fluid.rho, flow.fluid.gravity, dr) {
  for (const Vec2& u : disc_.mesh.segment_wall_velocity)
    any_moving_wall_ = any_moving_wall_ || u != Vec2::Zero();
  if (flow.temperature) temperature_.emplace(disc, *flow.temperature, std::move(thermal), dr);
  if (flow.turbulence) turbulence_.emplace(disc, *flow.turbulence, flow.fluid, dr);
  if (flow.time.viscous_step == ViscousStep::implicit_step) {
    viscous_solver_ = make_linear_solver(implicit_viscous_solver_options());
  }
}

double ProjectionStep2D::allowed_dt() const {
  const auto& p = disc_.particles;
  const double h = disc_.kernel.h();
  double u_max = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) u_max = std::max(u_max, p.velocity[a].norm());
  const auto& t = flow_.time;
  // the explicit diffusion of momentum (not with the implicit viscous step) and, with
  // temperature, of heat
  const double momentum_diffusivity = viscous_solver_ ? 0.0 : flow_.fluid.nu;
  double diffusivity = temperature_ ? std::max(momentum_diffusivity, flow_.temperature->diffusivity) : momentum_diffusivity;
  // with k-epsilon, the eddy viscosity too (nu + nu_T; nu_T / sigma_k <= nu_T with Table 1)
  if (turbulence_ && p.has_turbulence) diffusivity = std::max(diffusivity, flow_.fluid.nu + turbulence_->max_eddy_viscosity());
  double dt = diffusivity > 0.0 ? std::min(t.dt_max, t.viscous * h * h / diffusivity) : t.dt_max;
  if (u_max > 0.0) dt = std::min(dt, t.cfl * h / u_max);
  const double g = flow_.fluid.gravity.norm();
  if (g > 0.0) dt = std::min(dt, t.force * std::sqrt(h / g));
  return dt;
}

// Wet, the free particles fill what the vertex particles leave of gamma_a around vertex particle
// a: c_free / (gamma_a - c_vertex) is 1, with c_vertex from the vertices' wet (lattice) volumes.
double ProjectionStep2D::wetness(std::size_t a) const {
  const auto& p = disc_.particles;
  const auto view = disc_.view();
  double c_free = 0.0, c_vertex = disc_.mesh.vertex_volume[static_cast<std::size_t>(p.vertex_id[a])] * disc_.kernel.w(0.0);
  for (const int b : disc_.particle_pairs.of(a)) {
    const double w = disc_.kernel.w(view.r_ab(a, static_cast<std::size_t>(b)).norm());
    if (is_free(p, static_cast<std::size_t>(b))) {
      c_free += p.volume[b] * w;
    } else {
      c_vertex += disc_.mesh.vertex_volume[static_cast<std::size_t>(p.vertex_id[b])] * w;
    }
  }
  return c_free / std::max(p.gamma[a] - c_vertex, 1e-12 * p.gamma[a]);
}

// Stage 1b: dry vertex particles (fluid concentration below the scene's threshold) get V = 0 and
// the segments between two dry vertices drop out (grad gamma_as = 0) until the next refresh. The
// wall above a free surface is otherwise part of every operator near it, with p = 0 on its dry
// vertices where a linear pressure field would be negative, and pushes the corner particles off.
// A dry open vertex keeps its volume, which is its mass (the ledger's), and is told it is dry.
void ProjectionStep2D::mark_dry_vertices() {
  const double threshold = flow_.pressure.dry_vertex_concentration;
  if (threshold <= 0.0) return;
  auto& p = disc_.particles;
  const auto& mesh = disc_.mesh;
  std::vector<char> dry(mesh.n_vertices(), 0);
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (is_free(p, a)) continue;
    const auto v = static_cast<std::size_t>(p.vertex_id[a]);
    dry[v] = wetness(a) < threshold;
    if (!open_.is_open_vertex(a)) p.volume[a] = dry[v] ? 0.0 : mesh.vertex_volume[v];
  }
  for (std::size_t a = 0; a < p.size(); ++a) {
    const auto segments = disc_.segment_pairs.of(a);
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const auto [v0, v1] = mesh.segment_vertices[segments[k]];
      if (dry[static_cast<std::size_t>(v0)] && dry[static_cast<std::size_t>(v1)]) {
        disc_.grad_gamma[disc_.segment_pairs.offset[a] + k] = Vec2::Zero();
      }
    }
  }
  if (open_.any()) open_.set_dry(std::move(dry));
}

// At the start an open vertex holds the fluid of its lattice cell only where there is fluid: a
// vertex above the initial free surface (the cut dam-break's outlet) would otherwise add mass that
// is not there to the ledger and give it out as outflow.
void ProjectionStep2D::empty_dry_open_vertices() {
  const double threshold = flow_.pressure.dry_vertex_concentration;
  if (threshold <= 0.0) return;
  auto& p = disc_.particles;
  std::vector<std::size_t> dry;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (open_.is_open_vertex(a) && wetness(a) < threshold) dry.push_back(a);
  }
  for (const auto a : dry) p.volume[a] = 0.0;
}

std::vector<double> ProjectionStep2D::segment_pressures() const {
  const auto& mesh = disc_.mesh;
  const auto& p = disc_.particles;
  std::vector<double> p_s(mesh.n_segments());
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    const auto [v0, v1] = mesh.segment_vertices[s];
    p_s[s] = 0.5 * (p.pressure[disc_.particle_of_vertex[v0]] + p.pressure[disc_.particle_of_vertex[v1]]);
  }
  return p_s;
}

Vec2 ProjectionStep2D::pressure_gradient(PressureGradient kind, std::span<const double> p_s, std::size_t a) const {
  const auto& p = disc_.particles;
  const auto view = disc_.view();
  switch (kind) {
    case PressureGradient::plus:
      return gradient_plus<2, double>(view, p.pressure, p_s, a);
    case PressureGradient::minus:
      return gradient_minus<2, double>(view, p.pressure, p_s, a);
    case PressureGradient::renormalised:
      break;
  }
  return inverse_moment_[a] * gradient_minus<2, double>(view, p.pressure, p_s, a);
}

// M_a^-1 of the renormalised gradient, once per step for the positions of the step: the PPE's
// G{p^n} and the correction's G{p^n+1} share it. Only where the scene uses that gradient.
void ProjectionStep2D::invert_gradient_moments() {
  const bool renormalised = flow_.pressure.gradient == PressureGradient::renormalised || flow_.pressure.consistent_laplacian;
  if (!renormalised) return;
  const auto& p = disc_.particles;
  const auto view = disc_.view();
  inverse_moment_.resize(p.size());
  const auto n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    const auto r_as = [&](int s) { return disc_.periodicity.min_image(p.position[a] - disc_.mesh.segment_midpoint(static_cast<std::size_t>(s))); };
    inverse_moment_[a] = inverse_gradient_moment<2>(view, r_as, a);
  }
}

// Stage 2: v~ = v + dt (nu L{u} + g) on free particles (eq. 13, third line, B = nu constant);
// the wall term uses (du/dn)_as = (u_a - u_s) / dr_as with dr_as = max(r_as . n_s, dr) (eq. 21),
// u_s the wall's velocity (viscous_term_2d.hpp).
// The budget's viscous and body-force work; energy.kinetic follows E_k through the velocity
// stages (E_k^n on entry here, E_k^{n+1} after the last).
void ProjectionStep2D::predict_velocity(double dt, std::int64_t step, StepReport& report) {
  auto& p = disc_.particles;
  EnergyBudget& energy = report.energy;
  energy.kinetic = kinetic_energy<2>(p, p.velocity, flow_.fluid.rho);
  predict_free_and_vertex_velocities(dt, step, report);
  energy.work_viscous = kinetic_energy_change<2>(p, p.velocity, viscous_increment_, flow_.fluid.rho);
  const double predicted = kinetic_energy<2>(p, predicted_, flow_.fluid.rho);
  energy.work_body_force = predicted - (energy.kinetic + energy.work_viscous);
  energy.kinetic = predicted;
}

// dt g, or with temperature Boussinesq's dt g (1 - beta (T_a^n - T_0)) (eq. 1, fourth line).
Vec2 ProjectionStep2D::body_force_increment(double dt, std::size_t a) const {
  const Vec2& g = flow_.fluid.gravity;
  return temperature_ ? Vec2(dt * temperature_->buoyancy_factor(a) * g) : Vec2(dt * g);
}

// The implicit viscous step: predicted_ holds v^n + dt f on the free particles on entry, and
// v~ = (I - dt nu L)^-1 (v^n + dt f) on exit, warm-started from v^n (implicit_viscous_2d.hpp);
// viscous_increment_ = v~ - (v^n + dt f) for the energy budget.
void ProjectionStep2D::solve_viscous_implicitly(double dt, std::int64_t step, StepReport& report) {
  const auto& p = disc_.particles;
  assemble_implicit_viscous_2d(disc_, p.velocity, predicted_, flow_.fluid.nu, dt, dr_, viscous_system_);
  viscous_solution_.assign(p.velocity.begin(), p.velocity.end());
  report.viscous = solve_implicit_viscous_2d(*viscous_solver_, viscous_system_, viscous_solution_);
  if (!report.viscous.converged) {
    throw RunFailure("implicit viscous solve failed at step " + std::to_string(step) + ": " + report.viscous.message);
  }
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (!is_free(p, a)) continue;
    viscous_increment_[a] = viscous_solution_[a] - predicted_[a];
    predicted_[a] = viscous_solution_[a];
  }
}

void ProjectionStep2D::predict_free_and_vertex_velocities(double dt, std::int64_t step, StepReport& report) {
  auto& p = disc_.particles;
  const auto view = disc_.view();
  const double nu = flow_.fluid.nu;
  predicted_.resize(p.size());
  viscous_increment_.assign(p.size(), Vec2::Zero());
  const auto n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    if (!is_free(p, a)) {
      // A wall vertex keeps its wall's velocity (zero at rest), its predicted velocity carries the
      // body force (Boussinesq's with temperature); an open vertex carries the velocity its opening
      // imposes (eqs 19, 26).
      if (open_.is_open_vertex(a)) {
        predicted_[a] = open_.vertex_velocity(a);
      } else {
        predicted_[a] = disc_.mesh.vertex_wall_velocity[static_cast<std::size_t>(p.vertex_id[a])] +
                        body_force_increment(dt, a);
      }
      continue;
    }
    if (viscous_solver_) {
      // the implicit step solves for the viscous part below; v^n + dt f here
    } else if (turbulence_) {
      viscous_increment_[a] = dt * turbulence_->viscous_acceleration(p.velocity, a);  // L{nu + nu_T, u}
    } else {
      const Vec2 lap = velocity_laplacian_2d(disc_, p.velocity, a, dr_);  // eqs (12), (20), (21)
      viscous_increment_[a] = dt * nu * lap;
    }
    predicted_[a] = p.velocity[a] + viscous_increment_[a] + body_force_increment(dt, a);
  }
  if (viscous_solver_) solve_viscous_implicitly(dt, step, report);
  if (open_.any() && flow_.pressure.inflow_neumann) {
    // A velocity-opening vertex carries the fluid's predicted velocity, as a wall vertex carries
    // dt g: the inflow then enters through (dp/dn)_s = rho/dt (v~_s - u_s) . n_s (stage 4), the
    // projection's own condition, instead of through the jump v~ = u_v at the vertices, of which the
    // segment terms of eq. (10) see only half (sum_a V_a |grad gamma_as| = |s| / 2): the channel
    // then carried 0.46 of the imposed flux after one step.
    std::vector<Vec2> fluid(p.size(), Vec2::Zero());
    for (std::size_t a = 0; a < p.size(); ++a) {
      if (!open_.is_open_vertex(a) || disc_.mesh.vertex_kind[static_cast<std::size_t>(p.vertex_id[a])] != BoundaryKind::velocity) continue;
      double weight = 0.0;
      for (const int b : disc_.particle_pairs.of(a)) {
        if (!is_free(p, static_cast<std::size_t>(b))) continue;
        const double w = p.volume[b] * disc_.kernel.w(view.r_ab(a, static_cast<std::size_t>(b)).norm());
        fluid[a] += w * predicted_[b];
        weight += w;
      }
      if (weight > 0.0) fluid[a] /= weight;
    }
    for (std::size_t a = 0; a < p.size(); ++a) {
      if (open_.is_open_vertex(a) && disc_.mesh.vertex_kind[static_cast<std::size_t>(p.vertex_id[a])] == BoundaryKind::velocity) predicted_[a] = fluid[a];
    }
  }
}

// Stage 3: D{r} (eq. 10 on the position field) is 2 inside the fluid in 2-D and about 1 at the
// free surface; below the threshold p = 0 (Lee et al. 2008, Leroy et al. 2014).
int ProjectionStep2D::detect_free_surface() {
  auto& p = disc_.particles;
  const auto n = static_cast<std::ptrdiff_t>(p.size());
  const double threshold = flow_.pressure.free_surface_threshold;
  const auto view = disc_.view();
  int count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    double div = 0.0;
    for (const int b : disc_.particle_pairs.of(a)) {
      const Vec2 r = view.r_ab(a, static_cast<std::size_t>(b));
      div -= p.volume[b] * r.dot(disc_.kernel.grad_w(r));
    }
    const auto segments = disc_.segment_pairs.of(a);
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const int s = segments[k];
      const Vec2 r_as = disc_.periodicity.min_image(p.position[a] - disc_.mesh.segment_midpoint(s));
      div += r_as.dot(disc_.grad_gamma[disc_.segment_pairs.offset[a] + k]);
    }
    div /= p.gamma[a];
    p.free_surface[a] = div < threshold && !open_.is_open_vertex(a) ? 1 : 0;
    count += p.free_surface[a];
  }
  return count;
}

// Stage 4: the pressure Poisson equation (eqs 27-29, assembled in ppe_assembly_2d.cpp), solved
// by Bi-CGSTAB or UMFPACK. Without a row of known pressure the level is fixed afterwards.
SolveReport ProjectionStep2D::solve_pressure(double dt, StageSeconds& seconds) {
  auto t0 = std::chrono::steady_clock::now();
  auto& p = disc_.particles;
  const auto n_rows = p.size();
  // G{p^n} on the current particles, for the consistent Laplacian.
  previous_pressure_gradient_.assign(n_rows, Vec2::Zero());
  if (flow_.pressure.consistent_laplacian) {
    const std::vector<double> p_s = segment_pressures();
    const auto n = static_cast<std::ptrdiff_t>(n_rows);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
      previous_pressure_gradient_[static_cast<std::size_t>(ia)] = pressure_gradient(PressureGradient::renormalised, p_s, static_cast<std::size_t>(ia));
    }
  }
  assemble_pressure_poisson_2d(disc_, open_, flow_.pressure, flow_.fluid.rho, dt, dr_, predicted_,
                               previous_pressure_gradient_, ppe_);
  seconds.ppe_assembly += seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  pressure_solution_.assign(p.pressure.begin(), p.pressure.end());
  if (!flow_.pressure.warm_start) std::fill(pressure_solution_.begin(), pressure_solution_.end(), 0.0);
  const SolveReport report = linear_solver_->solve(ppe_.matrix, ppe_.rhs, pressure_solution_);
  seconds.ppe_solve += seconds_since(t0);
  if (report.converged && ppe_.pinned_row) {
    // Without a free surface the level of p is free; G+ is not invariant to it (2 p_a d_a), and a
    // negative level makes that term attract particles (tensile instability), so fix min p = 0.
    const double lowest = *std::min_element(pressure_solution_.begin(), pressure_solution_.end());
    for (double& x : pressure_solution_) x -= lowest;
  }
  if (report.converged) std::copy(pressure_solution_.begin(), pressure_solution_.end(), p.pressure.begin());
  return report;
}

// Stage 5: v = v~ - dt/rho G{p} on free particles (G+ of eq. 5 in the paper; the scene chooses,
// see PressureGradient), p_s the mean of its vertices.
void ProjectionStep2D::correct_velocity(double dt, EnergyBudget& energy) {
  auto& p = disc_.particles;
  const std::vector<double> p_s = segment_pressures();
  const double scale = dt / flow_.fluid.rho;
  const auto n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    if (is_free(p, a)) p.velocity[a] = predicted_[a] - scale * pressure_gradient(flow_.pressure.gradient, p_s, a);
  }
  if (open_.any()) open_.impose_vertex_velocities();  // Dirichlet u_v (eqs 19, 26)
  const double after_pressure = kinetic_energy<2>(p, p.velocity, flow_.fluid.rho);
  energy.work_pressure = after_pressure - energy.kinetic;
  energy.kinetic = after_pressure;
}

// Stage 5b: the velocity filter (velocity_filter.hpp) where the scene asks for it, and the kinetic
// energy it removes.
void ProjectionStep2D::filter_velocities(EnergyBudget& energy) {
  if (flow_.velocity_filter.coefficient == 0.0) return;
  auto& p = disc_.particles;
  sluice::filter_velocities<2>(disc_.view(), p, p.velocity, flow_.velocity_filter, filter_weight_work_, filter_change_work_);
  const double after_filter = kinetic_energy<2>(p, p.velocity, flow_.fluid.rho);
  energy.filter = after_filter - energy.kinetic;
  energy.kinetic = after_filter;
}

// The wall safeguard (below) on every free particle within dr/2 of a wall, and the kinetic energy
// it removes.
int ProjectionStep2D::keep_off_the_walls(EnergyBudget& energy) {
  const auto& p = disc_.particles;
  const auto n = static_cast<std::ptrdiff_t>(p.size());
  int held = 0;
#pragma omp parallel for schedule(static) reduction(+ : held)
  for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    if (is_free(p, a) && disc_.wall_distance[a] < 0.5 * dr_) held += keep_off_the_walls(a) ? 1 : 0;
  }
  const double after_safeguard = kinetic_energy<2>(p, p.velocity, flow_.fluid.rho);
  energy.safeguard = after_safeguard - energy.kinetic;
  energy.kinetic = after_safeguard;
  return held;
}

// Eq. (14) keeps fluid off the walls only through the PPE rows; a free-surface particle (p = 0,
// no row) at a wall, such as a dam-break front on the floor, has none, and gravity pulls it through
// (the "particle leaks" of Leroy et al. 2014). Within dr/2 of a wall, where no particle of a
// lattice at rest sits, the velocity component into the wall is removed (v . n_s >= 0).
bool ProjectionStep2D::keep_off_the_walls(std::size_t a) {
  return remove_part_into_walls(a, disc_.particles.velocity[a], 0.5 * dr_);
}

// Removes from v the part into every wall segment within `within` of particle a (v . n_s >= 0
// after); true when it removed any.
bool ProjectionStep2D::remove_part_into_walls(std::size_t a, Vec2& v, double within,
                                              bool moving_only) const {
  const auto& mesh = disc_.mesh;
  bool removed = false;
  for (const int s : disc_.segment_pairs.of(a)) {
    if (mesh.segment_kind[s] != BoundaryKind::wall) continue;
    if (moving_only && mesh.segment_wall_velocity[s] == Vec2::Zero()) continue;
    const Vec2 image = mesh.segment_start(s) + disc_.r_a_to_segment_start(a, s);
    if (distance_to_segment(image, mesh.segment_start(s), mesh.segment_end(s)) >= within) continue;
    const Vec2& n = mesh.segment_normal[s];
    const double into_wall = v.dot(n);
    if (into_wall < 0.0) {
      v -= into_wall * n;
      removed = true;
    }
  }
  return removed;
}

// Stage 6: r += dt v, then dr = -A h |v| dt grad C with grad C = sum_b V_b grad w_ab - grad gamma_a
// (= d_a, the concentration deficit). Within the kernel support of the free surface only the part
// of dr tangent to the surface is kept (Lind et al. 2012): there grad C is dominated by the missing
// fluid above the surface, and its normal part lifts the particles below the surface towards it,
// which the energy budget shows as potential energy the shifting adds. The surface normal at a is
// the kernel-weighted mean of the deficits of the free-surface particles around it (the deficit
// points into the fluid at the surface).
void ProjectionStep2D::advect_and_shift(double dt, EnergyBudget& energy) {
  auto& p = disc_.particles;
  const auto view = disc_.view();
  const double A = flow_.shifting.coefficient * disc_.kernel.h();
  std::vector<Vec2>& shift = shift_work_;
  shift.assign(p.size(), Vec2::Zero());
  const auto n = static_cast<std::ptrdiff_t>(p.size());
  if (A > 0.0) {
    std::vector<Vec2>& deficit = deficit_work_;
    deficit.assign(p.size(), Vec2::Zero());
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
      const auto a = static_cast<std::size_t>(ia);
      if (is_free(p, a)) deficit[a] = concentration_deficit<2>(view, a);
    }
    const ShiftingSurface surface = flow_.shifting.surface;
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
      const auto a = static_cast<std::size_t>(ia);
      if (!is_free(p, a)) continue;
      Vec2 normal = Vec2::Zero();
      bool near_surface = p.free_surface[a] != 0;
      if (p.free_surface[a]) normal += disc_.kernel.w(0.0) * deficit[a];
      for (const int b : disc_.particle_pairs.of(a)) {
        if (!is_free(p, static_cast<std::size_t>(b)) || !p.free_surface[b]) continue;
        near_surface = true;
        normal += disc_.kernel.w(view.r_ab(a, static_cast<std::size_t>(b)).norm()) * deficit[b];
      }
      Vec2 displacement = -A * p.velocity[a].norm() * dt * deficit[a];
      if (p.free_surface[a] && surface == ShiftingSurface::neighbours_full) continue;
      if (near_surface && surface != ShiftingSurface::neighbours_full) {
        if (surface == ShiftingSurface::frozen || normal.norm() == 0.0) continue;
        normal.normalize();
        displacement -= displacement.dot(normal) * normal;
        // Along the surface towards a wall the shift would push the contact-line particle into it
        // (grad C there still carries the lattice's mismatch with the wall): within one spacing of
        // a wall the part into the wall is removed.
        remove_part_into_walls(a, displacement, dr_);
      }
      // Beside a moving wall |v_a| is about the wall's speed, so the shift is as large as in the
      // bulk, and its part into the wall (grad C still carries the lattice's mismatch with the
      // wall) pushed the first row through a cavity's lid (a particle left at t = 3.7, 25
      // particles per side); at a wall at rest |v_a| and the shift vanish there. Within one
      // spacing of a moving wall the part into it is removed (walls at rest: nothing changes).
      if (any_moving_wall_) remove_part_into_walls(a, displacement, dr_, /*moving_only=*/true);
      shift[a] = displacement;
    }
  }
  // E_p is linear in the positions: the displacement dt u changes it by dt times that of u.
  energy.potential_advection = dt * potential_change<2>(p, p.velocity, flow_.fluid.rho, flow_.fluid.gravity);
  energy.potential_shifting = potential_change<2>(p, shift, flow_.fluid.rho, flow_.fluid.gravity);
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (!is_free(p, a)) continue;
    p.position[a] = disc_.periodicity.wrap(p.position[a] + dt * p.velocity[a] + shift[a]);
  }
  energy.potential = potential_energy<2>(p, flow_.fluid.rho, flow_.fluid.gravity);
}

void ProjectionStep2D::check_finite(std::int64_t step) const {
  const auto& p = disc_.particles;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (!p.velocity[a].allFinite() || !std::isfinite(p.pressure[a]) || !p.position[a].allFinite()) {
      throw RunFailure("non-finite value (NaN or inf) at step " + std::to_string(step) +
                       " in the particle at " + format_point<2>(p.position[a]) +
                       " (velocity " + format_point<2>(p.velocity[a]) + ", pressure " + format_number(p.pressure[a]) + ")");
    }
    if (p.has_turbulence && !(std::isfinite(p.k[a]) && std::isfinite(p.epsilon[a]))) {
      throw RunFailure("non-finite k or epsilon at step " + std::to_string(step) + " in the particle at " +
                       format_point<2>(p.position[a]));
    }
    if (p.has_temperature && !std::isfinite(p.temperature[a])) {
      throw RunFailure("non-finite temperature at step " + std::to_string(step) + " in the particle at " +
                       format_point<2>(p.position[a]) + " (is dt within viscous h^2 / kappa?)");
    }
  }
}

// Stage 4 with the lagged G{p^n} of the consistent Laplacian, which carries the divergence
// correction of the step before and so scales as 1/dt: after a change of dt (a step shortened to
// land on an output time, or the step after it) it is that many times off and kicked particles
// (5 -> 27 m/s in the dam break). Then the PPE is solved once more with the gradient of this step's
// first solution.
void ProjectionStep2D::project_pressure(double dt, std::int64_t step, StepReport& report) {
  report.ppe = solve_pressure(dt, report.seconds);
  const bool dt_changed = previous_dt_ > 0.0 && std::abs(dt / previous_dt_ - 1.0) > kLaggedDtChange;
  if (flow_.pressure.consistent_laplacian && dt_changed && report.ppe.converged) {
    const int first_iterations = report.ppe.iterations;
    report.ppe = solve_pressure(dt, report.seconds);
    report.ppe.iterations += first_iterations;
    report.ppe_resolved = true;
  }
  previous_dt_ = dt;
  if (!report.ppe.converged) {
    throw RunFailure("pressure solve failed at step " + std::to_string(step) + ": " + report.ppe.message);
  }
}

// Stage 6b: eqs (15)-(18), and the mechanical energy the particles that entered and left carry.
void ProjectionStep2D::exchange_mass_at_openings(double dt, std::int64_t step, EnergyBudget& energy) {
  if (!open_.any()) return;
  const auto& p = disc_.particles;
  const double before = energy.kinetic + energy.potential;
  try {
    open_.exchange_mass(dt);
  } catch (const InputError& e) {
    throw RunFailure("open boundary at step " + std::to_string(step) + ": " + e.what());
  }
  energy.kinetic = kinetic_energy<2>(p, p.velocity, flow_.fluid.rho);
  energy.potential = potential_energy<2>(p, flow_.fluid.rho, flow_.fluid.gravity);
  energy.openings = energy.kinetic + energy.potential - before;
}

// Stage 7: neighbour lists, gamma (eq. 6) and grad gamma_as (eq. 7) for the new positions, with
// the particles re-sorted by cell every output.sort_interval steps.
void ProjectionStep2D::refresh_neighbours(std::int64_t step) {
  try {
    if (step % flow_.output.sort_interval == 0) {
      disc_.sort_by_cell();
    } else {
      disc_.refresh();
    }
  } catch (const InputError& e) {
    throw RunFailure("a particle left the domain at step " + std::to_string(step) + ": " + e.what());
  }
}

// The stages in the paper's order (section 4; projection_step_2d.hpp lists them). Stage 1, the
// time step, is the caller's (allowed_dt).
StepReport ProjectionStep2D::advance(double dt, std::int64_t step, double time) {
  StepReport report;
  report.dt = dt;
  EnergyBudget& energy = report.energy;
  open_.set_time(time + dt);  // the openings impose their values of t^{n+1}
  Stopwatch clock;
  mark_dry_vertices();                                      // stage 1b
  invert_gradient_moments();                                // M_a^-1 for this step's positions
  if (temperature_) temperature_->set_vertex_temperatures();  // T_v^n for the buoyancy
  if (turbulence_) {                                        // stage 2a, eq. (13) first lines
    turbulence_->advance(dt, temperature_ ? flow_.temperature->expansion : 0.0);
    report.turbulence = turbulence_->report(disc_.particles.velocity);
  }
  predict_velocity(dt, step, report);                       // stage 2, eqs (13), (20), (21)
  if (temperature_) report.heat = temperature_->advance(dt);  // stage 2b, eq. (13) sixth line
  report.n_free_surface = detect_free_surface();            // stage 3
  if (open_.any()) open_.update_pressure_conditions(dt);    // stage 3b, eqs (23)-(26)
  report.seconds.operators += clock.lap();
  project_pressure(dt, step, report);                       // stage 4, eqs (14), (27)-(29)
  clock.lap();                                              // (stage 4 times itself)
  correct_velocity(dt, energy);                             // stage 5, eq. (5) or (9)
  filter_velocities(energy);                                // stage 5b, a scene option
  report.n_held_off_walls = keep_off_the_walls(energy);     // the wall safeguard
  check_finite(step);
  advect_and_shift(dt, energy);                             // stage 6
  exchange_mass_at_openings(dt, step, energy);              // stage 6b, eqs (15)-(18)
  report.seconds.operators += clock.lap();
  refresh_neighbours(step);                                 // stage 7, eqs (6), (7)
  report.seconds.neighbours += clock.lap();
  return report;
}

}  // namespace sluice
