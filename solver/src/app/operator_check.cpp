// Operator consistency run; see operator_check.hpp.
#include "operator_check.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "input_error.hpp"
#include "lattice_fill_2d.hpp"
#include "run_summary.hpp"
#include "usaw_discretisation_2d.hpp"
#include "usaw_operators.hpp"

namespace sluice {

void run_operator_check(const Scene& scene, const std::filesystem::path& out_dir) {
  RunCost cost;
  if (!scene.operator_check) {
    throw InputError(scene.source + ": key 'operator_check' is missing (needed by `sluice operators`)");
  }
  std::filesystem::create_directories(out_dir);
  {
    std::ofstream resolved(out_dir / "resolved_scene.toml");
    resolved << scene.resolved_toml;
  }
  const double dr = scene.numerics.dr, h = scene.numerics.h();
  auto mesh = build_boundary_mesh_2d(scene.boundaries, dr, scene.source);
  const auto fluid = fill_fluid_2d(scene.fluids, mesh, dr, scene.lattice, scene.source);
  const auto disc = make_usaw_discretisation_2d(std::move(mesh), fluid, dr, h, scene.source);
  const auto& field = scene.operator_check->field;
  const auto& p = disc.particles;
  const auto& m = disc.mesh;

  // Dirichlet values on all particles (exact at vertices), segment values as the mean of their
  // vertices (as the solver will set them), Neumann data exact at the segment midpoints.
  std::vector<double> phi(p.size());
  std::vector<Vec2> u(p.size());
  for (std::size_t a = 0; a < p.size(); ++a) {
    phi[a] = field.value(p.position[a]);
    u[a] = field.gradient(p.position[a]);
  }
  std::vector<double> phi_s(m.n_segments()), dphi_dn_s(m.n_segments());
  std::vector<Vec2> u_s(m.n_segments());
  for (std::size_t s = 0; s < m.n_segments(); ++s) {
    const auto [v0, v1] = m.segment_vertices[s];
    const int a0 = disc.particle_of_vertex[v0], a1 = disc.particle_of_vertex[v1];
    phi_s[s] = 0.5 * (phi[a0] + phi[a1]);
    u_s[s] = 0.5 * (u[a0] + u[a1]);
    dphi_dn_s[s] = field.gradient(m.segment_midpoint(s)).dot(m.segment_normal[s]);
  }

  const auto view = disc.view();
  std::FILE* csv = std::fopen((out_dir / "particles.csv").c_str(), "w");
  if (!csv) throw std::runtime_error("cannot write " + (out_dir / "particles.csv").string());
  std::fprintf(csv,
               "x,y,wall_distance,gamma,volume,lap,lap_exact,gplus_x,gplus_y,gminus_x,gminus_y,"
               "grad_exact_x,grad_exact_y,div,div_exact\n");
  std::size_t n_free = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::free) continue;
    ++n_free;
    const double lap = laplacian<2, double>(view, phi, dphi_dn_s, a);
    const Vec2 gp = gradient_plus<2, double>(view, phi, phi_s, a);
    const Vec2 gm = gradient_minus<2, double>(view, phi, phi_s, a);
    const double div = divergence<2>(view, u, u_s, a);
    const Vec2 x = p.position[a];
    const Vec2 g = field.gradient(x);
    const double lap_exact = field.laplacian(x);
    std::fprintf(csv, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                 x.x(), x.y(), disc.wall_distance[a], p.gamma[a], p.volume[a], lap, lap_exact, gp.x(),
                 gp.y(), gm.x(), gm.y(), g.x(), g.y(), div, lap_exact);
  }
  if (std::fclose(csv) != 0) throw std::runtime_error("cannot write particles.csv");
  double total_volume = 0.0;
  for (double v : p.volume) total_volume += v;
  write_run_summary(out_dir / "summary.json", "ok", scene.source, cost,
                    {{"dr", dr},
                     {"h", h},
                     {"h_over_dr", scene.numerics.h_over_dr},
                     {"n_particles", static_cast<double>(p.size())},
                     {"n_free", static_cast<double>(n_free)},
                     {"n_vertices", static_cast<double>(m.n_vertices())},
                     {"n_segments", static_cast<double>(m.n_segments())},
                     {"n_steps", 0.0},
                     {"total_volume", total_volume}},
                    {{"command", "operators"}});
}

}  // namespace sluice
