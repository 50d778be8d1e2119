#pragma once
/// \file camera.hpp
/// Camera2D (orthographic) and Camera3D (perspective): where the world is seen from, as the
/// projection and view matrices of fixed-function OpenGL (column vectors, clip = P V world).

#include <springs/types.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace springs::render {

/// Pixel coordinates of a projected point: column from the left edge, row from the top edge, both
/// in output pixels; the centre of pixel (c, r) is at (c + 0.5, r + 0.5).
struct PixelPosition {
  double column = 0.0;  ///< [pixels]
  double row = 0.0;     ///< [pixels]
  double depth = 0.0;   ///< normalised device depth, -1 at the near plane, +1 at the far plane
};

namespace detail {
/// Maps clip coordinates to pixels of a width x height image (OpenGL's viewport transform, with
/// rows counted from the top).
inline PixelPosition clip_to_pixel(const Eigen::Vector4d& clip, int width, int height) {
  const Eigen::Vector3d ndc = clip.head<3>() / clip[3];
  return PixelPosition{(ndc[0] + 1.0) * 0.5 * width, (1.0 - ndc[1]) * 0.5 * height, ndc[2]};
}
}  // namespace detail

/// An orthographic camera looking down the z axis at the x-y plane. The image shows
/// 2 half_height world lengths vertically and aspect times that horizontally.
struct Camera2D {
  Vector2 centre = Vector2::Zero();  ///< world point at the image centre [length]
  double half_height = 1.0;          ///< half of the visible height [length], > 0

  /// Centres the camera on the box [bounds_min, bounds_max] and zooms out until the box plus
  /// `margin` [length] on every side fits an image of `aspect` = width / height.
  void fit(const Vector2& bounds_min, const Vector2& bounds_max, double margin, double aspect) {
    if (!(aspect > 0.0)) throw std::invalid_argument("Camera2D::fit: aspect must be positive");
    centre = 0.5 * (bounds_min + bounds_max);
    const Vector2 half_size = 0.5 * (bounds_max - bounds_min).cwiseAbs() + Vector2::Constant(margin);
    half_height = std::max({half_size[1], half_size[0] / aspect, 1e-12});
  }

  /// Keeps the zoom and moves the image centre to `point` [length].
  void follow(const Vector2& point) { centre = point; }

  /// glOrtho(centre.x -+ aspect half_height, centre.y -+ half_height, -1, 1): depth z in [-1, 1]
  /// [length] is visible, larger z nearer the viewer.
  Eigen::Matrix4d projection(double aspect) const {
    const double half_width = aspect * half_height;
    Eigen::Matrix4d p = Eigen::Matrix4d::Identity();
    p(0, 0) = 1.0 / half_width;
    p(1, 1) = 1.0 / half_height;
    p(2, 2) = -1.0;
    p(0, 3) = -centre[0] / half_width;
    p(1, 3) = -centre[1] / half_height;
    return p;
  }

  /// The view matrix: identity, since projection() already holds the centre.
  Eigen::Matrix4d view() const { return Eigen::Matrix4d::Identity(); }

  /// Where world point `point` [length] lands in a width x height image [pixels].
  PixelPosition project(const Vector2& point, int width, int height) const {
    const Eigen::Vector4d world(point[0], point[1], 0.0, 1.0);
    return detail::clip_to_pixel(projection(static_cast<double>(width) / height) * world, width, height);
  }

  /// World length [length] of one pixel of an image `height` pixels high.
  double world_per_pixel(int height) const { return 2.0 * half_height / height; }
};

/// A perspective camera at `eye` looking at `target`, `up` pointing towards the top of the image.
struct Camera3D {
  Vector3 eye{0.0, -5.0, 2.0};          ///< camera position [length]
  Vector3 target = Vector3::Zero();     ///< point at the image centre [length]
  Vector3 up{0.0, 0.0, 1.0};            ///< world direction shown as up; not parallel to the view
  double vertical_fov_degrees = 45.0;   ///< full vertical field of view [degrees], in (0, 180)
  double near_distance = 0.05;          ///< near clipping distance from the eye [length], > 0
  double far_distance = 100.0;          ///< far clipping distance from the eye [length], > near

  /// Keeps the viewing direction and distance and moves the camera so it looks at `point`.
  void follow(const Vector3& point) {
    eye += point - target;
    target = point;
  }

  /// gluPerspective(vertical_fov_degrees, aspect, near_distance, far_distance).
  Eigen::Matrix4d projection(double aspect) const {
    const double pi = 3.14159265358979323846;
    const double f = 1.0 / std::tan(0.5 * vertical_fov_degrees * pi / 180.0);
    const double n = near_distance;
    const double d = far_distance;
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
    p(0, 0) = f / aspect;
    p(1, 1) = f;
    p(2, 2) = (d + n) / (n - d);
    p(2, 3) = 2.0 * d * n / (n - d);
    p(3, 2) = -1.0;
    return p;
  }

  /// gluLookAt(eye, target, up): world to eye coordinates, the eye looking down its -z axis.
  Eigen::Matrix4d view() const {
    const Eigen::Vector3d forward = (target - eye).transpose().normalized();
    const Eigen::Vector3d side = forward.cross(up.transpose()).normalized();
    const Eigen::Vector3d true_up = side.cross(forward);
    Eigen::Matrix4d v = Eigen::Matrix4d::Identity();
    v.block<1, 3>(0, 0) = side.transpose();
    v.block<1, 3>(1, 0) = true_up.transpose();
    v.block<1, 3>(2, 0) = -forward.transpose();
    v(0, 3) = -side.dot(eye.transpose());
    v(1, 3) = -true_up.dot(eye.transpose());
    v(2, 3) = forward.dot(eye.transpose());
    return v;
  }

  /// Where world point `point` [length] lands in a width x height image [pixels].
  PixelPosition project(const Vector3& point, int width, int height) const {
    const Eigen::Vector4d world(point[0], point[1], point[2], 1.0);
    return detail::clip_to_pixel(projection(static_cast<double>(width) / height) * view() * world, width, height);
  }
};

}  // namespace springs::render
