#pragma once
/// \file net.hpp
/// An elastic net with a fixed border and a marble above it (bonus exercise 2, section 3.7).

#include <springs/colliders/marble_contact.hpp>
#include <springs/particle_system.hpp>
#include <springs/scenes/lattice.hpp>
#include <springs/spring_list.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace springs::scenes {

/// The net and the marble. Normalised units, read as SI (m, kg, s) with g = 9.81: a 3 m x 3 m
/// net of 31 x 31 particles, 10 cm apart, 5 g each (4.2 kg free), pulled 10 % below its spacing
/// so that it is taut from the start (a net at its rest length has no transverse stiffness), and
/// a 1 kg marble of radius 25 cm dropped from 1.5 m: it sags the net about a third of its
/// half-width and bounces four or five times before it settles. The springs' damping kd acts on
/// the stretch rate only, which a taut net's transverse waves barely change; the air drag c
/// (rate c/m = 2/s on the net, 0.01/s on the marble) is what calms those waves. "Up" is +y; the
/// net lies in the x-z plane at y = 0.
struct NetDefinition {
  long n = 31;                 ///< particles along each side (n x n), >= 3
  double spacing = 0.1;        ///< h, rest distance between neighbours [length]
  double particle_mass = 0.005;///< mass of each net particle [mass]
  double ks = 150.0;           ///< spring constant of every spring [force/length]
  double kd = 0.3;             ///< damping constant of every spring [force time/length]
  double drag = 0.01;          ///< air drag c on every free particle, f = -c v [mass/time]
  double pretension = 0.1;     ///< rest length = (1 - pretension) x the built length, in [0, 1)
  double g = 9.81;             ///< gravity along -y [length/time^2]
  double marble_mass = 1.0;    ///< M [mass]
  double marble_radius = 0.25; ///< R [length]; at least the spacing (see MarbleDrop: no tunnelling)
  double drop_height = 1.5;    ///< height of the marble's lowest point above the net [length]
  double offset_x = 0.0;       ///< marble centre's x offset from the net centre [length]
  double offset_z = 0.0;       ///< its z offset [length]
  double restitution = 1.0;    ///< e of each marble-particle contact, in [0, 1]
  ContactRule contact = default_contact_rule;  ///< how a marble-particle contact is resolved (contact_rule.hpp; split-step)
};

/// The built scene: particles 0 .. n^2-1 are the net (row k of particle i + n k along z), the
/// border fixed (inverse mass 0); particle n^2 is the marble, with no springs. The springs are
/// the 2D object's pattern (structural and shear, figure 6), every rest length scaled by
/// 1 - pretension.
struct Net {
  ParticleSystem<3> system;
  SpringList springs;
  NetGrid grid;
  Index marble = 0;

  Index net_size() const { return grid.nx * grid.nz; }
  bool on_border(Index i, Index k) const { return i == 0 || k == 0 || i == grid.nx - 1 || k == grid.nz - 1; }
};

/// Checks a definition; throws std::invalid_argument naming the field, the value and the range.
inline void validate(const NetDefinition& d) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("net: " + what);
  };
  auto num = [](double v) { return std::to_string(v); };
  need(d.n >= 3, "need at least 3 x 3 particles, got n = " + std::to_string(d.n));
  need(d.spacing > 0.0 && std::isfinite(d.spacing), "spacing must be > 0, got " + num(d.spacing));
  need(d.particle_mass > 0.0 && std::isfinite(d.particle_mass), "particle mass must be > 0, got " + num(d.particle_mass));
  need(d.marble_mass > 0.0 && std::isfinite(d.marble_mass), "marble mass must be > 0, got " + num(d.marble_mass));
  need(d.marble_radius > 0.0 && std::isfinite(d.marble_radius), "marble radius must be > 0, got " + num(d.marble_radius));
  need(d.drag >= 0.0 && std::isfinite(d.drag), "drag must be >= 0, got " + num(d.drag));
  need(d.kd >= 0.0 && std::isfinite(d.kd), "kd must be >= 0, got " + num(d.kd));
  need(d.ks > 0.0 && std::isfinite(d.ks), "ks must be > 0, got " + num(d.ks));
  need(d.restitution >= 0.0 && d.restitution <= 1.0, "restitution must be in [0, 1], got " + num(d.restitution));
  need(d.pretension >= 0.0 && d.pretension < 1.0, "pre-tension must be in [0, 1), got " + num(d.pretension));
  const double side = static_cast<double>(d.n - 1) * d.spacing;
  need(2.0 * d.marble_radius < side, "the marble (diameter " + num(2.0 * d.marble_radius) +
                                         ") must be smaller than the net (side " + num(side) + ")");
  need(d.marble_radius >= d.spacing,
       "marble radius " + num(d.marble_radius) + " is below the spacing " + num(d.spacing) +
           ": it could slip between the particles (contact is with particles only); need radius >= spacing");
}

/// Builds the net centred on the origin and the marble above the point (offset_x, offset_z).
inline Net make_net(const NetDefinition& d) {
  validate(d);
  LatticeDefinition<2> ld;
  ld.counts = {d.n, d.n};
  ld.spacing = d.spacing;
  ld.ks = d.ks;
  ld.kd = d.kd;
  const double half = 0.5 * static_cast<double>(d.n - 1) * d.spacing;
  ld.origin = Vector2(-half, -half);
  Lattice<2> lat = make_lattice(ld);
  const Index count = lat.positions.rows();
  Net net;
  net.grid = NetGrid{0, d.n, d.n, -half, -half, d.spacing};
  net.marble = count;
  net.system.resize(count + 1, d.particle_mass);
  for (Index p = 0; p < count; ++p) net.system.x.row(p) << lat.positions(p, 0), 0.0, lat.positions(p, 1);
  for (Index k = 0; k < d.n; ++k) {
    for (Index i = 0; i < d.n; ++i) {
      if (net.on_border(i, k)) net.system.set_fixed(net.grid.index(i, k));
    }
  }
  for (auto& s : lat.springs) s.rest_length *= 1.0 - d.pretension;
  net.springs = SpringList::build(count + 1, lat.springs);
  net.system.set_mass(net.marble, d.marble_mass);
  net.system.x.row(net.marble) << d.offset_x, d.drop_height + d.marble_radius, d.offset_z;
  return net;
}

/// The net's field table (springs/io/describe.hpp).
template <class F>
void describe(F& f, const NetDefinition& d) {
  f.field("n", d.n, "1", "particles along each side");
  f.field("spacing", d.spacing, "length", "distance between neighbouring net particles as built");
  f.field("particle_mass", d.particle_mass, "mass", "mass of each net particle");
  f.field("ks", d.ks, "force/length", "spring constant");
  f.field("kd", d.kd, "force time/length", "spring damping constant");
  f.field("drag", d.drag, "mass/time", "air drag on every free particle");
  f.field("pretension", d.pretension, "1", "rest length = (1 - pretension) x built length");
  f.field("g", d.g, "length/time^2", "gravitational acceleration");
  f.field("marble_mass", d.marble_mass, "mass", "M, mass of the marble");
  f.field("marble_radius", d.marble_radius, "length", "R, radius of the marble");
  f.field("drop_height", d.drop_height, "length", "height of the marble's lowest point above the net");
  f.field("offset_x", d.offset_x, "length", "marble's x offset from the net centre");
  f.field("offset_z", d.offset_z, "length", "marble's z offset from the net centre");
  f.field("restitution", d.restitution, "1", "e of each marble-particle contact");
}

}  // namespace springs::scenes
