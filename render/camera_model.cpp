// The pinhole camera model shared by the renderer and the geometric exposure check.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "retractbench/common/error.h"
#include "retractbench/render/renderer.h"

namespace rb {

CameraModel::CameraModel(const Camera& camera) : camera_(camera) {
  forward_ = (camera.look_at - camera.position).normalized();
  right_ = forward_.cross(camera.up).normalized();
  up_ = right_.cross(forward_);
  focal_px_ = 0.5 * camera.height / std::tan(0.5 * camera.vertical_fov_deg * M_PI / 180.0);
}

double CameraModel::Depth(const Eigen::Vector3d& p) const {
  return forward_.dot(p - camera_.position);
}

Eigen::Vector2d CameraModel::Project(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - camera_.position;
  const double z = forward_.dot(d);
  // Image x grows to the right, rows grow downwards (upright image).
  return {0.5 * camera_.width + focal_px_ * right_.dot(d) / z,
          0.5 * camera_.height - focal_px_ * up_.dot(d) / z};
}

Eigen::Matrix4f CameraModel::ClipFromWorld(double near, double far) const {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = right_.transpose();
  view.block<1, 3>(1, 0) = up_.transpose();
  view.block<1, 3>(2, 0) = -forward_.transpose();
  view.block<3, 1>(0, 3) = -view.block<3, 3>(0, 0) * camera_.position;
  // Same intrinsics as Project(): x_ndc = 2 f x / (w z), y_ndc = 2 f y / (h z).
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  proj(0, 0) = 2 * focal_px_ / camera_.width;
  proj(1, 1) = 2 * focal_px_ / camera_.height;
  proj(2, 2) = -(far + near) / (far - near);
  proj(2, 3) = -2 * far * near / (far - near);
  proj(3, 2) = -1;
  return (proj * view).cast<float>();
}

Camera OverviewCamera(const Scene& scene, int width, int height) {
  Camera c;
  // Aimed above the kidney so that the flap lifted toward the target stays in frame.
  c.look_at = scene.kidney.centre + Eigen::Vector3d(0, 0, scene.kidney.semi_axes.z());
  // Far enough to frame the kidney's long axis and the lifted flap at a 40 degree field of view.
  const double d = 3.3 * scene.kidney.semi_axes.maxCoeff();
  c.position = c.look_at + d * Eigen::Vector3d(0.3, -1.0, 0.45).normalized();
  c.up = Eigen::Vector3d::UnitZ();
  c.width = width;
  c.height = height;
  c.vertical_fov_deg = 40;
  return c;
}

}  // namespace rb
