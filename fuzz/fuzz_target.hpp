#pragma once
/// \file fuzz_target.hpp
/// The option set the fuzz targets parse: every kind of parameter the apps register (numbers,
/// integers, the seed, choices, text with a check, flags, the time step), through the apps' own
/// registration functions (the sliding object's and the frames' options).

#include "common/frames.hpp"
#include "common/parameters.hpp"
#include "common/sliding.hpp"

#include <string>

namespace springs::fuzz {

struct Options {
  scenes::SlidingObjectDefinition object;
  experiments::SlideSettings settings;
  app::SlideOptionText text;
  app::FrameOptions frames;
  std::string speeds = "3,5,7";
  std::string out = "out/fuzz";
  app::Parameters parameters{"fuzz", "fuzz target"};

  Options() {
    app::add_slide_options(parameters, object, settings, text, 3);
    app::add_frame_options(parameters, frames);
    parameters.add_text("sweep-v0", speeds, "speeds",
                        [](const std::string& text) { app::number_list(text, {0.0, 1000.0, true, false}, 2); });
    parameters.add_text("out", out, "output folder");
  }
};

}  // namespace springs::fuzz
