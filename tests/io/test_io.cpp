// Output files: CSV header and rows, checked and atomic writes, number formatting.
#include <springs/io/csv_writer.hpp>
#include <springs/io/output_file.hpp>
#include <springs/io/units.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace springs;
using Catch::Matchers::Contains;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("CSV: a header with units, one exact row per call, complete after close", "[io][csv]") {
  const std::string path = "test_io_series.csv";
  {
    io::CsvWriter csv(path, {"t [time]", "E_tot [energy]"});
    csv.row({0.0, 3.2});
    csv.row({0.1, 1.0 / 3.0});
    CHECK(csv.row_count() == 2);
    CHECK_THROWS_WITH(csv.row({1.0}), Contains("row has 1 values, header has 2"));
  }
  // Shortest round-trip formatting: 1/3 reads back as the same double.
  CHECK(slurp(path) == "t [time],E_tot [energy]\n0,3.2\n0.1,0.3333333333333333\n");
  std::remove(path.c_str());
  CHECK_THROWS_WITH(io::CsvWriter("/nonexistent-dir/x.csv", {"a"}), Contains("cannot open /nonexistent-dir/x.csv: No such file or directory"));
}

TEST_CASE("CSV rows written before a failure stay on disk", "[io][csv]") {
  const std::string path = "test_io_partial.csv";
  try {
    io::CsvWriter csv(path, {"t [time]"});
    csv.row({1.0});
    throw std::runtime_error("the run blew up");
  } catch (const std::runtime_error&) {
  }
  CHECK(slurp(path) == "t [time]\n1\n");
  std::remove(path.c_str());
}

TEST_CASE("CSV: a failed write (full disk) is an error naming the file and the reason", "[io][csv]") {
  // /dev/full accepts open() and fails every write with ENOSPC.
  io::CsvWriter csv;
  CHECK_THROWS_WITH(csv.open("/dev/full", {"t [time]"}), Contains("cannot write /dev/full: No space left on device"));
}

TEST_CASE("CSV: a file-size limit cuts the file at the last whole row and is reported", "[io][csv]") {
  // In a child process (the limit is per process): RLIMIT_FSIZE = 1000 bytes with SIGXFSZ
  // ignored makes the write that crosses the limit fail with EFBIG. The writer must throw naming
  // the file, and leave only whole rows: the file ends in a newline and every row has 2 fields.
  const std::string path = "test_io_fsize.csv";
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{1000, 1000};
    setrlimit(RLIMIT_FSIZE, &limit);
    int code = 1;
    try {
      io::CsvWriter csv(path, {"t [time]", "x [length]"});
      for (int i = 0; i < 100000; ++i) csv.row({i * 0.1, 1.0 / 3.0});
      csv.close();
    } catch (const std::runtime_error& e) {
      code = std::string(e.what()).find("cannot write " + path + ": File too large") != std::string::npos ? 0 : 2;
    }
    _exit(code);
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  const std::string text = slurp(path);
  CHECK(text.size() <= 1000);
  REQUIRE_FALSE(text.empty());
  CHECK(text.back() == '\n');
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) CHECK(std::count(line.begin(), line.end(), ',') == 1);
  std::remove(path.c_str());
}

TEST_CASE("write_file_atomically: all of the new text or the old file, no temporary left", "[io]") {
  const std::string path = "test_io_atomic.json";
  io::write_file_atomically(path, "{\"old\": 1}\n");
  CHECK(slurp(path) == "{\"old\": 1}\n");
  io::write_file_atomically(path, "{\"new\": 2}\n");
  CHECK(slurp(path) == "{\"new\": 2}\n");
  // A folder that does not exist: the error names the temporary file, the old file is untouched.
  CHECK_THROWS_WITH(io::write_file_atomically("/nonexistent-dir/s.json", "x"),
                    Contains("cannot open /nonexistent-dir/s.json.tmp-") && Contains("No such file or directory"));
  std::remove(path.c_str());
}

TEST_CASE("units are written in the run's unit system, word by word", "[io][units]") {
  using io::UnitSystem;
  CHECK(io::unit_label("force time/length", UnitSystem::si) == "N s/m");
  CHECK(io::unit_label("mass length^2/time", UnitSystem::si) == "kg m^2/s");
  CHECK(io::unit_label("length/time^2", UnitSystem::si) == "m/s^2");
  CHECK(io::unit_label("energy", UnitSystem::normalised) == "energy (normalised)");
  CHECK(io::unit_label("1/time", UnitSystem::normalised) == "1/time (normalised)");
  // No dimension word: as written, in either system (a pure number, SI already, a count).
  for (const char* unit : {"1", "", "Pa", "s", "particles", "rad"}) {
    CHECK(io::unit_label(unit, UnitSystem::normalised) == unit);
    CHECK(io::unit_label(unit, UnitSystem::si) == unit);
  }
  // Whole words only: a word that merely contains a dimension word is not one.
  CHECK(io::unit_label("timesteps", UnitSystem::si) == "timesteps");
}
