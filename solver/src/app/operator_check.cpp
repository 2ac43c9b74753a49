// Operator consistency run; see operator_check.hpp.
#include "operator_check.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>

#include "input_error.hpp"
#include "interrupt.hpp"
#include "lattice_fill_2d.hpp"
#include "run_summary.hpp"
#include "usaw_discretisation_2d.hpp"
#include "usaw_operators.hpp"

namespace sluice {

int run_operator_check(const Scene& scene, const std::filesystem::path& out_dir) {
  RunCost cost;
  if (!scene.operator_check) {
    throw InputError(scene.source + ": key 'operator_check' is missing (needed by `sluice operators`)");
  }
  const InterruptGuard interrupt;  // from here on SIGINT / SIGTERM stop the check cleanly
  std::filesystem::create_directories(out_dir);
  const auto csv_path = out_dir / "particles.csv";
  const auto csv_tmp = std::filesystem::path(csv_path.string() + ".tmp");
  std::filesystem::remove(csv_path);  // a previous check's values are not this one's
  {
    std::ofstream resolved(out_dir / "resolved_scene.toml");
    resolved << scene.resolved_toml;
  }
  // Between phases and every few thousand particles: on a signal, no particles.csv, a summary
  // with status "interrupted" and exit 4, as `sluice run` (there is nothing to restart from: the
  // check is run again).
  std::FILE* csv = nullptr;
  const auto interrupted = [&](const std::string& where) {
    if (interrupt.signal() == 0) return false;
    if (csv) std::fclose(csv), csv = nullptr;
    std::filesystem::remove(csv_tmp);
    const std::string cause = std::string(InterruptGuard::name(interrupt.signal())) + " " + where +
                              ": no particles.csv; run the check again";
    write_run_summary(out_dir / "summary.json", "interrupted", scene.source, cost,
                      {{"n_steps", 0.0}}, {{"command", "operators"}, {"cause", cause}});
    std::cerr << "sluice: interrupted (" << cause << ")\n";
    return true;
  };
  const double dr = scene.numerics.dr, h = scene.numerics.h();
  auto mesh = build_boundary_mesh_2d(scene.boundaries, dr, scene.source);
  if (interrupted("after the boundary mesh")) return 4;
  std::vector<std::string> fill_warnings;
  const auto fluid = fill_fluid_2d(scene.fluids, mesh, dr, scene.lattice, scene.source, {}, &fill_warnings);
  std::string warnings;
  for (const auto& w : fill_warnings) {
    std::cerr << "sluice: warning: " << w << "\n";
    warnings += (warnings.empty() ? "" : "; ") + w;
  }
  if (interrupted("after the lattice fill")) return 4;
  const auto disc = make_usaw_discretisation_2d(std::move(mesh), fluid, dr, h, scene.source);
  if (interrupted("after the discretisation")) return 4;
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
  csv = std::fopen(csv_tmp.c_str(), "w");
  if (!csv) throw std::runtime_error("cannot write " + csv_tmp.string());
  std::fprintf(csv,
               "x,y,wall_distance,gamma,volume,lap,lap_exact,gplus_x,gplus_y,gminus_x,gminus_y,"
               "grad_exact_x,grad_exact_y,div,div_exact\n");
  std::size_t n_free = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (a % 4096 == 0 && interrupted("at particle " + std::to_string(a) + " of " + std::to_string(p.size()))) {
      return 4;
    }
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
  const bool written = std::fflush(csv) == 0 && fsync(fileno(csv)) == 0;
  if (std::fclose(csv) != 0 || !written) {
    csv = nullptr;
    throw std::runtime_error("cannot write " + csv_tmp.string());
  }
  csv = nullptr;
  if (interrupted("after the last particle")) return 4;
  std::filesystem::rename(csv_tmp, csv_path);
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
                    warnings.empty()
                        ? std::map<std::string, std::string>{{"command", "operators"}}
                        : std::map<std::string, std::string>{{"command", "operators"},
                                                             {"warnings", warnings}});
  return 0;
}

}  // namespace sluice
