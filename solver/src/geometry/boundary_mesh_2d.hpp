// 2-D boundary mesh: polylines given by coordinates, split into segments of length close to dr,
// with vertex particles at their ends (seed paper section 3, figure 1). Segments are oriented so
// that the fluid lies to the left of v0 -> v1; their unit normal n_s points into the fluid.
//
// Invalid geometry is rejected before anything is computed: a polyline that self-intersects or
// crosses another, leaves a gap (an end that joins nothing), meets another end to end (one of the
// two is reversed), or, when not refined, has a segment much longer than dr.
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "periodicity.hpp"
#include "vec.hpp"

namespace sluice {

// wall: no-slip, eq. (14). velocity / pressure: openings with a prescribed velocity (eqs 19-22) or
// pressure (eqs 25-26), through which fluid enters and leaves by vertex mass (eqs 15-18).
enum class BoundaryKind { wall, velocity, pressure };

// What an opening prescribes. Velocities are along the inward normal (positive: inflow).
struct OpeningSpec {
  enum class Profile { uniform, parabolic, solitary };
  Profile profile = Profile::uniform;
  // solitary (eqs 32-33, solitary_wave.hpp): the wave's amplitude A and the still-water depth d at
  // the inlet, measured up (along -g) from its lowest point
  double amplitude = 0.0, depth = 0.0;
  double speed = 0.0;     // uniform: the normal speed; parabolic: the mean normal speed over the opening
  // A time table of that speed, [t, speed] pairs with increasing t: linear in between, the end
  // values outside (a ramp lets an inflow start without an impulsive pressure). Empty: speed.
  std::vector<Vec2> speed_table;
  // Pressure openings (eqs 25-26, section 5.4): what p_v and p_s are.
  //   constant:    p = pressure;
  //   hydrostatic: p = max(0, rho |g| (level - z)), z = x . (-g / |g|) the elevation along -g;
  //   bernoulli:   p_v = -rho |u_v|^2 / 2 with u_v the Shepard velocity of eq. (26) (section 7.1);
  //   radiative:   Orlanski (eqs 23-24) at the celerity C, p_s starting from pressure.
  enum class PressureCondition { constant, hydrostatic, bernoulli, radiative };
  PressureCondition condition = PressureCondition::constant;
  double pressure = 0.0;  // constant: p on the opening; radiative: the initial p_s
  double level = 0.0;     // hydrostatic: the free-surface elevation along -g, m
  double celerity = 0.0;  // radiative: C of eq. (23), m/s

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

struct PolylineSpec {
  std::string name;
  std::vector<Vec2> points;
  bool closed = false;
  BoundaryKind kind = BoundaryKind::wall;
  bool refine = true;  // split each edge into round(L / dr) segments; else edges are segments
  OpeningSpec opening;  // for kind velocity or pressure
};

// A segment not refined by Sluice must not exceed this many dr.
inline constexpr double kMaxSegmentOverDr = 1.5;

struct BoundaryMesh2D {
  std::vector<Vec2> vertex;
  std::vector<double> vertex_angle;   // interior angle on the fluid side, theta_v
  std::vector<double> vertex_volume;  // fluid volume of the truncated lattice cell at the vertex
  std::vector<std::array<int, 2>> vertex_segments;  // {incoming, outgoing}

  std::vector<std::array<int, 2>> segment_vertices;
  // End points as geometry: across a periodic boundary the end vertex is the start vertex of the
  // next period, so p1 is its image, one period away.
  std::vector<Vec2> segment_p0, segment_p1;
  std::vector<Vec2> segment_normal;  // unit, into the fluid
  std::vector<double> segment_length;
  std::vector<BoundaryKind> segment_kind;
  std::vector<int> segment_polyline;
  std::vector<std::string> polyline_name;
  std::vector<BoundaryKind> polyline_kind;
  std::vector<OpeningSpec> polyline_opening;
  // A vertex is a wall vertex when either of its segments is a wall (a vertex shared by a wall and
  // an opening stays a wall vertex: no-slip, fixed volume, no mass exchange); otherwise it belongs
  // to the opening of its segments, at vertex_arc (0 to 1) along that opening's polyline.
  std::vector<BoundaryKind> vertex_kind;
  std::vector<int> vertex_polyline;
  std::vector<double> vertex_arc;

  std::size_t n_vertices() const { return vertex.size(); }
  std::size_t n_segments() const { return segment_vertices.size(); }
  Vec2 segment_start(std::size_t s) const { return segment_p0[s]; }
  Vec2 segment_end(std::size_t s) const { return segment_p1[s]; }
  Vec2 segment_midpoint(std::size_t s) const { return 0.5 * (segment_start(s) + segment_end(s)); }
  std::vector<Vec2> segment_starts() const;
  std::vector<Vec2> segment_ends() const;
};

// source names the file the polylines came from, for error messages. In a periodic direction an
// end of a polyline may join a start one period away (a wall running along a periodic channel).
BoundaryMesh2D build_boundary_mesh_2d(std::span<const PolylineSpec> polylines, double dr,
                                      std::string_view source, const Periodicity<2>& periodicity = {});

}  // namespace sluice
