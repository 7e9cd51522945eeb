#include "retractbench/render/images.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

bool AnnotationOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "scale", scale, 1, 16);
}

bool MontageOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "gap_px", gap_px, 0, 1000) &&
         valid::InRange(why, "label_height_px", label_height_px, 0, 1000);
}

cv::Mat AnnotateExposure(const ExposureImages& images, const ExposureMeasurement& m,
                         const AnnotationOptions& options) {
  CheckValid(options, "AnnotateExposure");
  if (images.colour.empty() || images.colour.type() != CV_8UC3) {
    throw Error("AnnotateExposure: expected an 8-bit BGR colour image");
  }
  const int s = std::max(1, options.scale);
  cv::Mat out;
  cv::resize(images.colour, out, cv::Size(), s, s, cv::INTER_NEAREST);
  // Circle centre in fixed point (4 fractional bits) so the sub-pixel ROI centre is drawn where
  // it is; pixel (r, c) of the input spans [c, c+1) so its corner maps to s*c.
  constexpr int kShift = 4;
  const cv::Point centre(int(std::lround(m.roi_centre_px.x() * s * (1 << kShift))),
                         int(std::lround(m.roi_centre_px.y() * s * (1 << kShift))));
  cv::circle(out, centre, int(std::lround(m.roi_radius_px * s * (1 << kShift))), options.roi_bgr,
             1, cv::LINE_AA, kShift);
  if (!images.tumour_mask.empty()) {
    cv::Mat mask;
    cv::resize(images.tumour_mask, mask, cv::Size(), s, s, cv::INTER_NEAREST);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(out, contours, -1, options.mask_bgr, 1, cv::LINE_8);
  }
  if (options.label) {
    char text[96];
    std::snprintf(text, sizeof text, "TE %.0f%% (%d/%d px)", 100 * m.te, m.visible_px,
                  m.total_px);
    cv::putText(out, text, cv::Point(6, 6 + 14 * s / 2 + 8), cv::FONT_HERSHEY_SIMPLEX,
                0.25 * s, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  return out;
}

cv::Mat Montage(const std::vector<cv::Mat>& frames, const std::vector<std::string>& labels,
                const MontageOptions& options) {
  CheckValid(options, "Montage");
  if (frames.empty()) throw Error("Montage: expected at least one frame");
  const int height = frames.front().rows;
  std::vector<cv::Mat> scaled;
  int width = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const cv::Mat& f = frames[i];
    if (f.empty() || f.depth() != CV_8U || (f.channels() != 3 && f.channels() != 1)) {
      throw Error("Montage: frame " + std::to_string(i) + " is not an 8-bit BGR or grey image");
    }
    cv::Mat bgr = f;
    if (f.channels() == 1) cv::cvtColor(f, bgr, cv::COLOR_GRAY2BGR);
    if (bgr.rows != height) {
      const int w = std::max(1, int(std::lround(double(bgr.cols) * height / bgr.rows)));
      cv::resize(bgr, bgr, cv::Size(w, height), 0, 0, cv::INTER_AREA);
    }
    width += bgr.cols + (i ? options.gap_px : 0);
    scaled.push_back(bgr);
  }
  const int label_h = std::max(0, options.label_height_px);
  cv::Mat out(height + label_h, width, CV_8UC3, options.background_bgr);
  int x = 0;
  for (size_t i = 0; i < scaled.size(); ++i) {
    scaled[i].copyTo(out(cv::Rect(x, label_h, scaled[i].cols, height)));
    if (i < labels.size() && !labels[i].empty() && label_h > 0) {
      const double font = std::min(0.6, label_h / 40.0);
      int baseline = 0;
      const cv::Size size =
          cv::getTextSize(labels[i], cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
      const int tx = x + std::max(0, (scaled[i].cols - size.width) / 2);
      cv::putText(out, labels[i], cv::Point(tx, (label_h + size.height) / 2),
                  cv::FONT_HERSHEY_SIMPLEX, font, options.text_bgr, 1, cv::LINE_AA);
    }
    x += scaled[i].cols + options.gap_px;
  }
  return out;
}

cv::Mat WithInset(const cv::Mat& base, const cv::Mat& inset, double fraction) {
  if (base.type() != CV_8UC3 || inset.type() != CV_8UC3) {
    throw Error("WithInset: expected two 8-bit BGR images");
  }
  cv::Mat out = base.clone();
  const int w = std::clamp(int(std::lround(fraction * base.cols)), 1, base.cols - 4);
  const int h = std::clamp(int(std::lround(double(w) * inset.rows / inset.cols)), 1, base.rows - 4);
  cv::Mat small;
  cv::resize(inset, small, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  const cv::Rect where(2, base.rows - h - 2, w, h);
  small.copyTo(out(where));
  cv::rectangle(out, where + cv::Point(-1, -1) + cv::Size(2, 2), cv::Scalar(255, 255, 255), 1);
  return out;
}

void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  bool ok = false;
  try {
    ok = !image.empty() && cv::imencode(".png", image, bytes);
  } catch (const cv::Exception& e) {
    throw Error(path.string() + ": cannot encode PNG: " + e.what());
  }
  if (!ok) throw Error(path.string() + ": cannot encode PNG (empty or unsupported image)");
  try {
    WriteFileAtomic(path,
                    std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  } catch (const std::filesystem::filesystem_error& e) {
    // Creating the parent folder failed (e.g. a file is in the way): still an rb::Error.
    throw Error(path.string() + ": cannot write: " + e.code().message());
  }
}

}  // namespace rb
