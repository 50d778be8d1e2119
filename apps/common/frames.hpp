#pragma once
/// \file frames.hpp
/// Frames for every app: the options (--frames, --fps, --playback-speed, --size, --supersample,
/// --video) and their check, and the apps' two recorders: the library's 2D and 3D recorders
/// (springs/render/recorder_2d.hpp, recorder_3d.hpp) set from the options, drawing offscreen
/// (OSMesa) at a frame rate in simulation time into OUT/frames.../frame_000000.png or a video.
/// A build without rendering has stand-ins that are never constructed (validate_frame_options
/// refuses --frames there), so the apps need no #if blocks.

#include "parameters.hpp"

#include <springs/render/camera.hpp>
#include <springs/render/frames_report.hpp>
#include <springs/render/scene_view.hpp>

#if SPRINGS_HAVE_RENDER
#include <springs/render/recorder_2d.hpp>
#include <springs/render/recorder_3d.hpp>
#endif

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

using render::CameraPlan2D;
using render::SceneView2D;
using render::SceneView3D;

#if SPRINGS_HAVE_RENDER

/// The renderer settings the frame options ask for.
inline render::RendererSettings renderer_settings(const FrameOptions& o) {
  render::RendererSettings s;
  s.width = o.width;
  s.height = o.height;
  s.supersample = static_cast<int>(o.supersample);
  return s;
}

/// The frames the options ask for: rate, playback speed, size, PNG files or a video.
inline render::FrameOutputSettings output_settings(const FrameOptions& o) {
  render::FrameOutputSettings s;
  s.fps = o.fps;
  s.speed = o.speed;
  s.width = o.width;
  s.height = o.height;
  s.video = o.video;
  return s;
}

/// A 2D scene's frames in `directory` (or the --video), as the options ask.
class FrameRecorder : public render::Recorder2D {
 public:
  FrameRecorder(const FrameOptions& o, const std::filesystem::path& directory, const CameraPlan2D& plan)
      : Recorder2D(renderer_settings(o), output_settings(o), directory, plan) {}
};

/// A 3D scene's frames in `directory` (or the --video), as the options ask.
class FrameRecorder3D : public render::Recorder3D {
 public:
  FrameRecorder3D(const FrameOptions& o, const std::filesystem::path& directory)
      : Recorder3D(renderer_settings(o), output_settings(o), directory) {}
};

#else

class FrameRecorder {
 public:
  FrameRecorder(const FrameOptions&, const std::filesystem::path&, const CameraPlan2D&) {
    throw std::logic_error("FrameRecorder: this build has no rendering");
  }
  void capture(double, const SceneView2D&) {}
  render::FramesReport finish(double) { return {}; }
};

class FrameRecorder3D {
 public:
  FrameRecorder3D(const FrameOptions&, const std::filesystem::path&) {
    throw std::logic_error("FrameRecorder3D: this build has no rendering");
  }
  long long due_frames(double) { return 0; }
  void capture(double, const SceneView3D&, const render::Camera3D&) {}
  void draw(const SceneView3D&, const render::Camera3D&, long long = 1) {}
  render::FramesReport finish(double) { return {}; }
};

#endif

}  // namespace springs::app
