#include "retractbench/demos/human_like_expert.h"

#include <algorithm>
#include <cmath>
#include "retractbench/common/validate.h"

namespace rb {

HumanLikeExpert::HumanLikeExpert(HumanLikeExpertOptions options)
    : options_(CheckValid(options, "human-like expert")) {}

bool HumanLikeExpertOptions::IsValid(std::string* why) const {
  using valid::InRange;
  using valid::That;
  return InRange(why, "grasp_radius", grasp_radius, 0.0, 0.1) &&
         InRange(why, "hover_min", hover_min, 0.0, 0.1) &&
         InRange(why, "hover_max", hover_max, hover_min, 0.1) &&
         valid::Positive(why, "speed_min", speed_min, 0.1) &&
         InRange(why, "speed_max", speed_max, speed_min, 0.1) &&
         valid::Positive(why, "descent_speed_min", descent_speed_min, 0.1) &&
         InRange(why, "descent_speed_max", descent_speed_max, descent_speed_min, 0.1) &&
         InRange(why, "bend", bend, 0.0, 10.0) &&
         InRange(why, "overshoot_min", overshoot_min, 0.0, 0.1) &&
         InRange(why, "overshoot_max", overshoot_max, overshoot_min, 0.1) &&
         InRange(why, "tremor", tremor, 0.0, 0.1) &&
         InRange(why, "tremor_steps", tremor_steps, 1.0, 1e6) &&
         InRange(why, "hesitation_rate", hesitation_rate, 0.0, 1.0) &&
         InRange(why, "hesitation_min_steps", hesitation_min_steps, 0, 1'000'000) &&
         InRange(why, "hesitation_max_steps", hesitation_max_steps, hesitation_min_steps, 1'000'000) &&
         InRange(why, "fallback_after_steps", fallback_after_steps, 0, 1'000'000);
}
namespace {

constexpr double kFadeLength = 5e-3;   // m: the wander fades in and out over this much path
constexpr double kSampleSpacing = 1e-4;  // m between stored path points

Eigen::Vector2d UnitOr(const Eigen::Vector2d& v, const Eigen::Vector2d& fallback) {
  return v.norm() > 1e-6 ? Eigen::Vector2d(v.normalized()) : fallback;
}

}  // namespace

HumanLikeExpert::Path HumanLikeExpert::Bezier(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                              const Eigen::Vector3d& p2, const Eigen::Vector3d& p3,
                                              double peak_speed) const {
  Path path;
  path.peak_speed = peak_speed;
  const double hull = (p1 - p0).norm() + (p2 - p1).norm() + (p3 - p2).norm();
  const int n = std::max(2, static_cast<int>(std::ceil(hull / kSampleSpacing)));
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n, u = 1 - t;
    path.points.push_back(u * u * u * p0 + 3 * u * u * t * p1 + 3 * u * t * t * p2 + t * t * t * p3);
  }
  path.arc.push_back(0);
  for (std::size_t i = 1; i < path.points.size(); ++i) {
    path.arc.push_back(path.arc.back() + (path.points[i] - path.points[i - 1]).norm());
  }
  return path;
}

HumanLikeExpert::Path HumanLikeExpert::Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                            double peak_speed) const {
  return Bezier(a, a + (b - a) / 3, a + 2 * (b - a) / 3, b, peak_speed);
}

Eigen::Vector3d HumanLikeExpert::PointAt(const Path& path, double s) const {
  const auto it = std::upper_bound(path.arc.begin(), path.arc.end(), s);
  if (it == path.arc.end()) return path.points.back();
  const std::size_t i = static_cast<std::size_t>(it - path.arc.begin());
  if (i == 0) return path.points.front();
  const double span = path.arc[i] - path.arc[i - 1];
  const double w = span > 0 ? (s - path.arc[i - 1]) / span : 0;
  return (1 - w) * path.points[i - 1] + w * path.points[i];
}

