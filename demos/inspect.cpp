#include "retractbench/demos/inspect.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <limits>
#include <optional>
#include <set>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

bool TopViewOptions::IsValid(std::string* why) const {
  return valid::Positive(why, "pixels_per_mm", pixels_per_mm, 100.0) &&
         valid::InRange(why, "margin_mm", margin_mm, 0.0, 1000.0);
}
namespace {

constexpr double kCm = 100.0;  // state units per metre

Eigen::Vector3d Tip(const TaskState& s) { return Eigen::Vector3d(s[0], s[1], s[2]) / kCm; }

nlohmann::json MmOrNull(double metres) {
  return std::isfinite(metres) ? nlohmann::json(metres * 1e3) : nlohmann::json(nullptr);
}

}  // namespace

DemoStats InspectDemos(const DemoSet& demos, const Scene& scene) {
  DemoStats st;
  st.episodes = static_cast<int>(demos.episodes.size());
  st.steps = demos.num_steps();
  if (st.episodes == 0) return st;
  std::set<std::vector<double>> distinct;
  int successes = 0;
  double grasp_sum = 0;
  st.length_min = std::numeric_limits<int>::max();
  for (const RecordedEpisode& e : demos.episodes) {
    successes += e.success();
    const int n = static_cast<int>(e.steps.size());
    st.length_min = std::min(st.length_min, n);
    st.length_max = std::max(st.length_max, n);
    std::vector<double> key;
    key.reserve(e.steps.size() * 15);
    bool grasp_seen = false;
    for (const DemoStep& s : e.steps) {
      key.insert(key.end(), s.state.begin(), s.state.end());
      key.insert(key.end(), s.action.begin(), s.action.end());
      if (!grasp_seen && s.state[11] == 1.0) {
        grasp_seen = true;
        const double d = (Tip(s.state).head<2>() - scene.tumour.centre.head<2>()).norm();
        grasp_sum += d;
        st.grasp_to_tumour_max = std::isnan(st.grasp_to_tumour_max) ? d : std::max(st.grasp_to_tumour_max, d);
        ++st.grasped_episodes;
      }
    }
    distinct.insert(std::move(key));
  }
  st.success_rate = static_cast<double>(successes) / st.episodes;
  st.distinct_episodes = static_cast<int>(distinct.size());
  if (st.grasped_episodes > 0) st.grasp_to_tumour_mean = grasp_sum / st.grasped_episodes;
  st.length_mean = static_cast<double>(st.steps) / st.episodes;
  return st;
}

nlohmann::json ToJson(const DemoStats& st) {
  nlohmann::json j;
  j["episodes"] = st.episodes;
  j["steps"] = st.steps;
  j["success_rate"] = st.success_rate;
  j["distinct_episodes"] = st.distinct_episodes;
  j["grasped_episodes"] = st.grasped_episodes;
  j["grasp_to_tumour_mm"] = {{"mean", MmOrNull(st.grasp_to_tumour_mean)}, {"max", MmOrNull(st.grasp_to_tumour_max)}};
  j["length"] = {{"mean", st.length_mean}, {"min", st.length_min}, {"max", st.length_max}};
  return j;
}

