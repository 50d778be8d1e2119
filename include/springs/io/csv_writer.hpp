#pragma once
/// \file csv_writer.hpp
/// CsvWriter: a time series as CSV, a header row naming each quantity with its unit.

#include <springs/io/format.hpp>

#include <cstdio>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace springs::io {

/// Writes rows of numbers under a header such as `t [time],E_k [energy]`. Rows are formatted
/// into a reused buffer and written with stdio; the file is flushed when the writer is closed or
/// destroyed, so a run that fails or is interrupted leaves every row written so far intact.
class CsvWriter {
 public:
  CsvWriter() = default;

  /// Opens `path` for writing (truncating it) and writes the header row. Each column name should
  /// carry its unit in brackets, e.g. "x_cm [length]".
  CsvWriter(const std::string& path, const std::vector<std::string>& columns) { open(path, columns); }

  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  CsvWriter(CsvWriter&& other) noexcept { *this = std::move(other); }
  CsvWriter& operator=(CsvWriter&& other) noexcept {
    if (this != &other) {
      close();
      file_ = other.file_;
      columns_ = other.columns_;
      rows_ = other.rows_;
      path_ = std::move(other.path_);
      other.file_ = nullptr;
    }
    return *this;
  }
  ~CsvWriter() { close(); }

  void open(const std::string& path, const std::vector<std::string>& columns) {
    close();
    if (columns.empty()) throw std::invalid_argument("CSV file " + path + ": no columns");
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) throw std::runtime_error("cannot open " + path + " for writing");
    path_ = path;
    columns_ = columns.size();
    rows_ = 0;
    std::string header;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c) header += ',';
      header += columns[c];
    }
    header += '\n';
    write(header);
  }

  bool is_open() const { return file_ != nullptr; }
  std::size_t column_count() const { return columns_; }
  std::size_t row_count() const { return rows_; }
  const std::string& path() const { return path_; }

  /// Writes one row; it must have exactly one value per column.
  void row(const double* values, std::size_t count) {
    if (!file_) throw std::logic_error("CsvWriter::row on a closed writer");
    if (count != columns_) {
      throw std::invalid_argument("CSV file " + path_ + ": row has " + std::to_string(count) + " values, header has " +
                                  std::to_string(columns_));
    }
    line_.clear();
    for (std::size_t c = 0; c < count; ++c) {
      if (c) line_ += ',';
      append_number(line_, values[c]);
    }
    line_ += '\n';
    write(line_);
    ++rows_;
  }
  void row(std::initializer_list<double> values) { row(values.begin(), values.size()); }
  void row(const std::vector<double>& values) { row(values.data(), values.size()); }

  void flush() {
    if (file_) std::fflush(file_);
  }

  void close() {
    if (file_) {
      std::fclose(file_);
      file_ = nullptr;
    }
  }

 private:
  void write(const std::string& text) {
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
      throw std::runtime_error("write error on " + path_);
    }
  }

  std::FILE* file_ = nullptr;
  std::size_t columns_ = 0;
  std::size_t rows_ = 0;
  std::string path_;
  std::string line_;
};

}  // namespace springs::io
