#pragma once
/// \file frame_sink.hpp
/// FrameSink: writes numbered PNG frames from a background thread, and times drawing and encoding.
/// Includes frame_clock.hpp, which decides when a frame is due.

#include <springs/render/frame_clock.hpp>
#include <springs/render/image.hpp>
#include <springs/render/png_writer.hpp>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace springs::render {

/// Totals a FrameSink has measured; divide by `frames` for per-frame figures.
struct FrameTimings {
  long long frames = 0;            ///< frames pushed
  long long frames_written = 0;    ///< frames encoded and written so far
  double draw_milliseconds = 0.0;  ///< drawing time reported with push() [milliseconds]
  double encode_milliseconds = 0.0;  ///< PNG encoding and writing on the worker [milliseconds]
  double wait_milliseconds = 0.0;    ///< time push() blocked on a full queue [milliseconds]

  double draw_per_frame() const { return frames > 0 ? draw_milliseconds / frames : 0.0; }
  double encode_per_frame() const { return frames_written > 0 ? encode_milliseconds / frames_written : 0.0; }
};

/// Writes the images pushed to it as DIRECTORY/frame_000000.png, frame_000001.png, ... The PNG
/// encoding runs on `encoder_threads` worker threads (2 by default: with the drawing thread they
/// keep both cores of a small machine busy); push() copies the image into one of
/// `queue_capacity` preallocated slots and returns at once, blocking only while the next slot
/// still waits to be encoded. An error on a worker (say a full disk) is rethrown by the next
/// push() or finish().
///
/// push() and finish() are meant for one thread (the simulation's). The destructor finishes too,
/// but as it must not throw it only prints a pending worker error to std::cerr: call finish()
/// to see errors.
class FrameSink {
 public:
  /// Creates `directory` (and its parents) if needed. `queue_capacity` >= 1 images wait at most;
  /// `compression_level` is the PngEncoder level, in [0, max_png_compression_level].
  explicit FrameSink(std::string directory, int queue_capacity = 4,
                     int compression_level = default_png_compression_level, int encoder_threads = 2)
      : directory_(std::move(directory)), compression_level_(compression_level) {
    if (encoder_threads < 1) {
      throw std::invalid_argument("FrameSink: need at least one encoder thread, got " +
                                  std::to_string(encoder_threads));
    }
    if (queue_capacity < 1) {
      throw std::invalid_argument("FrameSink: queue capacity must be at least 1, got " +
                                  std::to_string(queue_capacity));
    }
    if (compression_level < 0 || compression_level > max_png_compression_level) {
      throw std::invalid_argument("FrameSink: compression level must be in [0, " +
                                  std::to_string(max_png_compression_level) + "], got " +
                                  std::to_string(compression_level));
    }
    std::error_code error;
    std::filesystem::create_directories(directory_, error);
    if (error || !std::filesystem::is_directory(directory_)) {
      throw std::runtime_error("FrameSink: cannot create the frame directory '" + directory_ + "'" +
                               (error ? ": " + error.message() : std::string()));
    }
    slots_.resize(static_cast<std::size_t>(std::max(queue_capacity, encoder_threads)));
    for (int k = 0; k < encoder_threads; ++k) workers_.emplace_back([this] { run(); });
  }

  FrameSink(const FrameSink&) = delete;
  FrameSink& operator=(const FrameSink&) = delete;

  ~FrameSink() {
    try {
      finish();
    } catch (const std::exception& error) {
      std::cerr << "FrameSink: " << error.what() << '\n';
    }
  }

  /// Queues `image` as the next frame; `draw_milliseconds` is the time it took to draw
  /// [milliseconds], summed into timings(). Rethrows a worker error; throws std::logic_error after
  /// finish().
  void push(const Image& image, double draw_milliseconds = 0.0) {
    std::unique_lock<std::mutex> lock(mutex_);
    rethrow_worker_error();
    if (finished_) throw std::logic_error("FrameSink: push() after finish()");
    const auto wait_start = std::chrono::steady_clock::now();
    slot_freed_.wait(lock, [this] { return slots_[next_fill_].state == SlotState::free || worker_error_; });
    timings_.wait_milliseconds += milliseconds_since(wait_start);
    rethrow_worker_error();
    // A free slot is nobody else's: the workers only touch queued slots.
    Slot& slot = slots_[next_fill_];
    lock.unlock();
    slot.image = image;  // same size as last time: copies without allocating
    lock.lock();
    slot.frame = timings_.frames++;
    slot.state = SlotState::queued;
    next_fill_ = (next_fill_ + 1) % slots_.size();
    timings_.draw_milliseconds += draw_milliseconds;
    frame_queued_.notify_one();
  }

  /// Waits until every queued frame is written, stops the worker and rethrows its error if any.
  /// Later calls return at once (or rethrow the same error).
  void finish() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      finished_ = true;
    }
    frame_queued_.notify_all();
    for (auto& w : workers_) {
      if (w.joinable()) w.join();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    rethrow_worker_error();
  }

  /// A snapshot of the timings so far.
  FrameTimings timings() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return timings_;
  }

  const std::string& directory() const { return directory_; }

  /// Path of frame `index`: DIRECTORY/frame_NNNNNN.png with six digits.
  std::string frame_path(long long index) const {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06lld.png", index);
    return (std::filesystem::path(directory_) / name).string();
  }

 private:
  enum class SlotState { free, queued, encoding };
  struct Slot {
    Image image;
    long long frame = 0;
    SlotState state = SlotState::free;
  };

  static double milliseconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }

  void rethrow_worker_error() {
    if (worker_error_) std::rethrow_exception(worker_error_);
  }

  /// A worker: takes the oldest queued slot, encodes it outside the lock, then frees it. Several
  /// workers encode different frames at once; each frame has its own file, so their order of
  /// completion does not matter.
  void run() {
    PngEncoder encoder(compression_level_);  // level checked by the constructor: does not throw
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      frame_queued_.wait(lock, [this] { return slots_[next_take_].state == SlotState::queued || finished_ || worker_error_; });
      if (worker_error_) return;
      if (slots_[next_take_].state != SlotState::queued) return;  // finished and drained
      Slot& slot = slots_[next_take_];
      slot.state = SlotState::encoding;
      next_take_ = (next_take_ + 1) % slots_.size();
      lock.unlock();
      const auto start = std::chrono::steady_clock::now();
      std::exception_ptr error;
      try {
        encoder.write(frame_path(slot.frame), slot.image);
      } catch (...) {
        error = std::current_exception();
      }
      const double elapsed = milliseconds_since(start);
      lock.lock();
      slot.state = SlotState::free;
      if (error) {
        if (!worker_error_) worker_error_ = error;
        slot_freed_.notify_all();
        frame_queued_.notify_all();
        return;
      }
      timings_.encode_milliseconds += elapsed;
      ++timings_.frames_written;
      slot_freed_.notify_all();
    }
  }

  std::string directory_;
  int compression_level_;
  std::vector<Slot> slots_;    ///< ring buffer, filled and taken in order
  std::size_t next_fill_ = 0;  ///< the slot push() fills next
  std::size_t next_take_ = 0;  ///< the slot a worker takes next
  bool finished_ = false;
  std::exception_ptr worker_error_;
  FrameTimings timings_;
  mutable std::mutex mutex_;
  std::condition_variable frame_queued_;
  std::condition_variable slot_freed_;
  std::vector<std::thread> workers_;  ///< last member: start after, and are joined before, everything they use
};

}  // namespace springs::render
