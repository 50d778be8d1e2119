// Render benchmark: 200 frames of a 2D lattice of 8 x 4 = 32 particles and 94 springs (structural
// and both diagonals) resting over a row of 16 obstacle circles, at 1280 x 720 with the default
// supersampling, written as PNGs through FrameSink.
//
// Usage: render_benchmark [RESULTS.csv] [FRAMES_DIR] [SUPERSAMPLE]
//   prints draw ms/frame with nothing else running (a first pass without writing), then for the
//   pass through FrameSink draw ms/frame (begin_frame .. end_frame on this thread, now sharing the
//   cores with the encoder), encode ms/frame (PNG on the worker thread), wait ms/frame (push
//   blocked on a full queue) and wall ms/frame, and appends the same as one CSV row to RESULTS.csv
//   if given. Frames go to FRAMES_DIR (default render_benchmark_frames in the current folder).
//   SUPERSAMPLE (1 to 4) overrides the renderer's default of 2.

#include <springs/render.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace springs;
using namespace springs::render;

namespace {

constexpr int columns = 8;       // lattice particles per row
constexpr int rows = 4;          // lattice rows
constexpr double spacing = 1.0;  // lattice spacing and structural rest length [length]

SpringList lattice_springs() {
  std::vector<Spring> springs;
  const double diagonal = std::sqrt(2.0) * spacing;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const Index a = j * columns + i;
      if (i + 1 < columns) springs.push_back(Spring{a, a + 1, spacing, 1.0, 0.0});
      if (j + 1 < rows) springs.push_back(Spring{a, a + columns, spacing, 1.0, 0.0});
      if (i + 1 < columns && j + 1 < rows) springs.push_back(Spring{a, a + columns + 1, diagonal, 1.0, 0.0});
      if (i > 0 && j + 1 < rows) springs.push_back(Spring{a, a + columns - 1, diagonal, 1.0, 0.0});
    }
  }
  return SpringList::build(columns * rows, springs);
}

/// The lattice at frame k: a breathing, swaying shape, so springs change colour frame to frame.
void lattice_positions(int k, Matrix<2>& x) {
  const double phase = 0.15 * k;  // [radians]
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const double stretch = 1.0 + 0.08 * std::sin(phase + 0.3 * j);
      x.row(j * columns + i) << (i - 0.5 * (columns - 1)) * spacing * stretch + 0.3 * std::sin(phase) * j,
          1.0 + j * spacing * (2.0 - stretch);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string csv_path = argc > 1 ? argv[1] : "";
    const std::string frames_dir = argc > 2 ? argv[2] : "render_benchmark_frames";
    const int frame_count = 200;
    const double particle_radius = 0.12;  // [length]
    const double circle_radius = 0.3;     // [length]
    const double spring_width = 3.0;      // [pixels]

    const SpringList springs = lattice_springs();
    Matrix<2> x(columns * rows, 2);
    Matrix<2> circles(16, 2);
    for (int c = 0; c < 16; ++c) circles.row(c) << (c - 7.5) * 0.65, 0.2;

    RendererSettings settings;
    if (argc > 3) settings.supersample = std::stoi(argv[3]);
    Renderer<2> renderer(settings);
    Camera2D camera;
    camera.fit(Vector2(-6.0, -0.5), Vector2(6.0, 5.0), 0.3, renderer.aspect());

    const auto draw_frame = [&](int k) -> const Image& {
      lattice_positions(k, x);
      renderer.begin_frame(camera);
      renderer.draw_circles(circles, circle_radius, colours::obstacle);
      renderer.draw_springs(x, springs, spring_width);
      renderer.draw_particles(x, particle_radius, colours::particle);
      return renderer.end_frame();
    };

    double draw_alone = 0.0;  // [milliseconds]
    for (int k = 0; k < frame_count; ++k) {
      draw_frame(k);
      draw_alone += renderer.last_frame_milliseconds();
    }
    draw_alone /= frame_count;

    const auto wall_start = std::chrono::steady_clock::now();
    FrameSink sink(frames_dir);
    for (int k = 0; k < frame_count; ++k) {
      const Image& image = draw_frame(k);
      sink.push(image, renderer.last_frame_milliseconds());
    }
    sink.finish();
    const double wall =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_start).count();
    const FrameTimings t = sink.timings();

    std::printf("render_benchmark: %lld frames %dx%d supersample %d, %d particles, %lld springs, 16 circles\n",
                t.frames, renderer.width(), renderer.height(), renderer.settings().supersample, columns * rows,
                static_cast<long long>(springs.size()));
    std::printf("  draw   %.2f ms/frame alone (no encoder running)\n", draw_alone);
    std::printf("  draw   %.2f ms/frame (render thread, encoder running)\n", t.draw_per_frame());
    std::printf("  encode %.2f ms/frame (PNG worker)\n", t.encode_per_frame());
    std::printf("  wait   %.2f ms/frame (push blocked on a full queue)\n", t.wait_milliseconds / t.frames);
    std::printf("  wall   %.2f ms/frame\n", wall / t.frames);
    if (!csv_path.empty()) {
      const bool new_file = !std::filesystem::exists(csv_path);
      std::ofstream csv(csv_path, std::ios::app);
      if (!csv) throw std::runtime_error("cannot open '" + csv_path + "' for writing");
      if (new_file) {
        csv << "frames,width,height,supersample,draw_alone_ms_per_frame,draw_ms_per_frame,encode_ms_per_frame,"
               "wait_ms_per_frame,wall_ms_per_frame\n";
      }
      csv << t.frames << ',' << renderer.width() << ',' << renderer.height() << ',' << renderer.settings().supersample
          << ',' << draw_alone << ',' << t.draw_per_frame() << ',' << t.encode_per_frame() << ','
          << t.wait_milliseconds / t.frames << ',' << wall / t.frames << '\n';
    }
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "render_benchmark: %s\n", error.what());
    return 1;
  }
}
