#pragma once
// Image outputs: the annotated camera image (ROI circle, tumour-mask outline, TE label), a
// labelled montage of frames side by side (the paper's Fig. 3: approach, grasp, retract,
// exposure), and an atomic PNG writer.
#include <opencv2/core.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "retractbench/render/exposure.h"

namespace rb {

struct AnnotationOptions {
  cv::Scalar roi_bgr{255, 255, 255};     // ROI circle
  cv::Scalar mask_bgr{255, 0, 255};      // outline of the visible tumour mask
  int scale = 2;                         // the output is upscaled (nearest) so 1-px lines stay thin
  bool label = true;                     // "TE 83% (1234/1487 px)" in the top-left corner

  bool IsValid(std::string* why) const;
};

// The camera image with the measurement drawn over it; CV_8UC3, `scale` times the input size.
cv::Mat AnnotateExposure(const ExposureImages& images, const ExposureMeasurement& m,
                         const AnnotationOptions& options = {});

struct MontageOptions {
  int gap_px = 6;            // between frames
  int label_height_px = 24;  // strip above each frame
  cv::Scalar background_bgr{255, 255, 255};
  cv::Scalar text_bgr{0, 0, 0};

  bool IsValid(std::string* why) const;
};

// Frames side by side (each resized to the first frame's height, aspect kept), each with its
// label above. labels may be shorter than frames (missing labels stay blank). Throws rb::Error
// for no frames or a frame that is not 8-bit BGR/grey.
cv::Mat Montage(const std::vector<cv::Mat>& frames, const std::vector<std::string>& labels,
                const MontageOptions& options = {});

// `inset` scaled to `fraction` of base's width, framed, in base's bottom-left corner (as the paper
// overlays the camera view on the simulator frames of Fig. 3). Both 8-bit BGR.
cv::Mat WithInset(const cv::Mat& base, const cv::Mat& inset, double fraction = 0.35);

// Encodes a PNG and writes it atomically (no half-written file); throws rb::Error naming the path.
void WritePng(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace rb
