#include "retractbench/render/exposure.h"

#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include "retractbench/common/validate.h"

namespace rb {

bool GeometricExposureOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "samples", samples, 1, 100'000'000);
}

cv::Mat TumourHsvMask(const cv::Mat& bgr, const ExposureSettings& settings) {
  cv::Mat hsv, mask;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  const Eigen::Vector3i& lo = settings.hsv_lower;
  const Eigen::Vector3i& hi = settings.hsv_upper;
  if (lo[0] <= hi[0]) {
    cv::inRange(hsv, cv::Scalar(lo[0], lo[1], lo[2]), cv::Scalar(hi[0], hi[1], hi[2]), mask);
  } else {
    // A red range wraps through H = 0: [lo, 179] or [0, hi].
    cv::Mat upper;
    cv::inRange(hsv, cv::Scalar(lo[0], lo[1], lo[2]), cv::Scalar(179, hi[1], hi[2]), mask);
    cv::inRange(hsv, cv::Scalar(0, lo[1], lo[2]), cv::Scalar(hi[0], hi[1], hi[2]), upper);
    mask |= upper;
  }
  return mask;
}

cv::Mat CircularRoiMask(int width, int height, const Eigen::Vector2d& centre, double radius) {
  cv::Mat roi = cv::Mat::zeros(height, width, CV_8U);
  const int r0 = std::max(0, int(std::floor(centre.y() - radius)));
  const int r1 = std::min(height - 1, int(std::ceil(centre.y() + radius)));
  const int c0 = std::max(0, int(std::floor(centre.x() - radius)));
  const int c1 = std::min(width - 1, int(std::ceil(centre.x() + radius)));
  for (int r = r0; r <= r1; ++r) {
    unsigned char* row = roi.ptr<unsigned char>(r);
    for (int c = c0; c <= c1; ++c) {
      const double du = c + 0.5 - centre.x(), dv = r + 0.5 - centre.y();
      if (du * du + dv * dv <= radius * radius) row[c] = 255;
    }
  }
  return roi;
}

ExposureMeasurement MeasureExposure(Renderer& renderer, const FatSurface& fat,
                                    ExposureImages* images) {
  const Scene& scene = renderer.scene();
  ExposureMeasurement m;
  m.roi_centre_px = renderer.camera().Project(scene.tumour.centre);
  m.roi_radius_px = scene.exposure.roi_radius_px;
  const cv::Mat roi =
      CircularRoiMask(scene.camera.width, scene.camera.height, m.roi_centre_px, m.roi_radius_px);

  // The denominator is measured, not modelled: the same render, mask and ROI with the fat
  // removed, so shading, tessellation and kidney occlusion cancel out of the ratio. That view is
  // static, so the renderer caches it.
  const cv::Mat with_fat = renderer.Render(fat);
  const cv::Mat& without_fat = renderer.RenderWithoutFat();
  cv::Mat visible = TumourHsvMask(with_fat, scene.exposure) & roi;
  cv::Mat reference = TumourHsvMask(without_fat, scene.exposure) & roi;
  m.visible_px = cv::countNonZero(visible);
  m.total_px = cv::countNonZero(reference);
  m.te = m.total_px > 0 ? std::min(1.0, double(m.visible_px) / m.total_px) : 0.0;
  if (images) {
    images->colour = with_fat;
    images->tumour_mask = visible;
    images->reference_mask = reference;
  }
  return m;
}

namespace {

// Möller–Trumbore: does the segment o + t d, t in (0, t_max), cross triangle (a, b, c)?
bool SegmentHitsTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                         const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return false;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0 || u > 1) return false;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0 || u + v > 1) return false;
  const double t = e2.dot(q) * inv;
  return t > 0 && t < t_max;
}

