#include "rope/render/camera.h"

#include "rope/render/errors.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace rope::render {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << v.x() << "," << v.y() << "," << v.z();
  return s.str();
}

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

}  // namespace

void Camera::validate() const {
  if (!eye.allFinite()) throw InputError("", "camera.eye", vec(eye), "must be finite");
  if (!target.allFinite()) throw InputError("", "camera.target", vec(target), "must be finite");
  if (!up.allFinite() || up.norm() == 0.0) {
    throw InputError("", "camera.up", vec(up), "must be a finite non-zero vector");
  }
  if ((target - eye).norm() == 0.0) {
    throw InputError("", "camera.target", vec(target), "must differ from the eye");
  }
  if (forward().cross(up.normalized()).norm() < 1e-6) {
    throw InputError("", "camera.up", vec(up), "must not be parallel to the view direction");
  }
  if (!std::isfinite(fov_y_deg) || fov_y_deg <= 0.0 || fov_y_deg >= 180.0) {
    throw InputError("", "camera.fov_y_deg", num(fov_y_deg), "must be in (0, 180)");
  }
  if (!std::isfinite(near_m) || near_m <= 0.0) {
    throw InputError("", "camera.near_m", num(near_m), "must be positive");
  }
  if (!std::isfinite(far_m) || far_m <= near_m) {
    throw InputError("", "camera.far_m", num(far_m), "must be greater than near_m");
  }
}

CameraPreset parseCameraPreset(const std::string& text) {
  if (text == "side") return CameraPreset::kSide;
  if (text == "top") return CameraPreset::kTop;
  if (text == "oblique") return CameraPreset::kOblique;
  throw InputError("", "camera", text, "unknown camera preset (side, top, oblique)");
}

std::string toString(CameraPreset preset) {
  switch (preset) {
    case CameraPreset::kSide:
      return "side";
    case CameraPreset::kTop:
      return "top";
    case CameraPreset::kOblique:
      return "oblique";
  }
  return "unknown";
}

Camera fitCamera(CameraPreset preset, const Box& box, double aspect, double fov_y_deg,
                 double margin) {
  Eigen::Vector3d dir = -Eigen::Vector3d::UnitY();  // from the target towards the eye
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  switch (preset) {
    case CameraPreset::kSide:
      break;
    case CameraPreset::kTop:
      dir = Eigen::Vector3d::UnitZ();
      up = Eigen::Vector3d::UnitY();
      break;
    case CameraPreset::kOblique:
      dir = directionFrom(-135.0, 35.0);
      break;
  }
  return fitCameraFrom(dir, up, box, aspect, fov_y_deg, margin);
}

Eigen::Vector3d directionFrom(double azimuth_deg, double elevation_deg) {
  const double az = radians(azimuth_deg);
  const double el = radians(elevation_deg);
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

Camera fitCameraFrom(const Eigen::Vector3d& to_eye, const Eigen::Vector3d& up, const Box& box,
                     double aspect, double fov_y_deg, double margin) {
  if (box.empty() || !box.min.allFinite() || !box.max.allFinite()) {
    throw InputError("", "box", vec(box.min) + " " + vec(box.max),
                     "need a finite non-empty box to frame (is any layer visible?)");
  }
  if (!std::isfinite(aspect) || aspect <= 0.0) {
    throw InputError("", "aspect", num(aspect), "must be positive");
  }
  if (!std::isfinite(fov_y_deg) || fov_y_deg <= 0.0 || fov_y_deg >= 180.0) {
    throw InputError("", "fov_y_deg", num(fov_y_deg), "must be in (0, 180)");
  }
  if (!std::isfinite(margin) || margin < 0.0) {
    throw InputError("", "margin", num(margin), "must be non-negative");
  }
  if (!to_eye.allFinite() || to_eye.norm() == 0.0) {
    throw InputError("", "to_eye", vec(to_eye), "must be a finite non-zero vector");
  }
  const Eigen::Vector3d dir = to_eye.normalized();
  if (!up.allFinite() || up.norm() == 0.0 || dir.cross(up.normalized()).norm() < 1e-6) {
    throw InputError("", "up", vec(up),
                     "must be a finite non-zero vector not parallel to the view direction");
  }
  const Eigen::Vector3d center = box.center();
  const Eigen::Vector3d fwd = -dir;
  const Eigen::Vector3d right = fwd.cross(up).normalized();
  const Eigen::Vector3d cam_up = right.cross(fwd);
  const double tan_y = std::tan(radians(fov_y_deg) / 2.0);
  const double tan_x = tan_y * aspect;
  // A corner at offset (x, y, z) in camera axes (z forward) from the centre is in the frame when
  // |x| <= (d + z) tan_x and |y| <= (d + z) tan_y, d being the eye's distance to the centre.
  double distance = 0.0;
  double radius = 0.0;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? box.max.x() : box.min.x(),
                                 (i & 2) ? box.max.y() : box.min.y(),
                                 (i & 4) ? box.max.z() : box.min.z());
    const Eigen::Vector3d o = corner - center;
    radius = std::max(radius, o.norm());
    const double z = o.dot(fwd);
    distance = std::max(distance, std::abs(o.dot(right)) / tan_x - z);
    distance = std::max(distance, std::abs(o.dot(cam_up)) / tan_y - z);
  }
  radius = std::max(radius, 1e-3);
  distance = std::max(distance * (1.0 + margin), 1.05 * radius);
  Camera cam;
  cam.target = center;
  cam.eye = center + distance * dir;
  cam.up = up;
  cam.fov_y_deg = fov_y_deg;
  // Every corner is within `radius` of the centre, hence within [distance - radius,
  // distance + radius] of the eye.
  cam.near_m = std::max(0.98 * (distance - radius), 0.01 * distance);
  cam.far_m = 1.02 * (distance + radius);
  return cam;
}

}  // namespace rope::render
