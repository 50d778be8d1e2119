#pragma once
/// \file marble_net.hpp
/// The marble drop's model (bonus exercise 2, section 3.7): the net and the marble of net.hpp
/// with their forces (springs, gravity, air drag) and the marble's contact with the net.

#include <springs/colliders/collider_set.hpp>
#include <springs/colliders/marble_contact.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/linear_drag.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/model.hpp>
#include <springs/scenes/net.hpp>

#include <vector>

namespace springs::scenes {

using MarbleNetModel = Model<3, ForceSet<SpringForce, Gravity, LinearDrag>, ColliderSet<MarbleContact>>;

/// The built drop: the model with the marble's contact, and the net's layout.
struct MarbleNetScene {
  MarbleNetModel model;
  Net net;
  std::vector<Index> fixed;  ///< indices of the fixed border particles
};

/// Builds the net of `d` (make_net) into a model: Eq. (5) springs, gravity g along -y, the air
/// drag, and the marble's contact with restitution e under the contact rule d.contact, whose
/// lookup box reaches `margin` sideways beyond the marble [length] (0: three spacings).
inline MarbleNetScene make_marble_net(const NetDefinition& d, double margin) {
  MarbleNetScene sc;
  sc.net = make_net(d);
  MarbleContact contact;
  contact.marble = sc.net.marble;
  contact.radius = d.marble_radius;
  contact.restitution = d.restitution;
  contact.rule = d.contact;
  contact.grid = sc.net.grid;
  contact.margin = margin > 0.0 ? margin : 3.0 * d.spacing;
  SpringForce springs;
  springs.springs = sc.net.springs;
  sc.model.system = sc.net.system;
  sc.model.forces = ForceSet<SpringForce, Gravity, LinearDrag>(springs, Gravity{d.g}, LinearDrag{d.drag});
  sc.model.colliders = ColliderSet<MarbleContact>(contact);
  for (Index p = 0; p < sc.net.net_size(); ++p) {
    if (sc.model.system.is_fixed(p)) sc.fixed.push_back(p);
  }
  return sc;
}

}  // namespace springs::scenes
