#pragma once
/// \file frame_output.hpp
/// FrameOutput: where a recorder's drawn frames go. A frame clock in simulation time (a frame
/// every speed/fps of simulated time), and either numbered PNG files through a FrameSink
/// (resolved and encoded on its worker threads, so the simulation thread only draws) or one MP4
/// through a VideoSink (raw frames piped to ffmpeg; no frame folder). finish() reports the
/// frames and their timings (FramesReport).

#include <springs/render/frame_clock.hpp>
#include <springs/render/frames_report.hpp>
#include <springs/render/frame_sink.hpp>
#include <springs/render/video_sink.hpp>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

namespace springs::render {

/// What the frames are to be.
struct FrameOutputSettings {
  double fps = 30.0;         ///< frames per second of video [1/s]
  double speed = 1.0;        ///< simulation time shown per second of video [time/s]
  int width = 1280;          ///< [pixels]
  int height = 720;          ///< [pixels]
  std::string video;         ///< an .mp4 path: one video through ffmpeg instead of PNG files
};

class FrameOutput {
 public:
  /// PNG frames in `directory` (created if needed), or the settings' video.
  FrameOutput(const FrameOutputSettings& settings, const std::filesystem::path& directory)
      : clock_(settings.fps, settings.speed) {
    if (settings.video.empty()) {
      sink_.emplace(directory.string());
    } else {
      video_.emplace(settings.video, settings.width, settings.height, settings.fps);
    }
  }

  /// How many frames fall due by simulation time t [time] (0 = nothing to draw).
  long long due_frames(double t) { return clock_.due_frames(t); }

  /// The frame to draw the next image into (Renderer::begin_frame(camera, frame)): a free frame
  /// of the FrameSink's or the VideoSink's pool.
  RawFrame& next_frame() { return video_ ? video_->acquire() : sink_->acquire(); }

  /// Writes `copies` copies of the image drawn into next_frame() (several when a step spans
  /// several frame times); `draw_ms` is what drawing it took [ms].
  void submit(long long copies, double draw_ms) {
    if (video_) {
      video_->submit(copies, draw_ms);
    } else {
      sink_->submit(copies, draw_ms);
    }
  }

  /// Waits for the encoder and reports the frames; `run_seconds` is the wall time of the whole
  /// run, for the share that drawing and waiting for the encoder took.
  FramesReport finish(double run_seconds) {
    const auto t0 = std::chrono::steady_clock::now();
    if (video_) {
      video_->finish();
    } else {
      sink_->finish();
    }
    FramesReport r;
    r.finish_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const FrameTimings t = video_ ? video_->timings() : sink_->timings();
    if (video_) {
      r.video = video_->path().string();
    } else {
      r.directory = sink_->directory();
    }
    r.frames = static_cast<long>(t.frames);
    r.fps = clock_.fps();
    r.speed = clock_.speed();
    r.draw_ms_per_frame = t.draw_per_frame();
    r.worker_ms_per_frame = t.encode_per_frame();
    r.wait_ms_total = t.wait_milliseconds;
    r.share_of_run = run_seconds > 0.0 ? (t.draw_milliseconds + t.wait_milliseconds) / (1000.0 * run_seconds) : 0.0;
    return r;
  }

 private:
  FrameClock clock_;
  std::optional<FrameSink> sink_;    ///< PNG frames, or
  std::optional<VideoSink> video_;   ///< a video
};

}  // namespace springs::render
