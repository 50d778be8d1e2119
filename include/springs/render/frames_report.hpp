#pragma once
/// \file frames_report.hpp
/// FramesReport: the frames a recorder wrote and what drawing and writing them cost, a
/// described result (springs/io/describe.hpp). Plain data, no OpenGL.

#include <string>

namespace springs::render {

/// The frames written and what they cost.
struct FramesReport {
  std::string directory;     ///< the PNG frames' folder (empty for a video)
  std::string video;         ///< the video file (empty for PNG frames)
  long frames = 0;
  double fps = 0.0, speed = 0.0;
  double draw_ms_per_frame = 0.0;    ///< drawing on the simulation thread [ms]
  double worker_ms_per_frame = 0.0;  ///< PNG encoding per encoder thread, or writing to ffmpeg's pipe [ms]
  double wait_ms_total = 0.0;        ///< the simulation thread blocked on a full pool [ms]
  double finish_ms = 0.0;            ///< writing what was still queued after the run [ms]
  double share_of_run = 0.0;         ///< share of the run's wall time spent drawing or waiting [1]
};

template <class F>
void describe(F& f, const FramesReport& r) {
  f.field("directory", r.directory, "", "folder of the PNG frames (empty for a video)");
  f.field("video", r.video, "", "the video file (empty for PNG frames)");
  f.field("frames", r.frames, "1", "frames written");
  f.field("fps", r.fps, "1/s", "frames per second of video");
  f.field("speed", r.speed, "time/s", "simulation time shown per second of video");
  f.field("draw_ms_per_frame", r.draw_ms_per_frame, "ms", "drawing time per frame on the simulation thread");
  f.field("worker_ms_per_frame", r.worker_ms_per_frame, "ms",
          "the workers' time per frame: PNG encoding on an encoder thread, or writing to ffmpeg's pipe");
  f.field("wait_ms_total", r.wait_ms_total, "ms", "time the simulation thread waited for a free frame");
  f.field("finish_ms", r.finish_ms, "ms", "writing what was still queued after the run");
  f.field("share_of_run_on_simulation_thread", r.share_of_run, "1", "share of the run's wall time drawing or waiting");
}

}  // namespace springs::render
