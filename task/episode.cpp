#include "retractbench/task/episode.h"

#include <cmath>
#include <cstdio>

namespace rb {
namespace {

nlohmann::json Mm(const Eigen::Vector3d& p) { return {p.x() * 1e3, p.y() * 1e3, p.z() * 1e3}; }
nlohmann::json MmOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v * 1e3) : nullptr; }

}  // namespace

EpisodeResult RunEpisode(RetractionTask& task, TaskPolicy& policy, const Eigen::Vector3d& start,
                         std::uint64_t seed, const std::function<void(const RetractionTask&)>& on_step) {
  EpisodeResult r;
  r.backend = task.tissue().name();
  r.policy = policy.name();
  r.start = start;
  task.Reset(start);
  policy.Reset(task, seed);
  for (;;) {
    const TaskStep s = task.Step(policy.Act(task));
    r.episode_return += s.reward;
    if (on_step) on_step(task);
    if (s.terminal || s.truncated) break;
  }
  const Scene& scene = task.scene();
  r.steps = task.steps();
  r.success = task.success();
  r.grasp_point = task.grasp_point();
  r.grasped = r.grasp_point.has_value();
  if (r.grasp_point) {
    r.grasp_to_tumour = (r.grasp_point->head<2>() - scene.tumour.centre.head<2>()).norm();
    r.grasp_to_attachment = scene.fat.DistanceToAttachment(r.grasp_point->x(), r.grasp_point->y());
  }
  r.max_strain = task.max_strain();
  r.tear = task.tear();
  r.exposure = task.exposure();
  return r;
}

void EpisodeTrace::Record(const RetractionTask& t) {
  const Eigen::Vector3d p = t.tip() * 1e3;
  char row[256];
  std::snprintf(row, sizeof row, "%d,%.9g,%.9g,%.9g,%d,%.9g,%.9g,%.9g,%.9g\n", t.steps(), p.x(),
                p.y(), p.z(), t.grasped() ? 1 : 0, t.Reward(),
                (t.tip() - t.scene().tumour.centre).norm() * 1e3,
                (t.tip() - t.scene().target).norm() * 1e3, t.max_strain());
  csv_ += row;
  ++rows_;
}

nlohmann::json ToJson(const EpisodeResult& r) {
  nlohmann::json j;
  j["backend"] = r.backend;
  j["policy"] = r.policy;
  j["start_mm"] = Mm(r.start);
  j["steps"] = r.steps;
  j["success"] = r.success;
  j["grasped"] = r.grasped;
  j["grasp_point_mm"] = r.grasp_point ? Mm(*r.grasp_point) : nlohmann::json(nullptr);
  j["grasp_to_tumour_mm"] = MmOrNull(r.grasp_to_tumour);
  j["grasp_to_attachment_mm"] = MmOrNull(r.grasp_to_attachment);
  j["return"] = r.episode_return;
  j["max_strain"] = r.max_strain;
  j["tear"] = r.tear;
  j["exposure"] = std::isfinite(r.exposure) ? nlohmann::json(r.exposure) : nlohmann::json(nullptr);
  return j;
}

}  // namespace rb
