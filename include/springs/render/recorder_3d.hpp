#pragma once
/// \file recorder_3d.hpp
/// Recorder3D: draws a 3D scene (SceneView3D: particles as shaded spheres, springs coloured by
/// strain, other spheres such as a floor or a marble, lines such as a box's edges) through a
/// perspective camera, at the frame times of a FrameOutput or whenever the caller says.

#include <springs/render/frame_output.hpp>
#include <springs/render/camera.hpp>
#include <springs/render/renderer.hpp>
#include <springs/render/scene_view.hpp>

#include <filesystem>

namespace springs::render {

class Recorder3D {
 public:
  Recorder3D(const RendererSettings& renderer, const FrameOutputSettings& output, const std::filesystem::path& directory)
      : renderer_(renderer), output_(output, directory) {}

  /// How many frames fall due by simulation time t [time] (0 = nothing to draw): a caller with
  /// a view to set up asks first.
  long long due_frames(double t) { return output_.due_frames(t); }

  /// Draws and queues the frames due at simulation time t [time] through `camera` (none, one,
  /// or several copies of one image when a step spans several frame times).
  void capture(double t, const SceneView3D& view, const Camera3D& camera) {
    const long long due = output_.due_frames(t);
    if (due > 0) draw(view, camera, due);
  }

  /// Draws `view` now and queues it as the next `copies` frames (a caller that times its frames
  /// itself, like the event-driven gas).
  void draw(const SceneView3D& view, const Camera3D& camera, long long copies = 1) {
    renderer_.begin_frame(camera, output_.next_frame());
    if (view.segment_starts && view.segment_ends && view.segment_starts->rows() > 0) {
      renderer_.draw_segments(*view.segment_starts, *view.segment_ends, view.segment_colour, view.segment_width);
    }
    if (view.spheres && view.spheres->rows() > 0) {
      renderer_.draw_particles(*view.spheres, view.sphere_radius, view.sphere_colour);
    }
    if (view.springs && view.x) renderer_.draw_springs(*view.x, *view.springs, view.spring_width);
    if (view.x && view.x->rows() > 0 && view.particle_radius > 0.0) {
      renderer_.draw_particles(*view.x, view.particle_radius, view.particle_colour);
    }
    renderer_.end_raw_frame();
    output_.submit(copies, renderer_.last_frame_milliseconds());
  }

  /// Waits for the encoder and reports the frames (FrameOutput::finish).
  FramesReport finish(double run_seconds) { return output_.finish(run_seconds); }

 private:
  Renderer<3> renderer_;
  FrameOutput output_;
};

}  // namespace springs::render
