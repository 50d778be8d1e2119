#pragma once
/// \file output_file.hpp
/// OutputFile: a file written with every write, flush and close checked, so that a full disk or a
/// file-size limit is an error naming the file and the system's reason, never a silent loss.
/// write_file_atomically: a whole file (a summary) written to a temporary name and renamed.

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace springs::io {

/// Files that could not be completed where the error could not be thrown (a destructor closing a
/// file while the run was already stopping). A summary must not be written once this is > 0.
inline std::atomic<long>& lost_write_count() {
  static std::atomic<long> count{0};
  return count;
}

/// A file opened for writing (truncated). write() writes all of its bytes or throws; when a
/// write fails part-way, the file is cut back to its length before that write, so a caller that
/// writes whole records (CSV rows) never leaves half a record behind. SIGXFSZ must be ignored for
/// a file-size limit to show up as an error (EFBIG) instead of killing the process; the apps'
/// install_interrupt_handler() does that.
class OutputFile {
 public:
  OutputFile() = default;
  explicit OutputFile(const std::string& path) { open(path); }
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  OutputFile(OutputFile&& o) noexcept { *this = std::move(o); }
  OutputFile& operator=(OutputFile&& o) noexcept {
    if (this != &o) {
      abandon();
      fd_ = o.fd_;
      size_ = o.size_;
      path_ = std::move(o.path_);
      o.fd_ = -1;
    }
    return *this;
  }
  /// Closes without reporting errors (destructors must not throw): call close() to see them.
  ~OutputFile() { abandon(); }

  void open(const std::string& path) {
    abandon();
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) fail("cannot open", path);
    path_ = path;
    size_ = 0;
  }

  bool is_open() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }
  std::size_t size() const { return size_; }  ///< bytes written so far [bytes]

  /// Writes all `count` bytes, or cuts the file back to its previous size and throws.
  void write(const char* data, std::size_t count) {
    if (fd_ < 0) throw std::logic_error("OutputFile::write on a closed file");
    std::size_t done = 0;
    while (done < count) {
      const ssize_t n = ::write(fd_, data + done, count - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int error = n < 0 ? errno : ENOSPC;
        // Best effort: drop the partial record. If even that fails, the error below still stands.
        if (::ftruncate(fd_, static_cast<off_t>(size_)) == 0) (void)::lseek(fd_, static_cast<off_t>(size_), SEEK_SET);
        errno = error;
        fail("cannot write", path_);
      }
      done += static_cast<std::size_t>(n);
    }
    size_ += count;
  }
  void write(const std::string& text) { write(text.data(), text.size()); }

  /// Forces the data to the disk (fsync): for a file that is about to be renamed into place.
  void sync() {
    if (fd_ >= 0 && ::fsync(fd_) != 0 && errno != EINVAL) fail("cannot write", path_);
  }

  /// Closes the file; throws if the system reports an error (some file systems report a full
  /// disk only here).
  void close() {
    if (fd_ < 0) return;
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0 && errno != EINTR) fail("cannot close", path_);
  }

 private:
  void abandon() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  [[noreturn]] static void fail(const char* what, const std::string& path) {
    throw std::runtime_error(std::string(what) + " " + path + ": " + std::strerror(errno));
  }

  int fd_ = -1;
  std::size_t size_ = 0;
  std::string path_;
};

/// Writes `text` to `path` so that `path` either keeps its old content or has all of the new:
/// the text goes to `path`.tmp-<pid>, is synced and closed (each step checked), then renamed over
/// `path`. On any failure the temporary file is removed and the error names it.
inline void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp-" + std::to_string(static_cast<long>(::getpid()));
  try {
    OutputFile f(temporary);
    f.write(text);
    f.sync();
    f.close();
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
      throw std::runtime_error("cannot rename " + temporary + " to " + path + ": " + std::strerror(errno));
    }
  } catch (...) {
    std::remove(temporary.c_str());
    throw;
  }
}

}  // namespace springs::io
