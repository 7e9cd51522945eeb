#include "retractbench/task/policies.h"

#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

bool ExpertOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "hover_clearance", hover_clearance, 0.0, 0.1);
}

ExpertPolicy::ExpertPolicy(ExpertOptions options) : options_(CheckValid(options, "expert")) {}

TaskAction TowardAction(const Eigen::Vector3d& from, const Eigen::Vector3d& goal, double step) {
  TaskAction a{0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    const double d = goal[i] - from[i];
    if (d > 0.5 * step) a[i] = 1;
    if (d < -0.5 * step) a[i] = -1;
  }
  return a;
}

TaskAction ExpertPolicy::Act(const RetractionTask& task) {
  const Scene& s = task.scene();
  const Eigen::Vector3d& p = task.tip();
  const double step = s.task.step;
  if (task.grasped()) return TowardAction(p, s.target, step);
  const Eigen::Vector3d& q = s.tumour.centre;
  const double hover = q.z() + s.tumour.radius + s.fat.thickness + options_.hover_clearance;
  const Eigen::Vector2d offset = q.head<2>() - p.head<2>();
  if (offset.cwiseAbs().maxCoeff() > 0.5 * step) {
    // Travel above the fat, climbing first if the start is low.
    const Eigen::Vector3d goal(q.x(), q.y(), std::max(p.z(), hover));
    TaskAction a = TowardAction(p, goal, step);
    if (p.z() < hover) a[0] = a[1] = 0;
    return a;
  }
  return {0, 0, -1};  // over the tumour: descend until the gripper closes
}

TaskAction AttachmentPolicy::Act(const RetractionTask& task) {
  if (task.grasped()) return TowardAction(task.tip(), task.scene().target, task.scene().task.step);
  return {0, 0, -1};
}

TaskAction RandomPolicy::Act(const RetractionTask&) {
  TaskAction a;
  for (int& v : a) v = static_cast<int>(rng_() % 3) - 1;
  return a;
}

std::unique_ptr<TaskPolicy> MakeScriptedPolicy(const std::string& name) {
  if (name == "expert") return std::make_unique<ExpertPolicy>();
  if (name == "attachment") return std::make_unique<AttachmentPolicy>();
  if (name == "random") return std::make_unique<RandomPolicy>();
  throw Error("unknown policy '" + name + "' (expected expert, attachment, random or a run folder)");
}

}  // namespace rb
