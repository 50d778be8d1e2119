#pragma once
/// \file render.hpp
/// Optional offscreen rendering (needs OSMesa and libpng; the CMake target springs::render).
/// Draw a frame with Renderer<Dim>, write it with FrameSink, pick frame times with FrameClock.

#include <springs/render/camera.hpp>
#include <springs/render/colour.hpp>
#include <springs/render/frame_clock.hpp>
#include <springs/render/frame_output.hpp>
#include <springs/render/frame_queue.hpp>
#include <springs/render/frame_sink.hpp>
#include <springs/render/frames_report.hpp>
#include <springs/render/image.hpp>
#include <springs/render/osmesa_context.hpp>
#include <springs/render/png_writer.hpp>
#include <springs/render/raw_frame.hpp>
#include <springs/render/recorder_2d.hpp>
#include <springs/render/recorder_3d.hpp>
#include <springs/render/renderer.hpp>
#include <springs/render/run_deflate.hpp>
#include <springs/render/scene_view.hpp>
#include <springs/render/video_sink.hpp>
