// Open boundaries in 2-D (seed paper section 5): vertex particles of openings gain and lose mass
// with the imposed flux (eq. 15), release a free particle when their mass passes +m_ref/2, and take
// the mass of free particles that leave through an opening segment with the weights of eq. (16)
// (eq. 18). The fields they impose:
//   velocity openings (eqs 19-22): u_v prescribed (uniform, parabolic, or the solitary wave of
//     eq. 33, whose inlet is wet up to d + eta(t) only: the vertices above take no flux and p = 0;
//     or the log law of eq. 38, wet up to its depth d, log_law_inlet.hpp),
//     (dp/dn)_s = 0, p_v the Shepard mean of the free particles' pressure;
//   pressure openings (eqs 25-26): p_v prescribed, (du/dn)_s = 0 with u_v the Shepard mean of the
//     free particles' velocity, (dp/dn)_s = (p_a - p_s) / dr_as in the PPE. p_v and p_s follow the
//     opening's condition (section 5.4, OpeningSpec): constant; hydrostatic, evaluated at the
//     vertex and at the segment midpoint; Bernoulli p_v = -rho |u_v|^2 / 2 (section 7.1), p_s the
//     mean of the segment's open vertices; Orlanski (eqs 23-24), p_s a state advanced once per step
//     and p_v the mean of its two segments; characteristic (issue 13, characteristic_outlet.hpp),
//     the hydrostatic field below the level bed + h_b, h_b the shallow-water outlet depth from the
//     depth and the depth-mean outward velocity of the free particles between dr and one kernel
//     support from the opening, measured from the state at n once per step like the Bernoulli p_v.
// Eq. (24) as printed, p_s - (C dt / alpha_s) sum V_b (p_b - p_s) / dr_sb w_sb, moves p_s away from
// the fluid's pressure: with the inward n_s of the paper the sum is +dp/dn, and eq. (23) radiates
// outgoing waves only with the outward normal, dp/dt = C dp/dn_in. The update here has that sign,
// a relaxation of p_s towards the nearby p_b (stable, without overshoot, while C dt / dr <= 1).
// With a level (the still water's surface), the relaxation acts on the pressure relative to the
// still water's hydrostatic field (issue 11; advance_orlanski): still water stays, which the
// printed form, relaxing the whole pressure over a support cut by the bed and the surface, does not.
// A vertex shared by a wall and an opening is a wall vertex (boundary_mesh_2d.hpp): no-slip, fixed
// volume; the mass of a particle leaving through a segment next to it goes to the segment's other,
// open, vertex. Eq. (22) as printed normalises the Shepard mean over all of P while its numerator
// runs over the free particles only, which would lower p_v by the vertices' share of the kernel
// (about a third at a flat opening); both sums run over the free particles here.
#pragma once

#include <string>
#include <vector>

#include "solitary_wave.hpp"
#include "usaw_discretisation_2d.hpp"

namespace sluice {

// Per opening (one boundary polyline of kind velocity or pressure), cumulative since the start.
struct OpeningLedger {
  std::string name;
  double mass_in = 0.0;   // sum over steps of dt * (positive part of the flux of eq. 15)
  double mass_out = 0.0;  // sum over steps of dt * (negative part), as a positive number
  long created = 0;       // free particles released
  long removed = 0;       // free particles that left through it
};

class OpenBoundaries2D {
 public:
  OpenBoundaries2D(UsawDiscretisation2D& disc, double rho, const Vec2& gravity, double dr);

  bool any() const { return !ledger_.empty(); }
  // The time the imposed values are taken at (time tables): t^{n+1} for the step to n+1.
  void set_time(double t) { time_ = t; }
  bool is_open_vertex(std::size_t a) const;

  // The Eulerian velocity the vertex particle a imposes (velocity openings), or the Shepard mean
  // of the free particles' velocity (pressure openings). a must be an open vertex.
  Vec2 vertex_velocity(std::size_t a) const;
  // The pressure the vertex particle a takes in the PPE (its row is removed, eq. 29).
  double vertex_pressure(std::size_t a) const;
  // Segment s's prescribed pressure (pressure openings).
  double segment_pressure(int s) const;
  // The prescribed pressure at the point r on segment s (pressure openings): the hydrostatic
  // field at r, linear between the open vertices for Bernoulli, p_s otherwise. The (p_a - p_s) /
  // dr_as of eq. (28) takes it at the foot of the normal through a: with p_s of the midpoint, a
  // particle off the midpoint of a vertical hydrostatic opening read the pressure difference along
  // the opening as a normal gradient (still water next to it reached 0.6 m/s within 0.5 s).
  double segment_pressure_at(int s, const Vec2& r) const;
  // A characteristic opening's prescribed free-surface elevation along -g (bed + h_b), and the
  // depth h and depth-mean outward velocity u of the fluid beside it that h_b was taken from, as
  // of the last update_pressure_conditions (or the construction). polyline: its mesh index.
  double characteristic_level(int polyline) const { return level_.at(static_cast<std::size_t>(polyline)); }
  double characteristic_depth(int polyline) const { return measured_depth_.at(static_cast<std::size_t>(polyline)); }
  double characteristic_speed(int polyline) const { return measured_speed_.at(static_cast<std::size_t>(polyline)); }

