// The output folder of a run: an earlier run's files are cleared, everything else is kept.
#include <springs/io/output_folder.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;
using springs::io::prepare_output_folder;

namespace {

void touch(const fs::path& p) { std::ofstream(p) << "x"; }

/// A fresh empty folder under the system's temporary folder, named after this process.
fs::path scratch_folder(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("springs-output-folder-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(p);
  return p;
}

}  // namespace

TEST_CASE("prepare_output_folder creates a missing folder and removes nothing", "[io]") {
  const fs::path p = scratch_folder("new") / "nested";
  const auto folder = prepare_output_folder(p.string());
  CHECK(fs::is_directory(p));
  CHECK(folder.removed == 0);
  fs::remove_all(p.parent_path());
}

TEST_CASE("prepare_output_folder clears a run's files and keeps the user's", "[io]") {
  const fs::path p = scratch_folder("rerun");
  fs::create_directories(p / "frames");
  fs::create_directories(p / "frames_b");
  fs::create_directories(p / "notes");
  for (const char* name : {"summary.json", "schema.json", "summary.json.tmp-123", "a.csv", "b.csv"}) touch(p / name);
  touch(p / "frames" / "frame_000000.png");
  touch(p / "frames" / "frame_000001.png");
  touch(p / "frames" / "cover.png");  // not a frame name: kept, so its folder stays
  touch(p / "frames_b" / "frame_000000.png");
  touch(p / "README.txt");
  touch(p / "notes" / "a.csv");  // not in a frames* folder: never looked at
  const auto folder = prepare_output_folder(p.string());
  // 5 run files at the top and 3 frames; frames_b/, emptied, goes too (folders are not counted).
  CHECK(folder.removed == 8);
  CHECK(!fs::exists(p / "summary.json"));
  CHECK(!fs::exists(p / "a.csv"));
  CHECK(!fs::exists(p / "frames" / "frame_000001.png"));
  CHECK(fs::exists(p / "frames" / "cover.png"));
  CHECK(!fs::exists(p / "frames_b"));
  CHECK(fs::exists(p / "README.txt"));
  CHECK(fs::exists(p / "notes" / "a.csv"));
  fs::remove_all(p);
}

TEST_CASE("prepare_output_folder refuses a path that is a file, naming it", "[io]") {
  const fs::path p = scratch_folder("file");
  touch(p);
  CHECK_THROWS_WITH(prepare_output_folder(p.string()), Catch::Matchers::Contains(p.string()));
  fs::remove(p);
}
