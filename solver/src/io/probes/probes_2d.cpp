// Probes; see probes_2d.hpp.
#include "probes_2d.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "cell_grid.hpp"
#include "format.hpp"
#include "input_error.hpp"
#include "lattice_fill_2d.hpp"

namespace sluice {
namespace {

template <class T, class Get>
T shepard(const UsawDiscretisation2D& disc, const Vec2& x, Get&& get, T zero) {
  const auto& p = disc.particles;
  T sum = zero;
  double weight = 0.0;
  for (std::size_t b = 0; b < p.size(); ++b) {
    const double r = disc.periodicity.min_image(x - p.position[b]).norm();
    if (r >= disc.kernel.support()) continue;
    const double w = p.volume[b] * disc.kernel.w(r);
    sum += w * get(b);
    weight += w;
  }
  if (weight <= 0.0) return zero * std::numeric_limits<double>::quiet_NaN();
  return sum / weight;
}

}  // namespace

double shepard_pressure(const UsawDiscretisation2D& disc, const Vec2& x) {
  return shepard<double>(disc, x, [&](std::size_t b) { return disc.particles.pressure[b]; }, 0.0);
}

Vec2 shepard_velocity(const UsawDiscretisation2D& disc, const Vec2& x) {
  return shepard<Vec2>(disc, x, [&](std::size_t b) { return disc.particles.velocity[b]; }, Vec2::Zero());
}

double surface_elevation(const Particles<2>& particles, const WendlandC2<2>& kernel,
                         const Periodicity<2>& periodicity, double x, double dr) {
  const double support = kernel.support();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // The free particles within the support of the line, as (horizontal offset, y, V).
  std::vector<Vec2> offset;
  std::vector<double> volume;
  double top = -std::numeric_limits<double>::infinity(), bottom = -top;
  for (std::size_t b = 0; b < particles.size(); ++b) {
    if (particles.kind[b] != ParticleKind::free) continue;
    const Vec2 r = particles.position[b];
    const double dx = periodicity.min_image(Vec2(r.x() - x, 0.0)).x();
    if (std::abs(dx) >= support) continue;
    offset.emplace_back(dx, r.y());
    volume.push_back(particles.volume[b]);
    top = std::max(top, r.y());
    bottom = std::min(bottom, r.y());
  }
  if (offset.empty()) return nan;
  const auto concentration = [&](double y) {
    double c = 0.0;
    for (std::size_t i = 0; i < offset.size(); ++i) {
      const double r = std::hypot(offset[i].x(), offset[i].y() - y);
      if (r < support) c += volume[i] * kernel.w(r);
    }
    return c;
  };
  const double step = kernel.h() / 8.0;
  double above = top + support;  // C = 0 here
  double below = above;
  for (;;) {
    below = above - step;
    if (below < bottom - support) return nan;
    if (concentration(below) >= 0.5) break;
    above = below;
  }
  // C(above) < 1/2 <= C(below)
  while (above - below > 1e-9 * kernel.h()) {
    const double mid = 0.5 * (above + below);
    (concentration(mid) >= 0.5 ? below : above) = mid;
  }
  return 0.5 * (above + below) - 0.5 * dr;
}

void check_probes_in_fluid_domain_2d(const std::vector<ProbeSpec>& probes, const BoundaryMesh2D& mesh,
                                     double dr, const std::string& source,
                                     const Periodicity<2>& periodicity) {
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const auto& probe = probes[i];
    if (probe.kind == ProbeSpec::Kind::elevation) continue;
    const std::string key = "probe." + std::to_string(i);
    const int n = probe.kind == ProbeSpec::Kind::point ? 1 : probe.n_points;
    for (int k = 0; k < n; ++k) {
      const Vec2 x = n == 1 ? probe.from
                            : Vec2(probe.from + (probe.to - probe.from) * (static_cast<double>(k) / (n - 1)));
      if (in_fluid_domain_2d(mesh, x, 0.5 * dr, periodicity)) continue;
      const std::string where = probe.kind == ProbeSpec::Kind::point ? key + ".at"
                                : k == 0                             ? key + ".from"
                                : k == n - 1                         ? key + ".to"
                                                                     : key;
      const std::string point = probe.kind == ProbeSpec::Kind::point || k == 0 || k == n - 1
                                    ? ""
                                    : " (its point " + std::to_string(k) + " of " + std::to_string(n) + ")";
      throw InputError(source + ": key '" + where + "' ('" + probe.name + "')" + point + ": the point " +
                       format_point<2>(x) +
                       " lies outside the walls or inside a solid (more than dr/2 = " + format_number(0.5 * dr) +
                       " from every wall): the probe would interpolate the fluid across a wall");
    }
  }
}