  // Open vertices without fluid beside them (mesh vertex indices), set by the projection step
  // each step with the wetness of the wall's dry vertices: they take in no flux (eq. 15 would
  // release particles above a free surface) and only give out what mass they still hold.
  void set_dry(std::vector<char> dry_vertex) { dry_vertex_ = std::move(dry_vertex); }
  // Whether open vertex particle a is dry: a solitary-wave inlet's vertex above the wave's surface
  // d + eta(t) (eq. 33), another open vertex by its measured wetness (set_dry).
  bool is_dry(std::size_t a) const;

  // Evaluates the pressure conditions for the step from n to n+1 from the state at n (particle
  // pressures p^n, velocities u^n, neighbour lists): the Orlanski p_s advanced by dt (eq. 24, sign
  // as above), the Bernoulli p_v from the Shepard velocity. Call once per step, before the PPE.
  void update_pressure_conditions(double dt);

  // The Orlanski state p_s^n: per segment, meaningful where is_radiative(s). A checkpoint stores
  // it; restoring it re-evaluates the vertex pressures.
  bool is_radiative(int s) const;
  const std::vector<double>& radiative_pressures() const { return segment_pressure_; }
  void restore_radiative_pressures(const std::vector<double>& p_s);

  // Sets the velocity of every open vertex particle (the correction step's Dirichlet values).
  void impose_vertex_velocities();

  // Eq. (18): removes free particles behind an opening segment, gives their mass to its vertices,
  // evolves the vertex masses by dt * eq. (15) and releases particles. Call after advection, before
  // the neighbour lists are rebuilt; particle indices change. Throws RunFailure-worthy InputError
  // when mass cannot be placed.
  void exchange_mass(double dt);

  const std::vector<OpeningLedger>& ledger() const { return ledger_; }
  std::vector<OpeningLedger>& ledger() { return ledger_; }
  // rho times the volume of the free particles and of the open vertex particles.
  double fluid_mass() const;

 private:
  double normal_speed(int v) const;  // the prescribed inward normal speed at mesh vertex v
  Vec2 vertex_normal(int v) const;    // mean inward normal of v's two segments
  int opening_of(int s) const;        // ledger index of segment s's opening, -1 for a wall
  const OpeningSpec& spec_of_segment(int s) const;
  // max(0, rho |g| (level - z)) at x, z = x . (-g / |g|) the elevation along -g.
  double hydrostatic_pressure(const Vec2& x, double level) const;
  // A radiative segment s's still-water field at x: hydrostatic_pressure(x, level) where its
  // opening has a level (radiative_about_level), 0 for the paper's form.
  double still_pressure(int s, const Vec2& x) const;
  const OpeningSpec& spec_of_vertex(int v) const;
  SolitaryWave solitary_wave(const OpeningSpec& spec) const;
  double height_above_bed(int v) const;
  bool above_the_wave(int v) const;
  void advance_orlanski(double dt);  // eq. (24), first line
  // p_v of every pressure vertex, then p_s of the segments that follow their vertices (Bernoulli).
  void evaluate_pressure_conditions();
  // The free-surface elevation of every characteristic opening (level_) from the free particles
  // beside it: h = (their volume within the band dr <= distance <= L, L the kernel support, each
  // particle as a cell dr wide along the normal) / (L - dr), u their mean velocity along the
  // outward normal, weighted alike.
  void measure_characteristic_levels();

  UsawDiscretisation2D& disc_;
  double rho_, dr_;
  Vec2 gravity_;
  double time_ = 0.0;
  std::vector<char> dry_vertex_;  // per mesh vertex; empty: all wet
  std::vector<double> bed_level_;  // per polyline: its lowest point along -g
  std::vector<OpeningLedger> ledger_;
  std::vector<int> ledger_of_polyline_;
  std::vector<double> parabolic_scale_;  // per polyline
  // per polyline: U d over the discrete flux of eq. (38) at the vertices (log_law openings, else 1)
  std::vector<double> log_law_scale_;
  double log_law_flux_scale(int polyline, const Vec2& gravity) const;
  // per polyline: the free-surface elevation a characteristic opening prescribes (bed + h_b), and
  // the depth and outward velocity it was measured from (characteristic_outlet.hpp)
  std::vector<double> level_, measured_depth_, measured_speed_;
  // Pressure openings: p_v per mesh vertex and p_s per segment (the Orlanski state on radiative
  // segments), as the PPE takes them.
  std::vector<double> vertex_pressure_, segment_pressure_;
};

}  // namespace sluice
