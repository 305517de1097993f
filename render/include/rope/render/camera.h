#pragma once
/// @file
/// Perspective cameras, Z up: an explicit camera, and presets framed on a box.

#include "rope/render/scene.h"

#include <Eigen/Core>

#include <string>

namespace rope::render {

/// A perspective pinhole camera. World frame: metres, Z up.
struct Camera {
  Eigen::Vector3d eye{0.0, -10.0, 0.0};
  Eigen::Vector3d target{0.0, 0.0, 0.0};
  Eigen::Vector3d up{0.0, 0.0, 1.0};
  double fov_y_deg = 40.0;  ///< vertical field of view
  double near_m = 0.1;      ///< near clipping distance
  double far_m = 1000.0;    ///< far clipping distance

  /// Unit vector from eye to target.
  [[nodiscard]] Eigen::Vector3d forward() const { return (target - eye).normalized(); }
  /// @throws InputError naming the field for non-finite values, eye == target, up parallel to
  ///         the view direction, fov_y_deg outside (0, 180), or 0 < near_m < far_m violated.
  void validate() const;
};

/// Camera presets. side: looking along +Y (from -Y), top: looking down -Z with +Y up on the
/// image, oblique: from azimuth -135 deg (the -X -Y quadrant), 35 deg above the horizon.
enum class CameraPreset { kSide, kTop, kOblique };

/// "side", "top", "oblique" -> preset. @throws InputError naming "camera" and the text otherwise.
[[nodiscard]] CameraPreset parseCameraPreset(const std::string& text);
/// The preset's name, as parsed by parseCameraPreset.
[[nodiscard]] std::string toString(CameraPreset preset);

/// A camera looking at the centre of `box` from the preset's direction, at the smallest distance
/// that keeps all eight corners inside the frame (plus `margin` as a fraction of it), for an image
/// of the given aspect ratio (width / height). near_m and far_m enclose the box.
/// @throws InputError naming "box" when the box is empty or non-finite, "aspect" when not > 0.
[[nodiscard]] Camera fitCamera(CameraPreset preset, const Box& box, double aspect,
                               double fov_y_deg = 40.0, double margin = 0.06);

/// The unit vector at `azimuth_deg` (from +X towards +Y) and `elevation_deg` above the horizon,
/// e.g. directionFrom(-135, 35) points from the target to the eye of the oblique preset.
[[nodiscard]] Eigen::Vector3d directionFrom(double azimuth_deg, double elevation_deg);

/// As fitCamera, from any direction: the eye lies along `to_eye` (from the box's centre towards
/// the eye, any length) and `up` is the image's up (projected onto the image plane).
/// @throws InputError as fitCamera, and naming "to_eye" for a zero or non-finite direction, "up"
///         for a zero or non-finite up or one parallel to `to_eye`.
[[nodiscard]] Camera fitCameraFrom(const Eigen::Vector3d& to_eye, const Eigen::Vector3d& up,
                                   const Box& box, double aspect, double fov_y_deg = 40.0,
                                   double margin = 0.06);

}  // namespace rope::render
