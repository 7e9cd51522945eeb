#pragma once
// Tumour exposure (TE), the paper's metric (Pore et al. 2021, Sec. V; docs/exposure.md): inside a
// circular region of interest (ROI) around the projected tumour centre, the tumour pixels an HSV
// mask finds in the camera image, divided by the tumour pixels the same mask finds in the same
// view with the fat removed. And a geometric cross-check that needs no pixels: rays from the
// camera to samples on the tumour surface, occluded by the kidney and by the fat triangles.
#include <string>
#include <opencv2/core.hpp>

#include <Eigen/Core>

#include "retractbench/render/renderer.h"

namespace rb {

struct ExposureMeasurement {
  double te = 0;          // visible_px / total_px in [0, 1]; 0 when total_px is 0
  int visible_px = 0;     // tumour-coloured pixels in the ROI, with the fat
  int total_px = 0;       // tumour-coloured pixels in the ROI, fat removed
  Eigen::Vector2d roi_centre_px = Eigen::Vector2d::Zero();  // (column, row), upright image
  double roi_radius_px = 0;
};

// The images behind a measurement, for annotation and debugging.
struct ExposureImages {
  cv::Mat colour;        // CV_8UC3 BGR render with the fat (what the camera sees)
  cv::Mat tumour_mask;   // CV_8U, 255 where the HSV mask finds tumour in `colour` inside the ROI
  cv::Mat reference_mask;  // CV_8U, the same for the render with the fat removed
};

// The scene's HSV mask (ExposureSettings bounds; the hue may wrap through 0) of a BGR image.
cv::Mat TumourHsvMask(const cv::Mat& bgr, const ExposureSettings& settings);
// 255 inside the circle of `radius_px` around `centre_px`, tested at pixel centres.
cv::Mat CircularRoiMask(int width, int height, const Eigen::Vector2d& centre_px, double radius_px);

// TE of the given fat state from the scene camera, with the ROI and HSV bounds of
// renderer.scene().exposure. Two renders (with and without the fat). `images` is optional.
ExposureMeasurement MeasureExposure(Renderer& renderer, const FatSurface& fat,
                                    ExposureImages* images = nullptr);

struct GeometricExposureOptions {
  int samples = 20000;  // Fibonacci samples on the tumour sphere

  bool IsValid(std::string* why) const;
};

struct GeometricExposure {
  double te = 0;            // visible_weight / total_weight; 0 when nothing is in view
  double visible_weight = 0;  // sum of projected solid angles (sr) of unoccluded samples
  double total_weight = 0;    // the same without the fat
  int visible_samples = 0;
  int total_samples = 0;      // camera-facing, not behind the kidney, inside the ROI and image
};

// TE without pixels, for cross-checking MeasureExposure: each tumour-surface sample that faces
// the camera, is not hidden by the (analytic) kidney and projects inside the ROI counts with its
// projected solid angle (cos / r^2, i.e. the image area it covers), and is visible unless the
// ray from the camera to it crosses the fat exactly as the renderer draws it (BuildFatMesh with
// renderer.fat_thickness()).
GeometricExposure MeasureExposureGeometric(const Renderer& renderer, const FatSurface& fat,
                                           const GeometricExposureOptions& options = {});

}  // namespace rb
