#pragma once
/// \file csv_writer.hpp
/// CsvWriter: a time series as CSV, a header row naming each quantity with its unit.

#include <springs/io/format.hpp>
#include <springs/io/output_file.hpp>

#include <cstdio>
#include <exception>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace springs::io {

/// Writes rows of numbers under a header such as `t [time],E_k [energy]`. Rows are formatted
/// into a buffer that is written (OutputFile: every write checked) whenever it holds
/// `buffer_bytes` or more, always at a row boundary, so a failed write never leaves half a row
/// in the file. close() writes the rest and reports any error; call it before writing anything
/// that describes the file (the summary). The destructor writes the rest too, but cannot report
/// errors: it is the path for a run that is already failing.
class CsvWriter {
 public:
  static constexpr std::size_t buffer_bytes = 1 << 16;

  CsvWriter() = default;

  /// Opens `path` for writing (truncating it) and writes the header row. Each column name should
  /// carry its unit in brackets, e.g. "x_cm [length]".
  CsvWriter(const std::string& path, const std::vector<std::string>& columns) { open(path, columns); }

  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  CsvWriter(CsvWriter&& other) noexcept = default;
  CsvWriter& operator=(CsvWriter&& other) noexcept {
    if (this != &other) {
      close_quietly();
      file_ = std::move(other.file_);
      columns_ = other.columns_;
      rows_ = other.rows_;
      buffer_ = std::move(other.buffer_);
    }
    return *this;
  }
  ~CsvWriter() { close_quietly(); }

  void open(const std::string& path, const std::vector<std::string>& columns) {
    close_quietly();
    if (columns.empty()) throw std::invalid_argument("CSV file " + path + ": no columns");
    file_.open(path);
    columns_ = columns.size();
    rows_ = 0;
    buffer_.clear();
    buffer_.reserve(buffer_bytes + 1024);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c) buffer_ += ',';
      buffer_ += columns[c];
    }
    buffer_ += '\n';
    flush();
  }

  bool is_open() const { return file_.is_open(); }
  std::size_t column_count() const { return columns_; }
  std::size_t row_count() const { return rows_; }
  const std::string& path() const { return file_.path(); }

  /// Writes one row; it must have exactly one value per column.
  void row(const double* values, std::size_t count) {
    if (!file_.is_open()) throw std::logic_error("CsvWriter::row on a closed writer");
    if (count != columns_) {
      throw std::invalid_argument("CSV file " + path() + ": row has " + std::to_string(count) + " values, header has " +
                                  std::to_string(columns_));
    }
    for (std::size_t c = 0; c < count; ++c) {
      if (c) buffer_ += ',';
      append_number(buffer_, values[c]);
    }
    buffer_ += '\n';
    ++rows_;
    if (buffer_.size() >= buffer_bytes) flush();
  }
  void row(std::initializer_list<double> values) { row(values.begin(), values.size()); }
  void row(const std::vector<double>& values) { row(values.data(), values.size()); }

  /// Writes the buffered rows; throws naming the file and the reason on failure.
  void flush() {
    if (!file_.is_open() || buffer_.empty()) return;
    file_.write(buffer_);
    buffer_.clear();
  }

  /// Writes the buffered rows and closes the file; throws naming the file and the reason.
  void close() {
    if (!file_.is_open()) return;
    try {
      flush();
    } catch (...) {
      buffer_.clear();
      file_ = OutputFile();  // closes without a second attempt to write
      throw;
    }
    file_.close();
  }

 private:
  void close_quietly() noexcept {
    try {
      close();
    } catch (const std::exception& e) {
      // Reported by close() when called explicitly; here the run is already stopping, so say it
      // on stderr and count it (lost_write_count): no summary may then describe this file.
      std::fprintf(stderr, "%s\n", e.what());
      ++lost_write_count();
      file_ = OutputFile();
    }
    buffer_.clear();
  }

  OutputFile file_;
  std::size_t columns_ = 0;
  std::size_t rows_ = 0;
  std::string buffer_;
};

}  // namespace springs::io
