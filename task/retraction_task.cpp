#include "retractbench/task/retraction_task.h"

#include <cmath>
#include <limits>

#include "retractbench/common/error.h"

namespace rb {
namespace {

std::string Mm(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f) mm", p.x() * 1e3, p.y() * 1e3, p.z() * 1e3);
  return buf;
}

}  // namespace

RetractionTask::RetractionTask(const Scene& scene, std::unique_ptr<TissueBackend> tissue)
    : scene_(scene),
      tissue_(std::move(tissue)),
      k_(0.5 / scene.workspace.Diagonal()),
      exposure_value_(std::numeric_limits<double>::quiet_NaN()) {
  if (!tissue_) throw Error("retraction task: no tissue backend");
  rest_kinetic_bound_ = RestKineticEnergyBound(tissue_->lattice());
  RefreshSurface();
}

bool RetractionTask::Allowed(const Eigen::Vector3d& p) const {
  return scene_.workspace.Contains(p) && scene_.kidney.Level(p) >= 1.0 &&
         !scene_.tumour.Contains(p);
}

TaskState RetractionTask::Reset(const Eigen::Vector3d& start) {
  if (!Allowed(start)) {
    throw Error("start " + Mm(start) + ": expected a point inside the workspace and outside " +
                "kidney and tumour");
  }
  if (tissue_dirty_ || !tissue_->grasped().empty()) {
    tissue_->Restore(tissue_->rest_state());
    tissue_dirty_ = false;
    RefreshSurface();
  }
  tip_ = start;
  grasped_ = false;
  success_ = false;
  tissue_moving_ = false;
  steps_ = 0;
  still_steps_ = 0;
  max_strain_ = MaxStrain(tissue_->lattice(), tissue_->positions());
  grasp_point_.reset();
  exposure_value_ = std::numeric_limits<double>::quiet_NaN();
  return State();
}

Eigen::Vector3d RetractionTask::MovedTip(const TaskAction& action) const {
  // Move axis by axis; a component that would leave the workspace is clamped, one that would
  // enter kidney or tumour is dropped.
  Eigen::Vector3d tip = tip_;
  for (int axis = 0; axis < 3; ++axis) {
    if (action[axis] == 0) continue;
    Eigen::Vector3d next = tip;
    next[axis] += action[axis] * scene_.task.step;
    next = scene_.workspace.Clamp(next);
    if (Allowed(next)) tip = next;
  }
  return tip;
}

TaskState RetractionTask::ResetGrasped(const Eigen::Vector3d& grasp_tip, const std::vector<TaskAction>& path) {
  Reset(grasp_tip);
  TryGrasp();
  if (!grasped_) {
    throw Error("grasped start " + Mm(grasp_tip) + ": the gripper does not close there (the fat's upper " +
                "surface is farther than grasp_distance on this backend)");
  }
  for (const TaskAction& a : path) {
    // Stop short of a success (a variant's wider success radius would otherwise end the replay).
    if (!grasped_ || (MovedTip(a) - scene_.target).norm() <= scene_.task.success_distance) break;
    Step(a);
  }
  steps_ = 0;
  return State();
}

TaskState TaskStateAt(const Scene& scene, const Eigen::Vector3d& tip, bool grasped) {
  const Eigen::Vector3d& q = scene.tumour.centre;
  const Eigen::Vector3d& pT = scene.target;
  const double scale = scene.task.observation_scale;  // 100: cm, O(1) network inputs
  TaskState s;
  for (int i = 0; i < 3; ++i) {
    s[i] = tip[i] * scale;
    s[3 + i] = q[i] * scale;
    s[6 + i] = pT[i] * scale;
  }
  s[9] = (tip - q).norm() * scale;
  s[10] = (tip - pT).norm() * scale;
  s[11] = grasped ? 1.0 : 0.0;
  return s;
}

TaskState RetractionTask::State() const { return TaskStateAt(scene_, tip_, grasped_); }