void HumanLikeExpert::Reset(const RetractionTask& task, std::uint64_t seed) {
  const HumanLikeExpertOptions& o = options_;
  rng_ = Rng(MixSeed(seed));
  paths_.clear();
  current_ = 0;
  s_ = 0;
  hold_ = 0;
  retracting_ = false;
  wander_.setZero();
  const Scene& scene = task.scene();
  const Eigen::Vector3d p0 = task.tip();
  hand_ = p0;

  // Grasp target: uniform over a disc around the tumour centroid (top view).
  const Eigen::Vector3d& q = scene.tumour.centre;
  const double r = o.grasp_radius * std::sqrt(rng_.Uniform());
  const double phi = rng_.Uniform(0, 2 * M_PI);
  const double fat_top = q.z() + scene.tumour.radius + scene.fat.thickness;
  const Eigen::Vector3d hover(q.x() + r * std::cos(phi), q.y() + r * std::sin(phi),
                              fat_top + rng_.Uniform(o.hover_min, o.hover_max));
  // The descent aims at the tumour centre's height: the gripper closes on the fat well before.
  grasp_target_ = Eigen::Vector3d(hover.x(), hover.y(), q.z());

  // Approach: a cubic Bezier bulging sideways (maybe an S), its height easing from the start's
  // to the hover's so it never dips toward the fat; it ends past the hover point (overshoot).
  const Eigen::Vector3d travel = hover - p0;
  const double length = travel.head<2>().norm();
  const Eigen::Vector2d u = UnitOr(travel.head<2>(), Eigen::Vector2d(std::cos(phi), std::sin(phi)));
  const Eigen::Vector2d n(-u.y(), u.x());
  Eigen::Vector3d p1 = p0 + travel / 3, p2 = p0 + 2 * travel / 3;
  p1.head<2>() += n * rng_.Uniform(-o.bend, o.bend) * length;
  p2.head<2>() += n * rng_.Uniform(-o.bend, o.bend) * length;
  p1.z() = p0.z() + rng_.Uniform(0.3, 0.9) * travel.z();
  p2.z() = hover.z();
  const Eigen::Vector2d arrive = UnitOr((hover - p2).head<2>(), u);
  Eigen::Vector3d past = hover;
  past.head<2>() += arrive * rng_.Uniform(o.overshoot_min, o.overshoot_max);
  paths_.push_back(Bezier(p0, p1, p2, past, rng_.Uniform(o.speed_min, o.speed_max)));

  Path correct = Line(past, hover, o.descent_speed_max);
  correct.pause_after = rng_.UniformInt(0, 15);  // settle over the target before going down
  paths_.push_back(std::move(correct));

  Path descend = Line(hover, grasp_target_, rng_.Uniform(o.descent_speed_min, o.descent_speed_max));
  descend.tremor = 0.5;  // steadier near the tissue
  paths_.push_back(std::move(descend));
}

void HumanLikeExpert::PlanRetraction(const RetractionTask& task) {
  const HumanLikeExpertOptions& o = options_;
  retracting_ = true;
  paths_.clear();
  current_ = 0;
  s_ = 0;
  hold_ = rng_.UniformInt(0, 10);  // a beat after the jaws close
  const Eigen::Vector3d g = task.tip(), target = task.scene().target;
  hand_ = g;
  // Lift first (the control point above the grasp), then swing over to p_T.
  const Eigen::Vector3d p1 = g + Eigen::Vector3d(rng_.Uniform(-3e-3, 3e-3), rng_.Uniform(-4e-3, 4e-3),
                                                 rng_.Uniform(8e-3, 18e-3));
  const Eigen::Vector3d p2 = target + Eigen::Vector3d(rng_.Uniform(0, 12e-3), rng_.Uniform(-8e-3, 8e-3),
                                                      rng_.Uniform(-4e-3, 4e-3));
  paths_.push_back(Bezier(g, p1, p2, target, rng_.Uniform(o.speed_min, o.speed_max)));
}

void HumanLikeExpert::AdvanceHand(const RetractionTask& task) {
  const HumanLikeExpertOptions& o = options_;
  if (hold_ > 0) {  // a hesitation: the hand stays still
    --hold_;
    return;
  }
  if (current_ >= paths_.size()) return;
  const Path& path = paths_[current_];
  const double length = path.arc.back();
  if (s_ >= length) {
    // Move on once the tip has caught up with the end of this path.
    if ((task.tip() - hand_).cwiseAbs().maxCoeff() <= 0.5 * task.scene().task.step + 1e-12) {
      ++current_;
      s_ = 0;
    }
    return;
  }
  if (s_ > kFadeLength && length - s_ > kFadeLength && rng_.Chance(o.hesitation_rate)) {
    hold_ = rng_.UniformInt(o.hesitation_min_steps, o.hesitation_max_steps);
    return;
  }
  const double speed = path.peak_speed * (0.25 + 0.75 * std::sin(M_PI * s_ / length));
  s_ = std::min(length, s_ + speed);
  const double rho = std::exp(-1.0 / o.tremor_steps);
  for (int i = 0; i < 3; ++i) {
    wander_[i] = rho * wander_[i] + o.tremor * std::sqrt(1 - rho * rho) * rng_.Normal();
  }
  const double fade = std::clamp(std::min(s_, length - s_) / kFadeLength, 0.0, 1.0) * path.tremor;
  hand_ = task.scene().workspace.Clamp(PointAt(path, s_) + fade * wander_);
  if (s_ >= length) hold_ = path.pause_after;
}

TaskAction HumanLikeExpert::Act(const RetractionTask& task) {
  // A safety net, never reached by the shipped set: a slipped grasp or a blocked descent.
  if (task.steps() >= options_.fallback_after_steps) return fallback_.Act(task);
  if (task.grasped() && !retracting_) PlanRetraction(task);
  AdvanceHand(task);
  return TowardAction(task.tip(), hand_, task.scene().task.step);
}

}  // namespace rb
