#pragma once
/// \file springs.hpp
/// Umbrella header: the whole library (Eigen only). Rendering lives apart, in springs/render.

#include <springs/version.hpp>
#include <springs/types.hpp>
#include <springs/particle_system.hpp>
#include <springs/spring_list.hpp>
#include <springs/energies.hpp>
#include <springs/energy_guard.hpp>
#include <springs/diagnostics.hpp>
#include <springs/random.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/linear_drag.hpp>
#include <springs/forces/random_force.hpp>
#include <springs/colliders/collider_set.hpp>
#include <springs/colliders/circle_surface.hpp>
#include <springs/model.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/simulation.hpp>
#include <springs/simulation_error.hpp>
#include <springs/stability.hpp>
#include <springs/interrupt.hpp>
#include <springs/io/csv_writer.hpp>
#include <springs/io/output_file.hpp>
#include <springs/analysis/oscillation.hpp>
#include <springs/analysis/rotating_spring.hpp>
#include <springs/analysis/friction.hpp>
#include <springs/scenes/two_body.hpp>
#include <springs/scenes/three_particles.hpp>
#include <springs/scenes/lattice.hpp>
#include <springs/scenes/sliding_object.hpp>