void WriteTopViewPng(const DemoSet& demos, const Scene& scene, const std::filesystem::path& path,
                     const TopViewOptions& options) {
  CheckValid(options, "top view");
  // Frame in mm: the kidney's outline plus a margin, which holds the flap, box and p_T too.
  const Eigen::Vector3d& kc = scene.kidney.centre;
  const Eigen::Vector3d& ka = scene.kidney.semi_axes;
  double x0 = (kc.x() - ka.x()) * 1e3, x1 = (kc.x() + ka.x()) * 1e3;
  double y0 = (kc.y() - ka.y()) * 1e3, y1 = (kc.y() + ka.y()) * 1e3;
  x0 = std::min({x0, scene.fat.x_min * 1e3, scene.training_starts.min.x() * 1e3, scene.target.x() * 1e3}) - options.margin_mm;
  x1 = std::max({x1, scene.fat.x_max * 1e3, scene.training_starts.max.x() * 1e3, scene.target.x() * 1e3}) + options.margin_mm;
  y0 = std::min({y0, scene.fat.y_min * 1e3, scene.training_starts.min.y() * 1e3}) - options.margin_mm;
  y1 = std::max({y1, scene.fat.y_max * 1e3, scene.training_starts.max.y() * 1e3}) + options.margin_mm;
  const double s = options.pixels_per_mm;
  const int title = 24;  // px band above the picture for the caption
  const int width = static_cast<int>(std::ceil((x1 - x0) * s));
  const int height = static_cast<int>(std::ceil((y1 - y0) * s)) + title;
  auto px = [&](double x_m, double y_m) {
    return cv::Point(static_cast<int>(std::lround((x_m * 1e3 - x0) * s)),
                     title + static_cast<int>(std::lround((y1 - y_m * 1e3) * s)));
  };
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int aa = cv::LINE_AA;
  // Kidney outline (top view of the ellipsoid), fat flap, attachment edge, tumour, training box.
  cv::ellipse(img, px(kc.x(), kc.y()), cv::Size(static_cast<int>(ka.x() * 1e3 * s), static_cast<int>(ka.y() * 1e3 * s)),
              0, 0, 360, cv::Scalar(150, 150, 190), 2, aa);
  const FatFlap& f = scene.fat;
  cv::rectangle(img, px(f.x_min, f.y_max), px(f.x_max, f.y_min), cv::Scalar(200, 235, 250), cv::FILLED);
  cv::rectangle(img, px(f.x_min, f.y_max), px(f.x_max, f.y_min), cv::Scalar(90, 170, 220), 2, aa);
  cv::Point a0, a1;
  switch (f.attachment) {
    case Edge::kXMin: a0 = px(f.x_min, f.y_min); a1 = px(f.x_min, f.y_max); break;
    case Edge::kXMax: a0 = px(f.x_max, f.y_min); a1 = px(f.x_max, f.y_max); break;
    case Edge::kYMin: a0 = px(f.x_min, f.y_min); a1 = px(f.x_max, f.y_min); break;
    case Edge::kYMax: a0 = px(f.x_min, f.y_max); a1 = px(f.x_max, f.y_max); break;
  }
  cv::line(img, a0, a1, cv::Scalar(40, 90, 140), 5, aa);
  const Box& box = scene.training_starts;
  cv::rectangle(img, px(box.min.x(), box.max.y()), px(box.max.x(), box.min.y()), cv::Scalar(170, 170, 170), 1, aa);
  const Eigen::Vector3d& q = scene.tumour.centre;
  cv::circle(img, px(q.x(), q.y()), static_cast<int>(scene.tumour.radius * 1e3 * s), cv::Scalar(60, 60, 220), 2, aa);
  cv::circle(img, px(q.x(), q.y()), static_cast<int>(8 * s), cv::Scalar(60, 60, 220), 1, aa);  // 8 mm
  // Paths, coloured by episode (hue around the wheel), start squares, grasp dots.
  const int n = static_cast<int>(demos.episodes.size());
  for (int e = 0; e < n; ++e) {
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(static_cast<int>(170.0 * e / std::max(1, n)), 220, 200)), bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
    const cv::Scalar colour(c[0], c[1], c[2]);
    std::vector<cv::Point> line;
    std::optional<cv::Point> grasp;
    for (const DemoStep& st : demos.episodes[e].steps) {
      const Eigen::Vector3d p = Tip(st.state);
      line.push_back(px(p.x(), p.y()));
      if (!grasp && st.state[11] == 1.0) grasp = line.back();
    }
    if (line.empty()) continue;
    cv::polylines(img, line, false, colour, 1, aa);
    cv::rectangle(img, line.front() - cv::Point(3, 3), line.front() + cv::Point(3, 3), colour, cv::FILLED);
    if (grasp) cv::circle(img, *grasp, 4, colour, cv::FILLED, aa);
  }
  const cv::Point t = px(scene.target.x(), scene.target.y());
  cv::drawMarker(img, t, cv::Scalar(0, 0, 0), cv::MARKER_CROSS, 18, 2, aa);
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  cv::putText(img, "p_T", t + cv::Point(8, -8), font, 0.5, cv::Scalar(0, 0, 0), 1, aa);
  cv::putText(img, "attachment", a0 + cv::Point(6, -6), font, 0.45, cv::Scalar(40, 90, 140), 1, aa);
  cv::putText(img, std::to_string(n) + " episodes (top view; squares: starts, dots: grasps, circles: tumour, 8 mm)",
              cv::Point(8, 18), font, 0.45, cv::Scalar(0, 0, 0), 1, aa);
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", img, png)) throw Error(path.string() + ": PNG encoding failed");
  WriteFileAtomic(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace rb
