#pragma once
/// \file gas_frames.hpp
/// GasFrameRecorder: 3D shaded frames of the hard-sphere gas in its (shrinking) box for
/// bonus3_gas, as OUT/frames_<part>/frame_NNNNNN.png (or a video). The scene is drawn in units
/// of the initial box side (OpenGL works in single precision, and the gas's lengths are ~1e-8 m);
/// molecules of 4e-10 m in a box of ~1e-8 m would be a few pixels, so they are drawn
/// `radius_scale` times larger (the frames' report says so).

#include "frames.hpp"

#include <springs/event_driven/hard_sphere_gas.hpp>

#include <filesystem>

namespace springs::app {

/// The gas's frames report: the frames, and how much larger than true its spheres are drawn.
struct GasFramesReport : render::FramesReport {
  double radius_scale = 1.0;  ///< spheres drawn this many times their radius [1]
};

template <class F>
void describe(F& f, const GasFramesReport& r) {
  describe(f, static_cast<const render::FramesReport&>(r));
  f.field("sphere_radius_drawn_times_true", r.radius_scale, "1", "spheres drawn this many times their radius");
}

class GasFrameRecorder {
 public:
  /// Frames of a gas whose box starts with side `unit` [m]; spheres drawn radius_scale times larger.
  GasFrameRecorder(const FrameOptions& options, const std::filesystem::path& directory, double unit, double radius_scale)
      : recorder_(options, directory), unit_(unit), radius_scale_(radius_scale) {
    camera_.target = Vector3::Zero();
    camera_.eye = Vector3(1.1, -2.0, 0.9);
    camera_.up = Vector3(0.0, 0.0, 1.0);
    camera_.vertical_fov_degrees = 35.0;
    camera_.near_distance = 0.1;
    camera_.far_distance = 10.0;
    edges_from_.resize(12, 3);
    edges_to_.resize(12, 3);
    view_.x = &x_;
    view_.particle_colour = render::Colour{200, 95, 45};
    view_.segment_starts = &edges_from_;
    view_.segment_ends = &edges_to_;
  }

  /// Draws the gas at its current time (the gas experiment times its frames) and queues the image.
  void draw(const event_driven::HardSphereGas<3>& gas) {
    gas.positions(x_);
    x_ /= unit_;
    const double t = gas.time();
    const auto& box = gas.box();
    // The 12 edges of the box.
    Index k = 0;
    for (int d = 0; d < 3; ++d) {
      const int a = (d + 1) % 3, b = (d + 2) % 3;
      for (int corner = 0; corner < 4; ++corner) {
        Vector3 p, q;
        p[a] = q[a] = (corner & 1 ? box.upper_at(a, t) : box.lower_at(a, t)) / unit_;
        p[b] = q[b] = (corner & 2 ? box.upper_at(b, t) : box.lower_at(b, t)) / unit_;
        p[d] = box.lower_at(d, t) / unit_;
        q[d] = box.upper_at(d, t) / unit_;
        edges_from_.row(k) = p;
        edges_to_.row(k) = q;
        ++k;
      }
    }
    view_.particle_radius = radius_scale_ * gas.radius() / unit_;
    recorder_.draw(view_, camera_);
  }

  /// Waits for the encoder; the frames' report, with the drawn radius scale.
  GasFramesReport finish(double run_seconds) {
    GasFramesReport r;
    static_cast<render::FramesReport&>(r) = recorder_.finish(run_seconds);
    r.radius_scale = radius_scale_;
    return r;
  }

 private:
  FrameRecorder3D recorder_;
  render::Camera3D camera_;
  SceneView3D view_;
  double unit_;
  double radius_scale_;
  Matrix3 x_, edges_from_, edges_to_;
};

}  // namespace springs::app
