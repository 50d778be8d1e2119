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
/// encoding runs on one worker thread; push() copies the image into one of `queue_capacity`
/// preallocated slots and returns at once, blocking only while every slot waits to be encoded.
/// An error on the worker (say a full disk) is rethrown by the next push() or finish().
///
/// push() and finish() are meant for one thread (the simulation's). The destructor finishes too,
/// but as it must not throw it only prints a pending worker error to std::cerr: call finish()
/// to see errors.
class FrameSink {
 public:
  /// Creates `directory` (and its parents) if needed. `queue_capacity` >= 1 images wait at most;
  /// `compression_level` is the zlib level of write_png.
  explicit FrameSink(std::string directory, int queue_capacity = 4,
                     int compression_level = default_png_compression_level)
      : directory_(std::move(directory)), compression_level_(compression_level) {
    if (queue_capacity < 1) {
      throw std::invalid_argument("FrameSink: queue capacity must be at least 1, got " +
                                  std::to_string(queue_capacity));
    }
    if (compression_level < 0 || compression_level > 9) {
      throw std::invalid_argument("FrameSink: compression level must be in [0, 9], got " +
                                  std::to_string(compression_level));
    }
    std::error_code error;
    std::filesystem::create_directories(directory_, error);
    if (error || !std::filesystem::is_directory(directory_)) {
      throw std::runtime_error("FrameSink: cannot create the frame directory '" + directory_ + "'" +
                               (error ? ": " + error.message() : std::string()));
    }
    slots_.resize(static_cast<std::size_t>(queue_capacity));
    worker_ = std::thread([this] { run(); });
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
    slot_freed_.wait(lock, [this] { return queued_ < slots_.size() || worker_error_; });
    timings_.wait_milliseconds += milliseconds_since(wait_start);
    rethrow_worker_error();
    // The slot after the queued ones is not the worker's: it only reads slots inside the queue.
    Slot& slot = slots_[(first_ + queued_) % slots_.size()];
    lock.unlock();
    slot.image = image;  // same size as last time: copies without allocating
    lock.lock();
    slot.frame = timings_.frames++;
    timings_.draw_milliseconds += draw_milliseconds;
    ++queued_;
    frame_queued_.notify_one();
  }

  /// Waits until every queued frame is written, stops the worker and rethrows its error if any.
  /// Later calls return at once (or rethrow the same error).
  void finish() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      finished_ = true;
    }
    frame_queued_.notify_one();
    if (worker_.joinable()) worker_.join();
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
  struct Slot {
    Image image;
    long long frame = 0;
  };

  static double milliseconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }

  void rethrow_worker_error() {
    if (worker_error_) std::rethrow_exception(worker_error_);
  }

  /// The worker: encodes the first queued slot outside the lock, then releases it.
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      frame_queued_.wait(lock, [this] { return queued_ > 0 || finished_; });
      if (queued_ == 0) return;  // finished and drained
      const Slot& slot = slots_[first_];
      lock.unlock();
      const auto start = std::chrono::steady_clock::now();
      std::exception_ptr error;
      try {
        write_png(frame_path(slot.frame), slot.image, compression_level_);
      } catch (...) {
        error = std::current_exception();
      }
      const double elapsed = milliseconds_since(start);
      lock.lock();
      if (error) {
        worker_error_ = error;
        slot_freed_.notify_one();
        return;
      }
      timings_.encode_milliseconds += elapsed;
      ++timings_.frames_written;
      first_ = (first_ + 1) % slots_.size();
      --queued_;
      slot_freed_.notify_one();
    }
  }

  std::string directory_;
  int compression_level_;
  std::vector<Slot> slots_;  ///< ring buffer: slots first_, first_ + 1, ... (queued_ of them) wait
  std::size_t first_ = 0;
  std::size_t queued_ = 0;
  bool finished_ = false;
  std::exception_ptr worker_error_;
  FrameTimings timings_;
  mutable std::mutex mutex_;
  std::condition_variable frame_queued_;
  std::condition_variable slot_freed_;
  std::thread worker_;  ///< last member: starts after, and is joined before, everything it uses
};

}  // namespace springs::render
