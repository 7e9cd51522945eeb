#include "retractbench/task/pulling.h"

#include <cstdio>

#include "retractbench/common/validate.h"

namespace rb {

bool PullOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "max_pull_steps", max_pull_steps, 1, 1'000'000);
}

PullOutcome PullFromGrasp(RetractionTask& task, TaskPolicy& policy, const Eigen::Vector3d& start,
                          std::uint64_t seed, const PullOptions& options) {
  CheckValid(options, "pulling");
  PullOutcome o;
  o.start = start;
  task.Reset(start);
  policy.Reset(task, seed);
  const Scene& scene = task.scene();
  while (!task.grasped()) {
    const TaskStep s = task.Step(policy.Act(task));
    if (s.terminal || s.truncated) break;
  }
  o.peak_strain = task.max_strain();
  if (!task.grasped()) return o;
  o.grasped = true;
  o.grasp_step = task.steps();
  o.grasp_point = *task.grasp_point();
  o.grasp_to_attachment = scene.fat.DistanceToAttachment(o.grasp_point.x(), o.grasp_point.y());
  for (; o.pull_steps < options.max_pull_steps;) {
    const TaskStep s = task.Step(TowardAction(task.tip(), scene.target, scene.task.step));
    ++o.pull_steps;
    if (s.slipped) {
      o.slipped = true;
      break;
    }
    if (s.terminal) {
      o.reached = true;
      break;
    }
  }
  o.tear = task.tear();
  o.peak_strain = task.max_strain();
  return o;
}

std::string PullCsvHeader() {
  return "who,start_index,start_x_mm,start_y_mm,start_z_mm,grasped,grasp_step,grasp_x_mm,grasp_y_mm,"
         "grasp_z_mm,grasp_to_attachment_mm,pull_steps,slipped,tear,peak_strain,reached\n";
}

std::string PullCsvRow(const std::string& who, int start_index, const PullOutcome& o) {
  char buf[512];
  const Eigen::Vector3d s = o.start * 1e3, g = o.grasp_point * 1e3;
  int n = std::snprintf(buf, sizeof buf, "%s,%d,%.9g,%.9g,%.9g,%d,", who.c_str(), start_index, s.x(), s.y(), s.z(),
                        o.grasped ? 1 : 0);
  if (o.grasped) {
    n += std::snprintf(buf + n, sizeof buf - n, "%d,%.9g,%.9g,%.9g,%.9g,", o.grasp_step, g.x(), g.y(), g.z(),
                       o.grasp_to_attachment * 1e3);
  } else {
    n += std::snprintf(buf + n, sizeof buf - n, ",,,,,");
  }
  std::snprintf(buf + n, sizeof buf - n, "%d,%d,%d,%.9g,%d\n", o.pull_steps, o.slipped ? 1 : 0, o.tear ? 1 : 0,
                o.peak_strain, o.reached ? 1 : 0);
  return buf;
}

}  // namespace rb
