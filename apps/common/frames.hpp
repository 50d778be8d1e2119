#pragma once
/// \file frames.hpp
/// Frames for every app: the options (--frames, --fps, --playback-speed, --size, --supersample), and a
/// FrameRecorder that draws a 2D scene offscreen (OSMesa) at a frame rate in simulation time and
/// hands the images to a background PNG encoder, as OUT/frames.../frame_000000.png for ffmpeg.

#include "parameters.hpp"

#include "json.hpp"
#include <springs/spring_list.hpp>
#include <springs/types.hpp>

#if SPRINGS_HAVE_RENDER
#include <springs/render/frame_clock.hpp>
#include <springs/render/frame_sink.hpp>
#include <springs/render/renderer.hpp>
#include <springs/render/video_sink.hpp>
#endif

#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <unistd.h>

namespace springs::app {

/// What the frame options ask for. Frames are off unless --frames is given.
struct FrameOptions {
  bool enabled = false;           ///< write PNG frames
  double fps = 30.0;              ///< frames per second of video [1/s]
  double speed = 1.0;             ///< simulation time shown per second of video [time/s]
  std::string size = "1280x720";  ///< frame size WxH [pixels]
  long supersample = 1;           ///< supersampling per axis (1 = off; 2D edges are smoothed anyway)
  int width = 1280, height = 720; ///< parsed from size
  std::string video;              ///< --video FILE.mp4: frames piped to ffmpeg instead of PNG files
};

/// Width and height [pixels] from "WxH" (the size rule of numbers.hpp), each even and in
/// [16, 7680]; throws InvalidValue.
inline std::pair<int, int> parse_frame_size(const std::string& text) {
  const std::string allowed = "WxH, each even and in [16, 7680]";
  const auto [w, h] = parse_size(text, allowed);
  if (w < 16 || h < 16 || w > 7680 || h > 7680 || w % 2 || h % 2) {
    throw InvalidValue("value " + shown_text(text) + " is not allowed (allowed: " + allowed + ")");
  }
  return {static_cast<int>(w), static_cast<int>(h)};
}

inline void add_frame_options(Parameters& p, FrameOptions& f) {
  p.add_flag("frames", f.enabled, "write PNG frames (OSMesa) to OUT/frames*/frame_NNNNNN.png for tools/make_video.sh");
  p.add("fps", f.fps, "frame rate of the video", "frames/s", Range::closed(1, 240));
  p.add("playback-speed", f.speed, "simulation time shown per second of video", "time/s", Range::positive(1e6));
  p.add_text("size", f.size, "frame size WxH in pixels, each even and in [16, 7680]",
             [](const std::string& text) { parse_frame_size(text); });
  p.add("supersample", f.supersample, "anti-aliasing factor per axis (1 = off)", "1", Range::closed(1, 4));
  p.add_optional_text("video", f.video, "write the frames as one H.264 video FILE.mp4 through ffmpeg instead of PNG files");
}

/// Whether `program` is an executable file in a directory of PATH.
inline bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  for (std::size_t begin = 0; begin <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
    const std::filesystem::path candidate = std::filesystem::path(dirs.substr(begin, end - begin)) / program;
    std::error_code ec;
    if (end > begin && std::filesystem::is_regular_file(candidate, ec) && access(candidate.c_str(), X_OK) == 0) return true;
    begin = end + 1;
  }
  return false;
}

/// Checks the frame options (before any output is written): the size, and that this build can
/// render at all.
inline void validate_frame_options(FrameOptions& f) {
  try {
    std::tie(f.width, f.height) = parse_frame_size(f.size);
  } catch (const InvalidValue& e) {
    throw UsageError(std::string("option --size: ") + e.what());
  }
  if (!f.video.empty()) {
    const std::filesystem::path video(f.video);
    if (video.extension() != ".mp4" || video.stem().empty()) {
      throw UsageError("option --video: value '" + f.video + "' is not allowed (allowed: a file name ending in .mp4)");
    }
    if (!on_path("ffmpeg")) {
      throw UsageError("option --video: ffmpeg was not found on PATH (install it with tools/install-deps.sh, or "
                       "write PNG frames with --frames)");
    }
    f.enabled = true;
  }
#if !SPRINGS_HAVE_RENDER
  if (f.enabled) {
    throw UsageError("option --frames: this build has no rendering (OSMesa and libpng were not found when it was "
                     "configured); install them with tools/install-deps.sh and reconfigure");
  }
#endif
}

/// What to draw in one 2D frame: plain views of the app's data, valid for the call.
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

#if SPRINGS_HAVE_RENDER

/// The renderer settings the frame options ask for.
inline render::RendererSettings renderer_settings(const FrameOptions& o) {
  render::RendererSettings s;
  s.width = o.width;
  s.height = o.height;
  s.supersample = static_cast<int>(o.supersample);
  return s;
}

/// Creates a frame folder; throws with the path on failure.
inline std::string make_frame_directory(const std::filesystem::path& d) {
  std::error_code ec;
  std::filesystem::create_directories(d, ec);
  if (ec) throw std::runtime_error("cannot create frame folder " + d.string() + ": " + ec.message());
  return d.string();
}

