#pragma once
/// \file recorder_2d.hpp
/// Recorder2D: draws a 2D scene (SceneView2D: particles, springs coloured by strain, extra
/// lines, a row of rigid circles) at the frame times of a FrameOutput, with a camera that
/// follows the particles along x or fits everything seen so far (CameraPlan2D).

#include <springs/render/frame_output.hpp>
#include <springs/render/renderer.hpp>
#include <springs/render/scene_view.hpp>
#include <springs/types.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace springs::render {

class Recorder2D {
 public:
  Recorder2D(const RendererSettings& renderer, const FrameOutputSettings& output, const std::filesystem::path& directory,
             const CameraPlan2D& plan)
      : renderer_(renderer), output_(output, directory), plan_(plan) {}

  /// Draws and queues the frames due at simulation time t [time] (none, one, or several copies
  /// of one image when a step spans several frame times).
  void capture(double t, const SceneView2D& view) {
    const long long due = output_.due_frames(t);
    if (due == 0) return;
    aim(view);
    renderer_.begin_frame(camera_, output_.next_frame());
    if (view.circle_x && !view.circle_x->empty()) {
      circles_.resize(static_cast<Index>(view.circle_x->size()), 2);
      for (Index k = 0; k < circles_.rows(); ++k) circles_.row(k) << (*view.circle_x)[static_cast<std::size_t>(k)], view.circle_y;
      renderer_.draw_static_circles(circles_, view.circle_radius, colours::obstacle);
    }
    if (view.springs) renderer_.draw_springs(*view.x, *view.springs, 2.0);
    if (view.edges && !view.edges->empty()) {
      const auto& edges = *view.edges;
      starts_.resize(static_cast<Index>(edges.size()), 2);
      ends_.resize(starts_.rows(), 2);
      for (std::size_t k = 0; k < edges.size(); ++k) {
        starts_.row(static_cast<Index>(k)) = view.x->row(edges[k].first);
        ends_.row(static_cast<Index>(k)) = view.x->row(edges[k].second);
      }
      renderer_.draw_segments(starts_, ends_, colours::relaxed, 2.0);
    }
    const double radius = std::max(view.particle_radius, view.min_particle_pixels * camera_.world_per_pixel(renderer_.height()));
    renderer_.draw_particles(*view.x, radius, colours::particle);
    renderer_.end_raw_frame();
    output_.submit(due, renderer_.last_frame_milliseconds());
  }

  /// Waits for the encoder and reports the frames (FrameOutput::finish).
  FramesReport finish(double run_seconds) { return output_.finish(run_seconds); }

 private:
  void aim(const SceneView2D& view) {
    const Matrix2& x = *view.x;
    if (plan_.follow_x) {
      // The centre snapped to whole output pixels (at most half a pixel off the mean), so that
      // the view moves by whole pixels and the renderer can reuse its band of static circles.
      camera_.half_height = plan_.half_height;
      const double pixels_per_length = renderer_.height() / (2.0 * plan_.half_height);
      camera_.centre = Vector2(std::round(x.col(0).mean() * pixels_per_length) / pixels_per_length, plan_.centre[1]);
      return;
    }
    // Fit the union of every frame's particles so far: the view only ever zooms out.
    const Vector2 lo = x.colwise().minCoeff(), hi = x.colwise().maxCoeff();
    if (!seen_) {
      seen_min_ = lo;
      seen_max_ = hi;
      seen_ = true;
    } else {
      seen_min_ = seen_min_.cwiseMin(lo);
      seen_max_ = seen_max_.cwiseMax(hi);
    }
    camera_.fit(seen_min_, seen_max_, plan_.margin, renderer_.aspect());
  }

  Renderer<2> renderer_;
  FrameOutput output_;
  CameraPlan2D plan_;
  Camera2D camera_;
  bool seen_ = false;
  Vector2 seen_min_ = Vector2::Zero(), seen_max_ = Vector2::Zero();
  Matrix2 circles_, starts_, ends_;
};

}  // namespace springs::render
