#pragma once
/// \file output_folder.hpp
/// The output folder of a run: created, and an earlier run's outputs cleared from it first, so
/// that a folder never mixes two runs (the apps' rule, for any program that writes runs).

#include <filesystem>
#include <stdexcept>
#include <string>

namespace springs::io {

/// A folder ready for a run, and how many files of an earlier run were removed from it.
struct PreparedFolder {
  std::filesystem::path path;
  long removed = 0;
};

/// Is `entry` (a name inside an output folder) a file that a run writes there? The summary and
/// the schema (and temporary ones left by a killed run), every CSV, and frame folders frames*.
inline bool is_run_output(const std::filesystem::directory_entry& entry) {
  const std::string name = entry.path().filename().string();
  std::error_code ec;
  if (entry.is_directory(ec)) return name.rfind("frames", 0) == 0;
  if (!entry.is_regular_file(ec) && !entry.is_symlink(ec)) return false;
  const auto ends_with = [&](const std::string& tail) {
    return name.size() >= tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return name == "summary.json" || name.rfind("summary.json.tmp-", 0) == 0 || name == "schema.json" ||
         name.rfind("schema.json.tmp-", 0) == 0 || ends_with(".csv");
}

/// Creates the output folder (after every input was validated) and clears an earlier run's
/// outputs from it, so that a folder never mixes two runs. The rule, the same for every app:
/// summary.json goes first (a failed rerun can never leave an old "completed" summary beside new
/// files), then every *.csv and, in each frames* folder, every frame_NNNNNN.png (the folder
/// itself too once empty). Other files are left alone. Throws std::runtime_error with the path
/// and the system's reason on failure.
inline PreparedFolder prepare_output_folder(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path p(dir);
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) throw std::runtime_error("cannot create output folder " + dir + ": " + ec.message());
  if (!fs::is_directory(p, ec)) throw std::runtime_error("cannot use output folder " + dir + ": not a directory");
  const auto remove = [](const fs::path& f) {
    std::error_code error;
    fs::remove(f, error);
    if (error) throw std::runtime_error("cannot remove " + f.string() + " of an earlier run: " + error.message());
  };
  long removed = 0;
  if (fs::is_symlink(p / "summary.json", ec) || fs::exists(p / "summary.json", ec)) {
    remove(p / "summary.json");
    ++removed;
  }
  for (const auto& entry : fs::directory_iterator(p, ec)) {
    if (!is_run_output(entry)) continue;
    if (!entry.is_directory(ec)) {
      remove(entry.path());
      ++removed;
      continue;
    }
    for (const auto& frame : fs::directory_iterator(entry.path(), ec)) {
      const std::string name = frame.path().filename().string();
      if (name.size() == 16 && name.rfind("frame_", 0) == 0 && frame.path().extension() == ".png") {
        remove(frame.path());
        ++removed;
      }
    }
    if (fs::is_empty(entry.path(), ec)) remove(entry.path());
  }
  if (ec) throw std::runtime_error("cannot list output folder " + dir + ": " + ec.message());
  return {p, removed};
}

}  // namespace springs::io