/// Where an app's drawn frames go, shared by every recorder (2D here, the 3D ones beside the
/// apps): the frame clock (frame times in simulation time), and either PNG files through a
/// FrameSink (resolved and encoded on its worker threads, so the simulation thread only draws)
/// or, with --video, one MP4 through a VideoSink (raw frames piped to ffmpeg; no frame folder).
/// A recorder draws into next_frame() and then calls submit() (no copy on its thread), or
/// pushes a finished Image.
class FrameOutput {
 public:
  FrameOutput(const FrameOptions& options, const std::filesystem::path& directory)
      : clock_(options.fps, options.speed) {
    if (options.video.empty()) {
      sink_.emplace(make_frame_directory(directory));
    } else {
      video_.emplace(options.video, options.width, options.height, options.fps);
    }
  }

  /// How many frames fall due by simulation time t [time] (0 = nothing to draw).
  long long due_frames(double t) { return clock_.due_frames(t); }

  /// The frame to draw the next image into (Renderer::begin_frame(camera, frame)): a free frame
  /// of the FrameSink's or the VideoSink's pool.
  render::RawFrame& next_frame() { return video_ ? video_->acquire() : sink_->acquire(); }

  /// Writes `copies` copies of the image drawn into next_frame() (several when a step spans
  /// several frame times); `draw_ms` is what drawing it took [ms].
  void submit(long long copies, double draw_ms) {
    if (video_) {
      video_->submit(copies, draw_ms);
    } else {
      sink_->submit(copies, draw_ms);
    }
  }

  /// Writes `copies` copies of one drawn image (several when a step spans several frame times);
  /// `draw_ms` is what drawing it took [ms].
  void push(const render::Image& image, long long copies, double draw_ms) {
    if (video_) {
      video_->push(image, copies, draw_ms);
      return;
    }
    for (long long k = 0; k < copies; ++k) sink_->push(image, k == 0 ? draw_ms : 0.0);
  }

  /// Waits for the encoder and returns the timings for summary.json; `run_seconds` is the wall
  /// time of the whole run, to report the share that drawing and waiting for the encoder took.
  Json finish(double run_seconds) {
    Json j = Json::object();
    const auto t0 = std::chrono::steady_clock::now();
    if (video_) {
      video_->finish();
    } else {
      sink_->finish();
    }
    const double finish_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const render::FrameTimings t = video_ ? video_->timings() : sink_->timings();
    if (video_) {
      j["video"] = video_->path().string();
    } else {
      j["directory"] = sink_->directory();
    }
    j["frames"] = static_cast<long>(t.frames);
    j["fps"] = clock_.fps();
    j["speed"] = clock_.speed();
    j["draw_ms_per_frame"] = t.draw_per_frame();
    // The workers' time per frame: PNG encoding on each encoder thread, or writing to ffmpeg's
    // pipe on the video writer thread (at ffmpeg's pace).
    j[video_ ? "pipe_ms_per_frame" : "encode_ms_per_frame"] = t.encode_per_frame();
    j["wait_ms_total"] = t.wait_milliseconds;  // the simulation thread blocked on a full pool
    j["finish_ms"] = finish_ms;                // writing what was still queued after the run
    j["share_of_run_on_simulation_thread"] =
        run_seconds > 0.0 ? (t.draw_milliseconds + t.wait_milliseconds) / (1000.0 * run_seconds) : 0.0;
    return j;
  }

 private:
  render::FrameClock clock_;
  std::optional<render::FrameSink> sink_;    ///< PNG frames, or
  std::optional<render::VideoSink> video_;   ///< --video
};

/// Draws a 2D scene (particles, springs, extra edges, rigid circles) at the frame times of a
/// FrameOutput, with a camera that follows the object or fits everything seen so far.
class FrameRecorder {
 public:
  FrameRecorder(const FrameOptions& options, const std::filesystem::path& directory, const CameraPlan2D& plan)
      : renderer_(renderer_settings(options)), output_(options, directory), plan_(plan) {}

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
      renderer_.draw_static_circles(circles_, view.circle_radius, render::colours::obstacle);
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
      renderer_.draw_segments(starts_, ends_, render::colours::relaxed, 2.0);
    }
    const double radius = std::max(view.particle_radius, view.min_particle_pixels * camera_.world_per_pixel(renderer_.height()));
    renderer_.draw_particles(*view.x, radius, render::colours::particle);
    renderer_.end_raw_frame();
    output_.submit(due, renderer_.last_frame_milliseconds());
  }

  /// Waits for the encoder and returns the timings for summary.json (FrameOutput::finish).
  Json finish(double run_seconds) { return output_.finish(run_seconds); }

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

  render::Renderer<2> renderer_;
  FrameOutput output_;
  CameraPlan2D plan_;
  render::Camera2D camera_;
  bool seen_ = false;
  Vector2 seen_min_ = Vector2::Zero(), seen_max_ = Vector2::Zero();
  Matrix2 circles_, starts_, ends_;
};

#else

/// Without OSMesa there are no frames: validate_frame_options() refuses --frames, so this is
/// never constructed; it keeps the apps free of #if blocks.
class FrameRecorder {
 public:
  FrameRecorder(const FrameOptions&, const std::filesystem::path&, const CameraPlan2D&) {
    throw std::logic_error("FrameRecorder: this build has no rendering");
  }
  void capture(double, const SceneView2D&) {}
  Json finish(double) { return Json(); }
};

#endif

}  // namespace springs::app
