#pragma once
/// \file frame_clock.hpp
/// FrameClock: which simulation times get a video frame.

#include <cmath>
#include <stdexcept>
#include <string>

namespace springs::render {

/// Frames of a video played at `fps` frames per second and `speed` times real time show the
/// simulation at times t_k = k speed / fps, k = 0, 1, 2, ..., whatever the time step. Call
/// due_frames(t) once per step with the current simulation time; it says how many frame times have
/// passed since the previous call (0 or 1 when dt <= speed / fps; more when the step is longer, in
/// which case the app writes the same image that many times to keep the playback speed).
class FrameClock {
 public:
  /// `fps` [frames per second of playback] > 0; `speed` [simulation time per second of playback]
  /// > 0, so 0.5 plays in slow motion at half speed.
  explicit FrameClock(double fps = 30.0, double speed = 1.0) : fps_(fps), speed_(speed) {
    if (!(fps > 0.0) || !std::isfinite(fps)) {
      throw std::invalid_argument("FrameClock: fps must be positive, got " + std::to_string(fps));
    }
    if (!(speed > 0.0) || !std::isfinite(speed)) {
      throw std::invalid_argument("FrameClock: speed must be positive, got " + std::to_string(speed));
    }
  }

  double fps() const { return fps_; }      ///< [frames per second of playback]
  double speed() const { return speed_; }  ///< [simulation time per second of playback]

  /// Simulation time between two frames, speed / fps [time].
  double interval() const { return speed_ / fps_; }

  /// Simulation time of the next frame, next_frame() interval() [time].
  double next_time() const { return static_cast<double>(next_frame_) * interval(); }

  /// Index of the next frame to be taken; also the number of frames taken so far.
  long long next_frame() const { return next_frame_; }

  /// Number of frames due at simulation time `t` [time] since the last call, i.e. of the frame
  /// times t_k <= t not yet taken; they count as taken. A frame time within a relative 1e-9 of an
  /// interval after t counts as reached, so t accumulated as a sum of steps does not miss it by
  /// rounding.
  long long due_frames(double t) {
    const double tolerance = 1e-9;  // [intervals]
    const double position = t / interval() + tolerance;
    if (!(position >= static_cast<double>(next_frame_))) return 0;
    const long long last_due = static_cast<long long>(std::floor(position));
    const long long count = last_due - next_frame_ + 1;
    next_frame_ = last_due + 1;
    return count;
  }

  /// Whether at least one frame is due at `t` [time]; takes them all (see due_frames).
  bool due(double t) { return due_frames(t) > 0; }

 private:
  double fps_;
  double speed_;
  long long next_frame_ = 0;
};

}  // namespace springs::render