double RetractionTask::Reward() const {
  if (grasped_) return -(tip_ - scene_.target).norm() * k_;
  return -(tip_ - scene_.tumour.centre).norm() * k_ - 0.5;
}

void RetractionTask::RefreshSurface() {
  surface_stale_ = false;
  const auto& x = tissue_->positions();
  surface_ = std::make_unique<SurfaceDistance>(tissue_->lattice(), x,
                                               scene_.task.grasp_distance + 0.5 * scene_.fat.thickness);
  surface_lo_ = x[0];
  surface_hi_ = x[0];
  for (const auto& p : x) {
    surface_lo_ = surface_lo_.cwiseMin(p);
    surface_hi_ = surface_hi_.cwiseMax(p);
  }
}

double RetractionTask::DistanceToFat(const Eigen::Vector3d& p, Eigen::Vector3d* closest_mid) {
  const double reach = scene_.task.grasp_distance + 0.5 * scene_.fat.thickness;
  // Quick reject: most free-motion steps are far from the flap's bounding box.
  if (((p - surface_lo_).array() < -reach).any() || ((p - surface_hi_).array() > reach).any()) {
    return std::numeric_limits<double>::infinity();
  }
  const double d = surface_->Query(p, closest_mid);
  return std::isfinite(d) ? std::max(0.0, d - 0.5 * scene_.fat.thickness) : d;
}

void RetractionTask::TryGrasp() {
  Eigen::Vector3d grasp_point;
  const double d = DistanceToFat(tip_, &grasp_point);
  if (!(d <= scene_.task.grasp_distance)) return;
  // The jaws close on the fat around the tip's closest point on the mid-surface.
  const auto& x = tissue_->positions();
  const FlapLattice& L = tissue_->lattice();
  std::vector<int> nodes;
  for (int i = 0; i < L.size(); ++i) {
    if (!L.is_pinned[i] && (x[i] - grasp_point).norm() <= scene_.task.capture_radius) {
      nodes.push_back(i);
    }
  }
  if (nodes.empty()) return;  // only pinned nodes in reach: nothing to hold
  tissue_->Grasp(nodes, tip_);
  grasped_ = true;
  tissue_dirty_ = true;
  tissue_moving_ = false;
  if (!grasp_point_) grasp_point_ = grasp_point;
}

TaskStep RetractionTask::Step(const TaskAction& action) {
  TaskStep out;
  if (success_) throw Error("retraction task: Step() after the terminal step; call Reset()");
  for (int a : action) {
    if (a < -1 || a > 1) throw Error("retraction task: action components must be -1, 0 or +1");
  }
  tip_ = MovedTip(action);
  ++steps_;

  if (grasped_) {
    tissue_->Step(tip_);
    surface_stale_ = true;
    const double strain = MaxStrain(tissue_->lattice(), tissue_->positions());
    max_strain_ = std::max(max_strain_, strain);
    if (strain > scene_.task.slip_strain) {
      tissue_->Release();
      grasped_ = false;
      tissue_moving_ = true;
      still_steps_ = 0;
      out.slipped = true;
    }
  } else if (tissue_moving_) {
    tissue_->Step(tip_);
    surface_stale_ = true;
    max_strain_ = std::max(max_strain_, MaxStrain(tissue_->lattice(), tissue_->positions()));
    still_steps_ = tissue_->KineticEnergy() < rest_kinetic_bound_ ? still_steps_ + 1 : 0;
    if (still_steps_ >= 30) tissue_moving_ = false;
  }
  if (!grasped_) {
    if (surface_stale_) RefreshSurface();
    if (!out.slipped) {
      TryGrasp();
      out.grasped_now = grasped_;
    }
  }

  out.reward = Reward();
  if (grasped_ && (tip_ - scene_.target).norm() <= scene_.task.success_distance) {
    success_ = true;
    out.terminal = true;
    if (exposure_) exposure_value_ = exposure_(scene_, *tissue_);
    tissue_->Release();
  } else if (steps_ >= scene_.task.max_steps) {
    out.truncated = true;
  }
  out.state = State();
  return out;
}

}  // namespace rb
