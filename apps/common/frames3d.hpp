#pragma once
/// \file frames3d.hpp
/// The frames of a 3D slide (bonus1_slide3d): a perspective camera that follows the object from
/// behind, beside and above, the floor's spheres shaded (cylinders as lines along their tops),
/// the springs coloured by strain and the particles as shaded spheres.

#include "frames.hpp"

#include <springs/colliders/circle_surface.hpp>
#include <springs/colliders/sphere_floor.hpp>
#include <springs/scenes/sliding_object.hpp>

namespace springs::app {

/// The on_step observer of a 3D slide that draws its frames (none without a recorder).
class SlideFrames3D {
 public:
  /// `object_size` is the object's largest extent [length], `particle_radius` the drawn one [length].
  SlideFrames3D(FrameRecorder3D* recorder, double object_size, double particle_radius) : recorder_(recorder) {
    offset_ = Vector3(-0.9, 0.8, 1.1) * (1.6 * object_size);
    camera_.up = Vector3(0.0, 1.0, 0.0);
    camera_.vertical_fov_degrees = 40.0;
    camera_.far_distance = 50.0 * object_size;
    view_.particle_radius = particle_radius;
  }

  template <class Floor>
  void operator()(double t, const scenes::SlidingModel<3, Floor>& m) {
    if (!recorder_) return;
    const long long due = recorder_->due_frames(t);
    if (due == 0) return;
    const Vector3 centre = m.system.centre_of_mass();
    camera_.target = centre;
    camera_.eye = centre + offset_;
    view_.x = &m.system.x;
    view_.springs = &m.forces.template get<SpringForce>().springs;
    show_floor(m.colliders.template get<Floor>(), centre);
    recorder_->draw(view_, camera_, due);
  }

 private:
  void show_floor(const SphereFloor& f, const Vector3&) {
    if (spheres_.rows() != f.size()) {
      spheres_.resize(f.size(), 3);
      for (Index k = 0; k < f.size(); ++k) {
        spheres_.row(k) << f.centre_x[static_cast<std::size_t>(k)], f.centre_y, f.centre_z[static_cast<std::size_t>(k)];
      }
    }
    view_.spheres = &spheres_;
    view_.sphere_radius = f.radius;
  }
  /// Cylinders along z: a line along each top, 10 R either side of the object.
  void show_floor(const CircleSurface& f, const Vector3& centre) {
    starts_.resize(f.size(), 3);
    ends_.resize(f.size(), 3);
    const double half = 10.0 * f.radius;
    for (Index k = 0; k < f.size(); ++k) {
      const double x = f.centre_x[static_cast<std::size_t>(k)];
      starts_.row(k) << x, f.top(), centre[2] - half;
      ends_.row(k) << x, f.top(), centre[2] + half;
    }
    view_.segment_starts = &starts_;
    view_.segment_ends = &ends_;
    view_.segment_width = 3.0;
  }

  FrameRecorder3D* recorder_;
  render::Camera3D camera_;
  SceneView3D view_;
  Vector3 offset_ = Vector3::Zero();
  Matrix3 spheres_, starts_, ends_;
};

}  // namespace springs::app