// First entry of the ray o + t d (|d| = 1) into an axis-aligned ellipsoid, or +inf.
double EllipsoidEntry(const Ellipsoid& e, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d os = (o - e.centre).cwiseQuotient(e.semi_axes);
  const Eigen::Vector3d ds = d.cwiseQuotient(e.semi_axes);
  const double a = ds.squaredNorm(), b = 2 * os.dot(ds), c = os.squaredNorm() - 1;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return INFINITY;
  return (-b - std::sqrt(disc)) / (2 * a);
}

}  // namespace

GeometricExposure MeasureExposureGeometric(const Renderer& renderer, const FatSurface& fat,
                                           const GeometricExposureOptions& options) {
  CheckValid(options, "geometric exposure");
  const Scene& scene = renderer.scene();
  const CameraModel& cam = renderer.camera();
  const Eigen::Vector3d& eye = cam.position();
  const Eigen::Vector2d roi_centre = cam.Project(scene.tumour.centre);
  const double roi_r2 = scene.exposure.roi_radius_px * scene.exposure.roi_radius_px;

  // The fat exactly as drawn, with each triangle's image-space bounding box for a cheap reject.
  const FatMesh mesh = BuildFatMesh(fat, renderer.fat_thickness());
  const int n_tri = static_cast<int>(mesh.vertices.size() / 3);
  std::vector<Eigen::Vector3d> tri(mesh.vertices.size());
  std::vector<Eigen::Vector4d> box(n_tri);  // u_min, v_min, u_max, v_max; NaN-free
  for (int t = 0; t < n_tri; ++t) {
    Eigen::Vector4d b(INFINITY, INFINITY, -INFINITY, -INFINITY);
    bool in_front = true;
    for (int k = 0; k < 3; ++k) {
      tri[3 * t + k] = mesh.vertices[3 * t + k].cast<double>();
      if (cam.Depth(tri[3 * t + k]) <= 1e-6) in_front = false;
      const Eigen::Vector2d uv = cam.Project(tri[3 * t + k]);
      b.head<2>() = b.head<2>().cwiseMin(uv);
      b.tail<2>() = b.tail<2>().cwiseMax(uv);
    }
    // A triangle reaching behind the camera has no useful image box: never reject it.
    box[t] = in_front ? b : Eigen::Vector4d(-INFINITY, -INFINITY, INFINITY, INFINITY);
  }

  GeometricExposure g;
  const int n = std::max(1, options.samples);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    // Fibonacci sphere: near-uniform area samples, deterministic.
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d normal(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
    const Eigen::Vector3d p = scene.tumour.centre + scene.tumour.radius * normal;
    const Eigen::Vector3d to_eye = eye - p;
    const double dist = to_eye.norm();
    const double facing = normal.dot(to_eye) / dist;
    if (facing <= 0) continue;  // the sphere hides its own back
    const Eigen::Vector2d uv = cam.Project(p);
    if ((uv - roi_centre).squaredNorm() > roi_r2) continue;
    if (uv.x() < 0 || uv.y() < 0 || uv.x() >= scene.camera.width || uv.y() >= scene.camera.height)
      continue;
    const Eigen::Vector3d dir = -to_eye / dist;
    // Behind the kidney (or inside it: the tumour's lower cap is buried in the kidney).
    if (EllipsoidEntry(scene.kidney, eye, dir) < dist * (1 - 1e-9)) continue;
    // Equal-area samples weighted by projected solid angle = the image area each one covers.
    const double w = facing / (dist * dist);
    g.total_weight += w;
    ++g.total_samples;
    bool hidden = false;
    for (int t = 0; t < n_tri && !hidden; ++t) {
      const Eigen::Vector4d& b = box[t];
      if (uv.x() < b[0] || uv.y() < b[1] || uv.x() > b[2] || uv.y() > b[3]) continue;
      hidden = SegmentHitsTriangle(eye, dir, dist * (1 - 1e-9), tri[3 * t], tri[3 * t + 1],
                                   tri[3 * t + 2]);
    }
    if (!hidden) {
      g.visible_weight += w;
      ++g.visible_samples;
    }
  }
  g.te = g.total_weight > 0 ? g.visible_weight / g.total_weight : 0.0;
  return g;
}

}  // namespace rb
