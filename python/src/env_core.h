#pragma once
// One retraction environment for the Python module: the suite's RetractionEnvironment (the same
// task, backend and branch mapping the trainers use) with gymnasium's reset/step semantics,
// rendering, the scripted expert's action, and a checkpointable state. No Python in here: the
// bindings (module.cpp) convert, so vec_core.h can step many of these without the GIL.
#include <opencv2/core.hpp>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "retractbench/common/random.h"
#include "retractbench/render/renderer.h"
#include "retractbench/task/policies.h"
#include "retractbench/task/retraction_environment.h"

namespace rb::py {

struct EnvOptions {
  std::string backend = "xpbd";  // a name of BackendNames()
  std::string scene;               // scene YAML; empty: data/scenes/phantom-v1.yaml
  std::string parameters;          // backend parameters YAML; empty: data/calibration/<backend>.yaml
  int max_episode_steps = 0;       // truncation; 0: the scene's task.max_steps (2500)
  bool measure_exposure = true;    // render TE at success (needs OSMesa; ~2 ms per success)
  bool IsValid(std::string* why) const;
};

// What a step returns and what gymnasium's info dict carries.
struct StepOutcome {
  TaskState observation{};
  double reward = 0;
  bool terminated = false, truncated = false;
  bool grasped = false;       // gripper closed after the step
  bool grasped_now = false;   // it closed in this step
  bool slipped = false;       // the grasp slipped free in this step (strain over slip_strain)
  bool tear = false;          // the episode's largest strain is over tear_strain so far
  bool success = false;       // grasped and within success_distance of p_T: terminated
  std::optional<double> exposure;  // TE measured at success; empty otherwise (never NaN)
  double max_strain = 0;
  int steps = 0;              // steps of the episode so far
  std::array<double, 3> tip_mm{};
};

class EnvCore {
 public:
  explicit EnvCore(const EnvOptions& options);
  EnvCore(const EnvCore&) = delete;
  EnvCore& operator=(const EnvCore&) = delete;

  // gymnasium's reset: a seed re-seeds the start sampler (else its stream continues; the first
  // reset without a seed uses seed 0, so runs are reproducible by default). `start` (m) replaces
  // the sampled start (the sampler is then not drawn).
  StepOutcome Reset(std::optional<std::uint64_t> seed, const std::optional<Eigen::Vector3d>& start);
  // Branch indices in {0, 1, 2} each (0 -> no motion, 1 -> -1, 2 -> +1). Throws rb::Error for
  // other values and std::logic_error before the first reset or after the episode ended.
  StepOutcome Step(const std::array<int, 3>& branches);
  bool needs_reset() const { return needs_reset_; }

  // The scene camera's view with the tool: 8-bit RGB, row 0 at the top.
  cv::Mat RenderRgb();
  // What the scripted expert (the demonstrations' source) would do now, as branch indices.
  std::array<int, 3> ExpertAction();

  // The whole state as JSON text: options, sampler state, the episode's start and its actions.
  // SetState() rebuilds it by replaying the episode on this environment (bit-identical, since
  // the task is deterministic; costs the episode's steps again). Throws rb::Error on a state of
  // other options or a malformed one.
  std::string GetState() const;
  void SetState(const std::string& state);

  const EnvOptions& options() const { return options_; }
  const Scene& scene() const { return scene_; }
  RetractionTask& task() { return env_->task(); }

  // Bounds of the 12 observations (scaled as TaskStateAt, and 0/1), from the scene: the tip in
  // the workspace; q and p_T in the workspace box too (grown to hold them), not their exact
  // values, since an interval of width zero makes gymnasium warn and bound-based rescaling
  // (gymnasium's RescaleObservation) divide by zero; distances up to the farthest workspace
  // corner from q and from p_T.
  static std::array<std::array<double, 12>, 2> ObservationBounds(const Scene& scene);

 private:
  StepOutcome Outcome(const TaskState& s) const;
  Renderer& renderer();

  EnvOptions options_;
  Scene scene_;
  std::unique_ptr<RetractionEnvironment> env_;
  std::unique_ptr<Renderer> renderer_;  // created on first use, in the thread that uses it
  Rng rng_{0};
  ExpertPolicy expert_;
  bool has_reset_ = false, needs_reset_ = true;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  std::string actions_;  // the episode's branch indices, 3 digits per step
  double exposure_ = NAN;
};

}  // namespace rb::py
