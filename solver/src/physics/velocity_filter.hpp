// The velocity filter (stage 5b of the projection step; a scene option, off by default). After the
// pressure correction, on the free particles,
//   u_a <- u_a + eps sum_b phi_ab V_b w_ab (u_b - u_a),   phi_ab = (phi_a + phi_b) / 2,
// the XSPH average of Monaghan (1989, J. Comput. Phys. 82, 1-15) applied to the velocity itself
// rather than to the advection velocity only. phi_a = 1 everywhere, or (region surface_layer) only
// on a free-surface particle and on the free particles that have one as a neighbour, 0 elsewhere.
//
// Why: at low viscosity the approximate projection amplifies a disordered free-surface layer by a
// fixed factor per step, whatever the time step (verification/hydrostatic_tank/README.md); this
// removes a fixed fraction of the pairs' velocity differences per step. Properties (tested):
// - the pair weights are symmetric, so sum_a V_a u_a (the momentum at constant rho) is unchanged,
//   and a uniform velocity is left alone exactly (Galilean invariance);
// - the kinetic energy changes by rho [-eps/2 sum_ab phi_ab V_a V_b w_ab |u_b - u_a|^2 +
//   sum_a V_a |du_a|^2 / 2]; by Cauchy-Schwarz the second sum is at most eps^2 C/2 times the first
//   sum's, C = max_a sum_b V_b w_ab (about 0.86 at h = 2 dr), so it never adds energy for
//   eps <= 1 / C;
// - for a smooth field it is eps (m_2 / 2) lap u per step, m_2 = int w x^2 dA = 0.278 h^2 for the
//   2-D Wendland C2 kernel: an effective viscosity nu_f = 0.139 eps h^2 / dt, which vanishes at
//   first order in h at a fixed CFL number. Its cost in accuracy is measured in the cases that use it.
#pragma once

#include <span>
#include <vector>

#include "flow_spec.hpp"
#include "particles.hpp"
#include "usaw_view.hpp"

namespace sluice {

// Filters u (free particles) in place; work is scratch space. Returns the number of filtered
// particles (phi_ab > 0 for some pair).
template <int Dim>
int filter_velocities(const UsawView<Dim>& view, const Particles<Dim>& p, std::span<Vec<Dim>> u,
                      const VelocityFilterOptions& options, std::vector<double>& weight,
                      std::vector<Vec<Dim>>& change) {
  const auto free = [&](std::size_t a) { return p.kind[a] == ParticleKind::free; };
  const auto n = static_cast<std::ptrdiff_t>(p.size());
  weight.assign(p.size(), 0.0);
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (!free(a)) continue;
    bool in = options.region == VelocityFilterRegion::everywhere || p.free_surface[a] != 0;
    for (const int b : view.particle_pairs.of(a)) {
      if (in) break;
      in = free(static_cast<std::size_t>(b)) && p.free_surface[b] != 0;
    }
    weight[a] = in ? 1.0 : 0.0;
  }
  change.assign(p.size(), Vec<Dim>::Zero());
  int filtered = 0;
#pragma omp parallel for schedule(static) reduction(+ : filtered)
  for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    if (!free(a)) continue;
    Vec<Dim> sum = Vec<Dim>::Zero();
    bool any = false;
    for (const int ib : view.particle_pairs.of(a)) {
      const auto b = static_cast<std::size_t>(ib);
      const double phi = 0.5 * (weight[a] + weight[b]);
      if (!free(b) || phi == 0.0) continue;
      any = true;
      sum += phi * view.volume[b] * view.kernel.w(view.r_ab(a, b).norm()) * (u[b] - u[a]);
    }
    change[a] = options.coefficient * sum;
    filtered += any ? 1 : 0;
  }
  for (std::size_t a = 0; a < p.size(); ++a) u[a] += change[a];
  return filtered;
}

}  // namespace sluice
