#pragma once
// The retraction MDP of Pore et al. (ISMR 2021), Sec. III-IV, on any tissue backend:
//   state  (12): p_t (3), q (3), p_T (3), |p_t - q|, |p_t - p_T|, g_t      [lengths in cm, or
//          the units of scene.task.observation_scale]
//   action (3 branches): beta in {-1, 0, +1} per axis; the tip moves beta * step (0.5 mm)
//   grasp: automatic when the tip comes within grasp_distance (2 mm) of the fat's upper surface;
//          the fat nodes within capture_radius (4 mm) of the grasp point then follow the tip
//   reward (eq. 2): before grasp -|p_t - q| k - 0.5, after grasp -|p_t - p_T| k,
//          k = 0.5 / (workspace diagonal), so rewards lie in (-1, -0.5) and (-0.5, 0]
//   success: grasped and |p_t - p_T| <= success_distance: terminal (exposure measured, then the
//          grasp is released); truncation after max_steps.
// Beyond the paper: the tip is clamped to the workspace and may not enter kidney or tumour; the
// largest strain of the episode is tracked (a tear when above tear_strain, recorded only); above
// slip_strain the grasp slips free so no backend is stretched without bound.
#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "retractbench/backends/flap.h"
#include "retractbench/backends/scene.h"
#include "retractbench/backends/tissue.h"

namespace rb {

using TaskState = std::array<double, 12>;
using TaskAction = std::array<int, 3>;  // each in {-1, 0, +1}

struct TaskStep {
  TaskState state;
  double reward = 0;
  bool terminal = false;   // success
  bool truncated = false;  // max_steps reached
  bool grasped_now = false;
  bool slipped = false;
};

// The state the policy sees with the tip at `tip` (m) and gripper `grasped`: what
// RetractionTask::State() returns, for any point (e.g. to map a policy over the workspace).
TaskState TaskStateAt(const Scene& scene, const Eigen::Vector3d& tip, bool grasped);

// Measures tumour exposure of the current scene (fat mesh from the backend); returns TE in [0, 1].
using ExposureFunction = std::function<double(const Scene&, const TissueBackend&)>;

class RetractionTask {
 public:
  // Takes ownership of a settled backend.
  RetractionTask(const Scene& scene, std::unique_ptr<TissueBackend> tissue);

  // Teleports the tip to `start` (m) and restores the tissue's rest state. `start` must lie in
  // the workspace and outside kidney and tumour.
  TaskState Reset(const Eigen::Vector3d& start);
  // A start on a retraction path (a diagnostic, not the paper's protocol): Reset(grasp_tip), the
  // gripper closed there (throws rb::Error if the fat is out of reach), then `path` stepped with
  // the tissue (stopping early if the grasp slips, and before the step that would reach p_T),
  // and the step count set back to 0 so the episode still has max_steps of its own.
  TaskState ResetGrasped(const Eigen::Vector3d& grasp_tip, const std::vector<TaskAction>& path);
  TaskStep Step(const TaskAction& action);

  void set_exposure_function(ExposureFunction f) { exposure_ = std::move(f); }

  TaskState State() const;
  const Eigen::Vector3d& tip() const { return tip_; }
  bool grasped() const { return grasped_; }
  int steps() const { return steps_; }
  double max_strain() const { return max_strain_; }
  bool tear() const { return max_strain_ > scene_.task.tear_strain; }
  bool success() const { return success_; }
  // Where the first grasp of the episode closed (closest point on the fat), m.
  const std::optional<Eigen::Vector3d>& grasp_point() const { return grasp_point_; }
  // Exposure measured at success (NaN without an exposure function or success).
  double exposure() const { return exposure_value_; }
  double k() const { return k_; }
  double Reward() const;

  const Scene& scene() const { return scene_; }
  const TissueBackend& tissue() const { return *tissue_; }
  TissueBackend& tissue() { return *tissue_; }

  // Distance from a point to the fat's upper surface (m; +inf beyond the grasp range), on the
  // current mesh.
  double DistanceToFat(const Eigen::Vector3d& p, Eigen::Vector3d* closest_mid = nullptr);

  // Is p an allowed tip position (inside the workspace, outside kidney and tumour)?
  bool Allowed(const Eigen::Vector3d& p) const;
  // Where `action` would move the tip from where it is (Step's motion rule), m.
  Eigen::Vector3d MovedTip(const TaskAction& action) const;

 private:
  void TryGrasp();
  void RefreshSurface();

  Scene scene_;
  std::unique_ptr<TissueBackend> tissue_;
  double k_;
  Eigen::Vector3d tip_ = Eigen::Vector3d::Zero();
  bool grasped_ = false;
  bool success_ = false;
  bool tissue_dirty_ = true;   // positions differ from the rest state
  bool tissue_moving_ = false; // released tissue still settling: keep stepping it
  bool surface_stale_ = true;  // the surface-distance grid predates the last tissue step
  int steps_ = 0;
  int still_steps_ = 0;
  double max_strain_ = 0;
  double rest_kinetic_bound_ = 0;
  std::optional<Eigen::Vector3d> grasp_point_;
  double exposure_value_;
  ExposureFunction exposure_;
  std::unique_ptr<SurfaceDistance> surface_;
  Eigen::Vector3d surface_lo_, surface_hi_;
};

}  // namespace rb
