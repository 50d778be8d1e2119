#pragma once
/// \file scene_view.hpp
/// What a recorder draws, as plain views of the caller's data (no OpenGL here, so apps and
/// tests build these whether or not rendering is compiled in): SceneView2D with its
/// CameraPlan2D, and SceneView3D.

#include <springs/render/colour.hpp>
#include <springs/spring_list.hpp>
#include <springs/types.hpp>

#include <utility>
#include <vector>

namespace springs::render {

/// What to draw in one 2D frame: plain views of the caller's data, valid for the call.
struct SceneView2D {
  const Matrix2* x = nullptr;                          ///< particle positions [length]
  double particle_radius = 0.05;                       ///< drawn radius [length], at least min_particle_pixels
  double min_particle_pixels = 4.0;                    ///< smallest drawn radius [output pixels]
  const SpringList* springs = nullptr;                 ///< springs, coloured by strain
  const std::vector<std::pair<Index, Index>>* edges = nullptr;  ///< extra lines between particles (ex1's triangle)
  const std::vector<double>* circle_x = nullptr;       ///< rigid circle centres along x [length]
  double circle_y = 0.0;                               ///< their common height [length]
  double circle_radius = 0.0;                          ///< their radius [length]
};

/// How the 2D camera moves.
struct CameraPlan2D {
  bool follow_x = false;   ///< follow the particles' mean x (sliding objects); else fit everything seen so far
  Vector2 centre = Vector2::Zero();  ///< follow_x: the y of the image centre (x is followed) [length]
  double half_height = 1.0;          ///< follow_x: half the visible height [length]
  double margin = 0.3;               ///< fit: space around the particles [length]
};

/// What to draw in one 3D frame: plain views of the caller's data, valid for the call; a null
/// view is not drawn.
struct SceneView3D {
  const Matrix3* x = nullptr;               ///< particles [length]
  double particle_radius = 0.05;            ///< [length]; 0: the particles are not drawn, only their springs
  Colour particle_colour = colours::particle;
  const SpringList* springs = nullptr;      ///< springs between the particles, coloured by strain
  double spring_width = 2.0;                ///< [pixels]
  const Matrix3* spheres = nullptr;         ///< other spheres' centres (a floor, a marble) [length]
  double sphere_radius = 0.0;               ///< [length]
  Colour sphere_colour = colours::obstacle;
  const Matrix3* segment_starts = nullptr;  ///< lines from these points (a box's edges) [length]
  const Matrix3* segment_ends = nullptr;    ///< to these [length]
  double segment_width = 2.0;               ///< [pixels]
  Colour segment_colour = colours::obstacle;
};

}  // namespace springs::render