ProbeWriter::ProbeWriter(const std::vector<ProbeSpec>& probes, const std::filesystem::path& out_dir,
                         bool append, double dr)
    : probes_(probes), dr_(dr) {
  if (probes_.empty()) return;
  std::filesystem::create_directories(out_dir / "probes");
  for (const auto& probe : probes_) {
    const auto path = out_dir / "probes" / (probe.name + ".csv");
    const bool existed = std::filesystem::exists(path);
    std::FILE* f = std::fopen(path.c_str(), append ? "a" : "w");
    if (!f) {
      const std::string reason = std::strerror(errno);
      for (auto* open : files_) std::fclose(open);  // no destructor runs for a throwing constructor
      throw std::runtime_error("cannot write " + path.string() + ": " + reason);
    }
    if (!append || !existed) {
      switch (probe.kind) {
        case ProbeSpec::Kind::point:
          std::fprintf(f, probe.field == "pressure" ? "time,pressure\n" : "time,u,v\n");
          break;
        case ProbeSpec::Kind::line:
          std::fprintf(f, probe.field == "pressure" ? "time,s,x,y,pressure\n" : "time,s,x,y,u,v\n");
          break;
        case ProbeSpec::Kind::section:
          std::fprintf(f, "time,discharge\n");
          break;
        case ProbeSpec::Kind::elevation:
          std::fprintf(f, "time,x,elevation\n");
          break;
      }
    }
    files_.push_back(f);
    paths_.push_back(path);
  }
}

void ProbeWriter::flush(bool sync) {
  for (std::size_t i = 0; i < files_.size(); ++i) {
    if (std::fflush(files_[i]) != 0 || (sync && ::fsync(::fileno(files_[i])) != 0)) {
      throw std::runtime_error("cannot write " + paths_[i].string() + ": " + std::strerror(errno));
    }
  }
}

ProbeWriter::~ProbeWriter() {
  for (auto* f : files_) std::fclose(f);
}

void ProbeWriter::write(const UsawDiscretisation2D& disc, double time) {
  for (std::size_t i = 0; i < probes_.size(); ++i) {
    const auto& probe = probes_[i];
    std::FILE* f = files_[i];
    const bool pressure = probe.field == "pressure";
    if (probe.kind == ProbeSpec::Kind::elevation) {
      for (const double x : probe.x) {
        const double eta = surface_elevation(disc.particles, disc.kernel, disc.periodicity, x, dr_);
        std::fprintf(f, "%.17g,%.17g,%.17g\n", time, x, eta);
      }
      std::fflush(f);
      continue;
    }
    if (probe.kind == ProbeSpec::Kind::point) {
      if (pressure) {
        std::fprintf(f, "%.17g,%.17g\n", time, shepard_pressure(disc, probe.from));
      } else {
        const Vec2 u = shepard_velocity(disc, probe.from);
        std::fprintf(f, "%.17g,%.17g,%.17g\n", time, u.x(), u.y());
      }
      continue;
    }
    const Vec2 d = probe.to - probe.from;
    const double length = d.norm();
    const Vec2 normal(d.y() / length, -d.x() / length);  // right of from -> to
    double discharge = 0.0;
    for (int k = 0; k < probe.n_points; ++k) {
      const double s = length * k / (probe.n_points - 1);
      const Vec2 x = probe.from + d * (static_cast<double>(k) / (probe.n_points - 1));
      if (probe.kind == ProbeSpec::Kind::line) {
        if (pressure) {
          std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g\n", time, s, x.x(), x.y(), shepard_pressure(disc, x));
        } else {
          const Vec2 u = shepard_velocity(disc, x);
          std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", time, s, x.x(), x.y(), u.x(), u.y());
        }
      } else {
        // Trapezoid rule; points with no fluid around them (NaN) carry no flow.
        const Vec2 u = shepard_velocity(disc, x);
        const double un = u.allFinite() ? u.dot(normal) : 0.0;
        const double weight = (k == 0 || k == probe.n_points - 1) ? 0.5 : 1.0;
        discharge += weight * un * length / (probe.n_points - 1);
      }
    }
    if (probe.kind == ProbeSpec::Kind::section) std::fprintf(f, "%.17g,%.17g\n", time, discharge);
    std::fflush(f);
  }
}

}  // namespace sluice
