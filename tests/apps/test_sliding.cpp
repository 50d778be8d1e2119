// The slide apps' shared reporting (apps/common/sliding.hpp): how failed runs of a sweep or an
// ensemble are named when they distrust the run.
#include "common/sliding.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace springs;

TEST_CASE("failed runs of a sweep are counted and the first three named with their seed and error", "[apps][sliding]") {
  std::vector<experiments::SweepRun<2>> runs(6);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    runs[i].v0 = 3.0;
    runs[i].seed = 10 + i;
    runs[i].finished = true;
  }
  CHECK(app::failed_runs_text(runs, "floors").empty());  // none failed: nothing to say, nothing distrusted
  for (std::size_t i : {1, 2, 4, 5}) {
    runs[i].finished = false;
    runs[i].error = "blew up at step " + std::to_string(i);
  }
  const std::string text = app::failed_runs_text(runs, "floors");
  CHECK(text.rfind("4 of 6 floors blew up", 0) == 0);
  CHECK(text.find("seed 11: blew up at step 1") != std::string::npos);
  CHECK(text.find("seed 14: blew up at step 4") != std::string::npos);
  CHECK(text.find("step 5") == std::string::npos);  // the fourth is counted, not named
  CHECK(text.find("; ...)") != std::string::npos);
}
